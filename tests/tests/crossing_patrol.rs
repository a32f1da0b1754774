//! The main job: `hil run` with no scenario argument flies the eight-UAV crossing patrol as
//! real processes, every UAV lands where it took off, separation is kept, and the recording
//! holds every topic with as many messages as the senders say they sent.

mod common;

use std::collections::BTreeMap;
use std::time::Duration;

#[test]
fn crossing_patrol_lands_everyone_and_records_everything() {
    let out = common::out_dir("crossing");
    let r = common::run_hil(
        &common::run_args(None, &out, &[]),
        &out,
        Duration::from_secs(600),
    );
    assert!(
        r.status.success(),
        "hil run failed ({}):\n{}\n{}",
        r.status,
        r.stdout,
        common::tail(&r.stderr, 30)
    );
    common::assert_run_left_nothing(&out);

    let s = common::summary(&out);
    assert_eq!(s["all_completed"], true, "{s:#}");
    assert_eq!(s["scenario"], scenario::DEFAULT_SCENARIO);
    let scenario = scenario::builtin(scenario::DEFAULT_SCENARIO).expect("default scenario");

    // Every UAV landed within 10 m of its own launch point, on the recorded plant states.
    let messages = common::recording(&out);
    let tracks = common::plant_tracks(&messages);
    for u in &scenario.uavs {
        let track = tracks
            .get(&u.id)
            .unwrap_or_else(|| panic!("no states of UAV {}", u.id));
        let (_, last) = track.last().expect("a state");
        let d = (last[0] - u.start[0]).hypot(last[1] - u.start[1]);
        assert!(
            d <= 10.0,
            "UAV {} ended {d:.1} m from its launch point",
            u.id
        );
        assert!(
            last[2] <= 0.2,
            "UAV {} is not on the ground: z = {}",
            u.id,
            last[2]
        );
        let flew = track.iter().any(|(_, p)| p[2] > 50.0);
        assert!(flew, "UAV {} never reached its cruise altitude", u.id);
        let entry = s["uavs"]
            .as_array()
            .expect("uavs")
            .iter()
            .find(|e| e["id"] == u.id)
            .unwrap_or_else(|| panic!("UAV {} not in the summary", u.id));
        assert_eq!(entry["landed"], true, "{entry}");
        assert_eq!(entry["final_mode"], "Landed", "{entry}");
    }

    // Separation.
    let min = s["min_separation_m"]["horizontal"]
        .as_f64()
        .expect("a minimum separation");
    assert!(
        min >= 15.0,
        "minimum separation {min} m: {:#}",
        s["min_separation_m"]
    );
    assert_eq!(
        s["violations"].as_array().map(Vec::len),
        Some(0),
        "{:#}",
        s["violations"]
    );

    // Every topic family.
    let counts = record::topic_counts(&messages);
    for u in &scenario.uavs {
        for topic in [
            record::topics::plant_state(u.id),
            record::topics::uav_cmd(u.id),
            record::topics::uav_heartbeat(u.id),
            record::topics::uav_status(u.id),
            record::topics::uav_decision(u.id),
        ] {
            assert!(
                counts.get(&topic).is_some_and(|n| *n > 0),
                "no {topic} in run.mcap"
            );
        }
        // The payload process sends the route layer's state with each decision on its route.
        let topic = record::topics::uav_decision(u.id);
        let with_route = messages
            .iter()
            .filter(|m| m.topic == topic)
            .filter(|m| {
                serde_json::from_slice::<serde_json::Value>(&m.data)
                    .is_ok_and(|d| d["route"]["waypoint"].is_array())
            })
            .count();
        assert!(
            with_route > 100,
            "{topic}: {with_route} decisions with a route"
        );
    }
    for topic in [
        record::topics::GCS_COMMAND,
        record::topics::AIR_DELIVERY,
        record::topics::NET_RAW,
        record::topics::TF,
        record::topics::SCENE,
    ] {
        assert!(
            counts.get(topic).is_some_and(|n| *n > 0),
            "no {topic} in run.mcap"
        );
    }

    // What was recorded is what was sent: per kind in the summary, and per UAV from the
    // senders' own counters files.
    let msgs = &s["messages"];
    let mut mismatches = Vec::new();
    for kind in [
        "heartbeat",
        "status",
        "state",
        "decision",
        "gcs_command",
        "velocity_command",
        "air_delivery",
    ] {
        let (sent, recorded) = (&msgs[kind]["sent"], &msgs[kind]["recorded"]);
        assert!(
            sent.as_u64().is_some_and(|n| n > 0),
            "{kind}: nothing sent: {msgs:#}"
        );
        if sent != recorded {
            mismatches.push(format!("{kind}: sent {sent}, recorded {recorded}"));
        }
    }
    // Per UAV: what its payload counted and what the recording holds.
    let mut per_uav: BTreeMap<u32, String> = BTreeMap::new();
    for u in &scenario.uavs {
        let c = common::read_json(&out.join(format!("counters/payload-{}.json", u.id)));
        let recorded = |topic: String| counts.get(&topic).copied().unwrap_or(0);
        for (what, sent, topic) in [
            (
                "commands",
                &c["counters"]["commands_sent"],
                record::topics::uav_cmd(u.id),
            ),
            (
                "heartbeats",
                &c["counters"]["heartbeats_sent"],
                record::topics::uav_heartbeat(u.id),
            ),
            (
                "decisions",
                &c["decisions_sent"],
                record::topics::uav_decision(u.id),
            ),
        ] {
            let (sent, recorded) = (sent.as_u64().unwrap_or(0), recorded(topic));
            if sent != recorded {
                mismatches.push(format!(
                    "UAV {}: {what} sent {sent}, recorded {recorded}",
                    u.id
                ));
            }
        }
        let sent = c["counters"]["commands_sent"].as_u64().unwrap_or(0);
        let recorded = recorded(record::topics::uav_cmd(u.id));
        per_uav.insert(
            u.id,
            format!(
                "commands sent {sent}, recorded {recorded}, link {}",
                c["link"]
            ),
        );
    }
    let plant = common::read_json(&out.join("counters/plant.json"));
    assert!(
        mismatches.is_empty(),
        "recorded counts differ from the senders' counts: {mismatches:?}; plant applied {} commands; per UAV: {per_uav:#?}",
        plant["commands_received"]
    );

    // summary.json's per-topic counts: the recording's, and sent = recorded wherever the
    // sender counts the topic itself.
    let topics = s["topics"].as_object().expect("summary.json topics");
    for (topic, n) in &counts {
        assert_eq!(topics[topic]["recorded"].as_u64(), Some(*n), "{topic}");
    }
    let counted: Vec<_> = topics
        .iter()
        .filter(|(_, c)| !c["sent"].is_null())
        .collect();
    assert!(
        counted.len() > 3 * scenario.uavs.len(),
        "too few topics with a sender's count: {counted:?}"
    );
    for (topic, c) in counted {
        assert_eq!(c["sent"], c["recorded"], "{topic}: {c}");
    }

    // The paper's Figures 23 and 24, as PNG and SVG.
    for plot in ["flight_paths", "separation"] {
        for ext in ["png", "svg"] {
            let path = out.join(format!("{plot}.{ext}"));
            let len = std::fs::metadata(&path).map_or(0, |m| m.len());
            assert!(len > 1000, "{}: {len} bytes", path.display());
        }
    }
    let png = std::fs::read(out.join("flight_paths.png")).expect("png");
    assert!(png.starts_with(b"\x89PNG"), "flight_paths.png is not a PNG");

    // The official Python reader reads the whole real file, with the same counts.
    if let Some(report) = common::read_with_python(&out.join("run.mcap")) {
        let py: BTreeMap<String, u64> =
            serde_json::from_value(report["counts"].clone()).expect("python counts");
        assert_eq!(py, counts, "the Python mcap reader's per-topic counts");
        assert_eq!(
            report["json_bad"], 0,
            "JSON messages Python could not parse"
        );
    }
    // Every decision the payload processes made comes out the same when made again from the
    // inputs they recorded (through the wire, the recorder and the MCAP file).
    let replay = std::process::Command::new(&common::bins().hil)
        .args(["replay", "--verify", "--json"])
        .arg(out.join("run.mcap"))
        .output()
        .expect("hil replay --verify");
    let d: serde_json::Value = serde_json::from_slice(&replay.stdout).expect("replay JSON");
    let v = &d["verify"];
    assert_eq!(replay.status.code(), Some(0), "{v:#}");
    let decisions = v["decisions"].as_u64().unwrap_or(0);
    assert!(decisions > 1000, "{v:#}");
    assert_eq!(v["identical"].as_u64(), Some(decisions), "{v:#}");

    // The same scenario in `hil sim`: one plant step and one judge, so the run is one more
    // draw of the sims' spread.
    let sim_out = common::out_dir("crossing-sim");
    let sims = common::sim_spread::sim_spread(scenario::DEFAULT_SCENARIO, &sim_out);
    common::sim_spread::assert_run_within_sims(&s, &sims);
    let _ = std::fs::remove_dir_all(&sim_out);
    let _ = std::fs::remove_dir_all(&out);
}
