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

#[test]
fn simulation_is_deterministic_to_the_byte() {
    let a = common::out_dir("det-a");
    let b = common::out_dir("det-b");
    for out in [&a, &b] {
        let r = sim("paper-case4", out);
        assert!(
            r.status.success(),
            "hil sim paper-case4: {}\n{}",
            r.stdout,
            r.stderr
        );
    }
    for file in ["run.mcap", "summary.json"] {
        let x = std::fs::read(a.join(file)).expect("first run's file");
        let y = std::fs::read(b.join(file)).expect("second run's file");
        assert!(!x.is_empty(), "{file} is empty");
        assert!(
            x == y,
            "{file} differs between two runs of the same seed ({} vs {} bytes)",
            x.len(),
            y.len()
        );
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}
