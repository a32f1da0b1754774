//! The verdict is right where it used to be wrong: judged on ground truth by one judge, the same
//! for `hil sim` and `hil replay` (the real-process side is in `tests/tests/verdict_run.rs`).

use std::path::PathBuf;

use sim::{SimOptions, key_from_seed, simulate_to_dir};

fn out(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hil-verdict-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn options(seed: u64) -> SimOptions {
    SimOptions {
        seed: Some(seed),
        key: Some(key_from_seed(seed)),
        ..Default::default()
    }
}

fn case4() -> scenario::Scenario {
    scenario::builtin("paper-case4").expect("built-in Case 4")
}

/// The judge of `hil replay` on the recording says what the judge of `hil sim` said.
fn replayed(dir: &std::path::Path) -> judge::Judgement {
    let (d, _, _) = replay::diagnose_file(&dir.join("run.mcap"), &Default::default(), false)
        .expect("the recording reads");
    d.judgement
}

#[test]
fn an_obstacle_intrusion_fails() {
    // A plant that can hardly turn (0.05 m/s²: 100 s to stop from 5 m/s) carries UAVs that
    // dodge each other in Case 4's crowd into its 30 m circle. (At 0.1 m/s² the avoidance
    // now keeps them out of it, 5.4 m off at the closest.)
    let mut s = case4();
    s.plant.accel_limit_mps2 = Some(0.05);
    let dir = out("intrusion");
    let summary = simulate_to_dir(&s, &options(1), &dir).unwrap();
    let j = &summary.judgement;
    assert!(!summary.passed(), "{}", summary.verdict());
    let inside: Vec<_> = j.obstacle_violations.iter().filter(|o| o.inside).collect();
    assert!(!inside.is_empty(), "{}", summary.verdict());
    assert!(j.min_obstacle_clearance_m.unwrap() < 0.0);
    assert!(j.failures.iter().any(|f| f.contains("INSIDE obstacle 0")));
    assert_eq!(j.required_obstacle_clearance_m, s.params.safe_distance_m);
    // The plot marks them.
    let svg = std::fs::read_to_string(dir.join("flight_paths.svg")).unwrap();
    assert!(
        svg.contains("obstacle violation"),
        "no mark in the flight plot"
    );
    assert_same_encounters(&replayed(&dir).obstacle_violations, &j.obstacle_violations);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The same obstacle encounters, times equal to the recording's nanosecond stamps (the sim's
/// judge sees k·T, the replay's the stamp: 119.00000000000001 against 119.0).
fn assert_same_encounters(replay: &[judge::ObstacleEncounter], sim: &[judge::ObstacleEncounter]) {
    assert_eq!(replay.len(), sim.len(), "{replay:?} against {sim:?}");
    for (r, s) in replay.iter().zip(sim) {
        let what = format!("{r:?} against {s:?}");
        assert_eq!(
            (r.uav, r.obstacle, r.inside),
            (s.uav, s.obstacle, s.inside),
            "{what}"
        );
        for (a, b) in [
            (r.t_start_s, s.t_start_s),
            (r.t_end_s, s.t_end_s),
            (r.t_min_s, s.t_min_s),
            (r.min_clearance_m, s.min_clearance_m),
        ] {
            assert!((a - b).abs() < 1e-6, "{what}");
        }
        assert_eq!(r.at, s.at, "{what}");
    }
}

#[test]
fn noisy_gps_is_judged_on_truth_and_passes_in_sim_and_replay() {
    let mut s = case4();
    s.plant.gps_noise_m = 3.0;
    let dir = out("gps");
    let summary = simulate_to_dir(&s, &options(1), &dir).unwrap();
    let j = &summary.judgement;
    assert!(summary.passed(), "{}", summary.verdict());
    assert_eq!(j.judged_on, "ground truth");
    assert!(j.min_separation_m.as_ref().unwrap().horizontal >= 15.0);
    // Path lengths are on truth: no UAV "flew" faster than V_M on average.
    for u in &j.uavs {
        let mean_speed = u.path_length_m / summary.duration_s;
        assert!(
            mean_speed <= s.params.max_speed_mps,
            "UAV {}: {mean_speed} m/s",
            u.id
        );
    }
    let r = replayed(&dir);
    assert_eq!(r.violations, j.violations);
    assert_eq!(r.min_separation_m, j.min_separation_m);
    assert!(r.passed(), "replay: {:?}", r.failures);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_scripted_case3_outage_passes() {
    let s = scenario::builtin("paper-case3").unwrap();
    assert!(!s.faults.is_empty(), "Case 3 scripts an outage");
    let dir = out("case3");
    let summary = simulate_to_dir(&s, &options(s.seed), &dir).unwrap();
    assert!(summary.passed(), "{}", summary.verdict());
    assert!(summary.judgement.unexpected_events().next().is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn one_uav_gets_a_flight_plot() {
    let mut s = case4();
    s.uavs.truncate(1);
    s.obstacles.clear();
    let dir = out("one-uav");
    let summary = simulate_to_dir(&s, &options(1), &dir).unwrap();
    assert!(summary.passed(), "{}", summary.verdict());
    assert!(dir.join("flight_paths.png").exists());
    assert!(dir.join("flight_paths.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_that_times_out_says_why_per_uav() {
    let mut s = case4();
    s.duration_s = 40.0;
    let dir = out("timeout");
    let summary = simulate_to_dir(&s, &options(1), &dir).unwrap();
    assert!(!summary.passed());
    for u in &summary.judgement.uavs {
        let why = u.reason.as_deref().unwrap_or("");
        assert!(
            why.starts_with("still flying in Mission"),
            "UAV {}: {why}",
            u.id
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_zero_plant_lag_is_no_lag_not_a_crash() {
    // Found by the random campaign: `lag_s = 0.0` passed `hil check`, then the plant refused it.
    let mut s = scenario::builtin("paper-case3").unwrap();
    s.plant.lag_s = Some(0.0);
    let summary = sim::simulate(&s, &options(1), &mut recorder::sink::NullSink).unwrap();
    assert!(summary.passed(), "{}", summary.verdict());
}
