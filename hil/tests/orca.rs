//! ORCA flown in the harness (`variant = "orca"`) in place of the paper's method: the same
//! route layer, radio, plant and judge. Every built-in scenario passes with it, every decision
//! of a run is ORCA's, and the antipodal circle of eight (which jams plain ORCA in a ring)
//! arrives with no pair below the safe distance.

use recorder::sink::{Recorded, Sink};
use scenario::{RouteMode, Scenario, Uav, Variant};
use sim::{SimOptions, simulate};

/// Counts the decisions of a run by the variant that made them.
#[derive(Default)]
struct Variants {
    orca: u64,
    other: u64,
}

impl Sink for Variants {
    fn record(&mut self, _t_s: f64, item: Recorded<'_>) {
        if let Recorded::Decision { record, .. } = item {
            if record.decision.variant == avoid::Variant::Orca {
                self.orca += 1;
            } else {
                self.other += 1;
            }
        }
    }
}

fn with_orca(mut s: Scenario) -> Scenario {
    s.params.variant = Variant::Orca;
    s
}

fn assert_passes(s: &Scenario) {
    let mut variants = Variants::default();
    let summary = simulate(s, &SimOptions::default(), &mut variants).unwrap();
    let j = &summary.judgement;
    let what = format!("{} with ORCA: {}", s.name, summary.verdict());
    assert!(summary.passed(), "{what}");
    assert!(j.violations.is_empty(), "{what}");
    assert!(j.obstacle_violations.is_empty(), "{what}");
    assert!(variants.orca > 0, "{what}: no decision recorded");
    assert_eq!(variants.other, 0, "{what}: a decision not by ORCA");
}

#[test]
fn every_built_in_scenario_passes_with_orca() {
    for name in [
        "hils-crossing-patrol",
        "paper-case1",
        "paper-case2",
        "paper-case3",
        "paper-case4",
    ] {
        assert_passes(&with_orca(scenario::builtin(name).expect("built-in")));
    }
}

#[test]
fn the_antipodal_circle_of_eight_arrives_with_orca() {
    let mut s = with_orca(scenario::builtin("paper-case4").expect("built-in Case 4"));
    s.name = "antipodal-8-orca".into();
    s.obstacles.clear();
    let (n, r) = (8u32, 200.0);
    s.uavs = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
            let (sin, cos) = a.sin_cos();
            Uav {
                id: i + 1,
                start: [r * cos, r * sin],
                route: vec![[-r * cos, -r * sin]],
                mode: RouteMode::Goto,
                priority: 2,
                altitude_m: None,
            }
        })
        .collect();
    assert_passes(&s);
}
