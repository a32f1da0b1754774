//! A real run judged against the spread of simulations of its scenario.
//!
//! A crowded crossing is chaotic: which side one UAV passes another on decides how far everyone
//! flies, and a real run breaks such ties by how the OS schedules its processes. One simulation
//! is one draw of that chaos, so the run is compared with several: the unperturbed sim plus
//! sims nudged by GPS noise far below anything the avoidance reacts to. The chaos has a long
//! tail on the short side: over 40 nudged sims of the crossing patrol (5 cm of GPS noise, seeds
//! 2–41) the swarm's mean finish time spans 466–598 s and its mean path 1,916–2,559 m, while 37
//! of the 40 finish after 530 s; nine sims rarely draw that tail.

use std::path::Path;
use std::process::{Command, Stdio};

use serde_json::Value;

/// GPS noise of the nudged sims, metres: it breaks ties, it moves no decision on its own.
const NUDGE_GPS_NOISE_M: f64 = 0.05;
/// Nudged sims besides the unperturbed one.
const NUDGED_SIMS: u64 = 8;

/// `hil sim` of the built-in scenario `name`, unperturbed and nudged (see the module docs),
/// two at a time; their summaries.
pub fn sim_spread(name: &str, out: &Path) -> Vec<Value> {
    let mut nudged = scenario::builtin(name).unwrap_or_else(|| panic!("no built-in {name}"));
    nudged.plant.gps_noise_m = nudged.plant.gps_noise_m.max(NUDGE_GPS_NOISE_M);
    std::fs::create_dir_all(out).expect("sim output folder");
    let file = out.join("nudged.toml");
    std::fs::write(&file, nudged.to_toml()).expect("writing the nudged scenario");
    let file = file.display().to_string();
    let base_seed = nudged.seed;
    let runs: Vec<(String, Option<u64>)> = std::iter::once((name.to_string(), None))
        .chain((1..=NUDGED_SIMS).map(|k| (file.clone(), Some(base_seed.wrapping_add(k)))))
        .collect();
    let (even, odd): (Vec<_>, Vec<_>) = runs.iter().enumerate().partition(|(i, _)| i % 2 == 0);
    std::thread::scope(|s| {
        let jobs = [even, odd].map(|half| {
            s.spawn(move || {
                half.into_iter()
                    .map(|(i, (scenario, seed))| sim(scenario, *seed, &out.join(i.to_string())))
                    .collect::<Vec<_>>()
            })
        });
        jobs.into_iter()
            .flat_map(|j| j.join().expect("a sim thread panicked"))
            .collect()
    })
}

fn sim(scenario: &str, seed: Option<u64>, out: &Path) -> Value {
    let mut cmd = Command::new(&super::bins().hil);
    cmd.args(["sim", scenario, "--out"]).arg(out);
    if let Some(seed) = seed {
        cmd.args(["--seed", &seed.to_string()]);
    }
    let status = cmd
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("running hil sim");
    assert!(
        status.code().is_some(),
        "hil sim {scenario} crashed: {status}"
    );
    super::summary(out)
}

/// The run lies within the sims' spread, widened by what one more draw can add: the minimum
/// separation within 3 m of the sims' range, the swarm's mean finish time and mean path up to
/// it from 25 % below to 30 % above, and each UAV's from 30 % below to 35 % above. A loaded
/// machine spreads a real run wider than the nudged sims: with two CPU hogs on both cores the
/// patrol's mean finish was 478 s in one run (the short tail of the module docs) and 744 s in
/// another (paths of 3.0–3.35 km, twice as many avoiding decisions all along, no failsafe, no
/// lost neighbour), against 550–598 s for the nine sims: a command that misses its step can make
/// one UAV pass a neighbour on the side no sim chose, and the crossing then unfolds otherwise.
/// A plant that differs grossly (a command latency, lost commands) still leaves these bounds;
/// a finer check of `hil run` against `hil sim` under load is not built.
pub fn assert_run_within_sims(run: &Value, sims: &[Value]) {
    assert!(!sims.is_empty());
    let min_sep = |s: &Value| s["min_separation_m"]["horizontal"].as_f64().unwrap();
    within(
        "minimum separation (m)",
        min_sep(run),
        sims.iter().map(min_sep),
        |lo, hi| (lo - 3.0, hi + 3.0),
    );
    let uavs = |s: &Value| s["uavs"].as_array().cloned().unwrap_or_default();
    let run_uavs = uavs(run);
    let sim_uavs: Vec<_> = sims.iter().map(uavs).collect();
    for key in ["finished_at_s", "path_to_finish_m"] {
        let get = |u: &Value| {
            u[key]
                .as_f64()
                .unwrap_or_else(|| panic!("UAV {} has no {key}: {u:#}", u["id"]))
        };
        let mean = |us: &[Value]| us.iter().map(get).sum::<f64>() / us.len() as f64;
        within(
            &format!("swarm mean {key}"),
            mean(&run_uavs),
            sim_uavs.iter().map(|us| mean(us)),
            |lo, hi| (0.75 * lo, 1.3 * hi),
        );
        for (i, u) in run_uavs.iter().enumerate() {
            let same = sim_uavs.iter().map(|us| {
                assert_eq!(us.len(), run_uavs.len(), "UAV count");
                assert_eq!(us[i]["id"], u["id"], "UAV order");
                get(&us[i])
            });
            within(&format!("UAV {} {key}", u["id"]), get(u), same, |lo, hi| {
                (0.7 * lo, 1.35 * hi)
            });
        }
    }
}

/// `x` lies in `widen(min, max)` of `draws`.
fn within(
    what: &str,
    x: f64,
    draws: impl Iterator<Item = f64>,
    widen: impl Fn(f64, f64) -> (f64, f64),
) {
    let draws: Vec<f64> = draws.collect();
    let lo = draws.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = draws.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (a, b) = widen(lo, hi);
    assert!(
        (a..=b).contains(&x),
        "{what}: {x:.1} in the run, outside {a:.1}..{b:.1} (the sims: {draws:.1?})"
    );
}
