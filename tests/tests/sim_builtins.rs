//! `hil sim`: every built-in scenario passes in virtual time, and a simulation is
//! deterministic to the byte.

mod common;

use std::time::Duration;

fn sim(name: &str, out: &std::path::Path) -> common::Outcome {
    let args = vec![
        "sim".to_string(),
        name.to_string(),
        "--out".into(),
        out.display().to_string(),
    ];
    common::run_hil(&args, out, Duration::from_secs(600))
}

#[test]
fn every_builtin_passes_in_simulation() {
    let names = common::builtin_names();
    assert!(names.len() >= 5, "built-ins: {names:?}");
    for name in names {
        let out = common::out_dir(&format!("sim-{name}"));
        let r = sim(&name, &out);
        assert!(
            r.status.success(),
            "hil sim {name} exited {}:\n{}\n{}",
            r.status,
            r.stdout,
            common::tail(&r.stderr, 20)
        );
        let s = common::summary(&out);
        assert_eq!(s["kind"], "sim");
        assert_eq!(
            s["violations"].as_array().map(Vec::len),
            Some(0),
            "{name}: {s:#}"
        );
        assert!(out.join("run.mcap").exists(), "{name}: no run.mcap");
        let _ = std::fs::remove_dir_all(&out);
    }
}

/// The crossing patrol made random on purpose (30 % loss, latency jitter, GPS noise): the same
/// seed gives the same bytes, another seed other ones (so the randomness is really drawn).
#[test]
fn simulation_is_deterministic_to_the_byte() {
    let dir = common::out_dir("det");
    let file = dir.join("random-patrol.toml");
    let source = scenario::builtin_source("hils-crossing-patrol").expect("built-in");
    let random = source
        .replace("\nloss = 0.0\n", "\nloss = 0.3\n")
        .replace("\njitter_ms = 0.0\n", "\njitter_ms = 40.0\n")
        .replace("\ngps_noise_m = 0.0\n", "\ngps_noise_m = 0.5\n");
    for key in ["loss = 0.3", "jitter_ms = 40.0", "gps_noise_m = 0.5"] {
        assert!(
            random.contains(key),
            "the built-in has no `{key}` line to change"
        );
    }
    std::fs::write(&file, random).expect("writing the scenario");
    let run = |name: &str, seed: &str| {
        let out = dir.join(name);
        std::fs::create_dir_all(&out).expect("output folder");
        let args: Vec<String> = ["sim", &file.display().to_string(), "--seed", seed, "--out"]
            .into_iter()
            .map(String::from)
            .chain([out.display().to_string()])
            .collect();
        let r = common::run_hil(&args, &out, Duration::from_secs(600));
        assert!(r.status.success(), "hil sim: {}\n{}", r.stdout, r.stderr);
        out
    };
    let (a, b, other) = (run("a", "7"), run("b", "7"), run("c", "8"));
    for file in ["run.mcap", "summary.json"] {
        let read = |dir: &std::path::Path| std::fs::read(dir.join(file)).expect("output file");
        let (x, y) = (read(&a), read(&b));
        assert!(!x.is_empty(), "{file} is empty");
        assert!(
            x == y,
            "{file} differs between two runs of the same seed ({} vs {} bytes)",
            x.len(),
            y.len()
        );
        assert!(read(&other) != x, "{file}: seed 8 gave the bytes of seed 7");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
