//! The scenario's default parameters are what every flight uses; the avoidance's own `Default`
//! is what a payload holds before its mission arrives. Sent the way a flight sends them (the
//! GCS's `missions`, then the payload's `Mission::new`), the one must arrive as the other, so
//! that the two defaults cannot drift apart again.

#[test]
fn scenario_defaults_arrive_as_the_avoidance_defaults() {
    let mut s = scenario::builtin(scenario::DEFAULT_SCENARIO).unwrap();
    s.params = scenario::Params::default();
    let missions = gcs_core::missions(&s, 1);
    assert!(!missions.is_empty());
    let want = avoid::Params::default();
    for m in missions {
        let uav = m.uav_id;
        let got = payload_core::Mission::new(m).unwrap().avoid;
        // Field by field (no `..`: a new field must be added here), so a failure names it.
        let avoid::Params {
            safe_distance_m,
            margin_m,
            max_speed_mps,
            max_accel_mps2,
            command_period_s,
            max_range_m,
            max_height_diff_m,
            obstacle_tau_s,
            obstacle_range_m,
            variant,
            pass_on_right,
            separation_speed_mps,
        } = want.clone();
        assert_eq!(got.safe_distance_m, safe_distance_m, "UAV {uav}");
        assert_eq!(got.margin_m, margin_m, "UAV {uav}");
        assert_eq!(got.max_speed_mps, max_speed_mps, "UAV {uav}");
        assert_eq!(got.max_accel_mps2, max_accel_mps2, "UAV {uav}");
        assert_eq!(got.command_period_s, command_period_s, "UAV {uav}");
        assert_eq!(got.max_range_m, max_range_m, "UAV {uav}");
        assert_eq!(got.max_height_diff_m, max_height_diff_m, "UAV {uav}");
        assert_eq!(got.obstacle_tau_s, obstacle_tau_s, "UAV {uav}");
        assert_eq!(got.obstacle_range_m, obstacle_range_m, "UAV {uav}");
        assert_eq!(got.variant, variant, "UAV {uav}");
        assert_eq!(got.pass_on_right, pass_on_right, "UAV {uav}");
        assert_eq!(got.separation_speed_mps, separation_speed_mps, "UAV {uav}");
        assert_eq!(got, want, "UAV {uav}");
    }
}
