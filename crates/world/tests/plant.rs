//! The plant: eq. 9–14 exactly, ground, realism bounds, determinism, errors.

use proptest::prelude::*;
use world::{AddUavError, CommandError, Plant, PlantConfig, PlantConfigError};

fn plant(config: PlantConfig) -> Plant {
    Plant::new(config).unwrap()
}

fn paper(t: f64) -> Plant {
    plant(PlantConfig {
        sample_period_s: t,
        ..PlantConfig::default()
    })
}

#[test]
fn default_config_is_the_paper() {
    let c = PlantConfig::default();
    assert_eq!(c.sample_period_s, 0.1);
    assert_eq!(c.accel_limit_mps2, None);
    assert_eq!(c.lag_time_constant_s, None);
    assert_eq!(c.wind_mps, [0.0; 3]);
    assert_eq!(c.gust_sigma_mps, 0.0);
    assert_eq!(c.gps_noise_sigma_m, 0.0);
}

/// Hand-computed with T = 0.5 (every number exact in binary).
#[test]
fn hand_computed_sequence_with_one_step_velocity_lag() {
    let mut p = paper(0.5);
    p.add_uav(7, [1.0, 2.0, 3.0]).unwrap();
    let s0 = p.true_state(7).unwrap();
    assert_eq!(s0.position, [1.0, 2.0, 3.0]);
    assert_eq!(s0.velocity, [0.0; 3]);

    // (command held over the step, x(k+1), v(k+1) = (x(k) - x(k-1)) / T)
    let expected = [
        ([2.0, 0.0, -2.0], [2.0, 2.0, 2.0], [0.0, 0.0, 0.0]),
        ([-4.0, 1.0, 0.0], [0.0, 2.5, 2.0], [2.0, 0.0, -2.0]),
        ([0.0, 0.0, 0.0], [0.0, 2.5, 2.0], [-4.0, 1.0, 0.0]),
        ([0.0, 0.0, 0.0], [0.0, 2.5, 2.0], [0.0, 0.0, 0.0]),
    ];
    for (k, (u, x, v)) in expected.into_iter().enumerate() {
        p.set_command(7, u).unwrap();
        p.step();
        let s = p.true_state(7).unwrap();
        assert_eq!(s.position, x, "x({})", k + 1);
        assert_eq!(s.velocity, v, "v({})", k + 1);
        assert_eq!(p.step_index(), k as u64 + 1);
        assert_eq!(p.t_s(), 0.5 * (k + 1) as f64);
    }
}

#[test]
fn command_is_held_until_replaced() {
    let mut p = paper(0.5);
    p.add_uav(1, [0.0, 0.0, 10.0]).unwrap();
    p.set_command(1, [1.0, 0.0, 0.0]).unwrap();
    for _ in 0..4 {
        p.step();
    }
    assert_eq!(p.true_state(1).unwrap().position, [2.0, 0.0, 10.0]);
    assert_eq!(p.command(1), Some([1.0, 0.0, 0.0]));
}

#[test]
fn sim_time_does_not_drift() {
    let mut p = paper(0.1);
    let mut summed = 0.0;
    for _ in 0..1_000_000 {
        p.step();
        summed += 0.1;
    }
    assert_eq!(p.step_index(), 1_000_000);
    assert_eq!(p.t_s(), 100_000.0);
    // The naive sum has drifted, which is why time is k·T.
    assert!((summed - 100_000.0f64).abs() > 1e-9);
}

#[test]
fn ground_clamps_position_and_downward_velocity() {
    let mut p = paper(0.1);
    p.add_uav(1, [0.0, 0.0, 0.25]).unwrap();
    p.set_command(1, [0.0, 0.0, -1.0]).unwrap();
    let mut zs = Vec::new();
    for _ in 0..6 {
        p.step();
        let s = p.true_state(1).unwrap();
        assert!(s.position[2] >= 0.0);
        if s.position[2] == 0.0 {
            assert!(s.velocity[2] >= 0.0, "downward velocity on the ground");
        }
        zs.push(s.position[2]);
    }
    assert!((zs[0] - 0.15).abs() < 1e-12 && (zs[1] - 0.05).abs() < 1e-12);
    assert_eq!(&zs[2..], &[0.0; 4]);
    // Take-off: no downward velocity left to unwind.
    p.set_command(1, [0.0, 0.0, 1.0]).unwrap();
    p.step();
    assert!((p.true_state(1).unwrap().position[2] - 0.1).abs() < 1e-12);
}

#[test]
fn start_below_ground_is_clamped() {
    let mut p = paper(0.1);
    p.add_uav(1, [5.0, 6.0, -3.0]).unwrap();
    assert_eq!(p.true_state(1).unwrap().position, [5.0, 6.0, 0.0]);
}

#[test]
fn accel_limit_ramps_velocity() {
    let mut p = plant(PlantConfig {
        accel_limit_mps2: Some(2.0),
        ..PlantConfig::default()
    });
    p.add_uav(1, [0.0, 0.0, 50.0]).unwrap();
    p.set_command(1, [5.0, 0.0, 0.0]).unwrap();
    let mut vs = Vec::new();
    for _ in 0..40 {
        p.step();
        vs.push(p.true_state(1).unwrap().velocity[0]);
    }
    // v(k) is the velocity applied over step k-1: 0, then 0.2, 0.4, ... up to 5 m/s.
    assert_eq!(vs[0], 0.0);
    assert!((vs[1] - 0.2).abs() < 1e-9, "{}", vs[1]);
    assert!((vs[10] - 2.0).abs() < 1e-9, "{}", vs[10]);
    assert!(vs[24] < 5.0 - 0.1);
    assert!((vs[30] - 5.0).abs() < 1e-9);
}

#[test]
fn lag_follows_first_order_response() {
    let tau = 1.0;
    let mut p = plant(PlantConfig {
        lag_time_constant_s: Some(tau),
        ..PlantConfig::default()
    });
    p.add_uav(1, [0.0, 0.0, 50.0]).unwrap();
    p.set_command(1, [0.0, 3.0, 0.0]).unwrap();
    for k in 1..=50u32 {
        p.step();
        let v = p.true_state(1).unwrap().velocity[1];
        let expected = 3.0 * (1.0 - (-f64::from(k - 1) * 0.1 / tau).exp());
        assert!((v - expected).abs() < 1e-9, "k {k}: {v} vs {expected}");
    }
}

#[test]
fn wind_drifts_airborne_uavs_only() {
    let mut p = plant(PlantConfig {
        wind_mps: [1.0, -0.5, 0.0],
        ..PlantConfig::default()
    });
    p.add_uav(1, [0.0, 0.0, 30.0]).unwrap();
    p.add_uav(2, [0.0, 0.0, 0.0]).unwrap();
    for _ in 0..10 {
        p.step();
    }
    let a = p.true_state(1).unwrap().position;
    assert!((a[0] - 1.0).abs() < 1e-9 && (a[1] + 0.5).abs() < 1e-9);
    assert_eq!(p.true_state(2).unwrap().position, [0.0; 3]);
}

#[test]
fn gusts_are_seeded_and_bounded_in_practice() {
    let config = PlantConfig {
        gust_sigma_mps: 1.0,
        seed: 5,
        ..PlantConfig::default()
    };
    let run = |config: PlantConfig| {
        let mut p = plant(config);
        p.add_uav(1, [0.0, 0.0, 30.0]).unwrap();
        (0..100)
            .map(|_| {
                p.step();
                p.true_state(1).unwrap().position
            })
            .collect::<Vec<_>>()
    };
    let a = run(config.clone());
    assert_eq!(a, run(config.clone()));
    assert_ne!(a, run(PlantConfig { seed: 6, ..config }));
    assert!(a.iter().any(|x| x[0] != 0.0), "gusts moved nothing");
    assert!(a.iter().all(|x| x[2] == 30.0), "gusts are horizontal");
}

fn noisy(seed: u64) -> PlantConfig {
    PlantConfig {
        gps_noise_sigma_m: 2.0,
        seed,
        ..PlantConfig::default()
    }
}

fn reported_track(config: PlantConfig, extra_uav: bool) -> Vec<[f64; 3]> {
    let mut p = plant(config);
    if extra_uav {
        p.add_uav(99, [1.0, 1.0, 1.0]).unwrap();
    }
    p.add_uav(1, [0.0, 0.0, 20.0]).unwrap();
    p.set_command(1, [1.0, 0.0, 0.0]).unwrap();
    (0..2000)
        .map(|_| {
            p.step();
            p.reported_state(1).unwrap().position
        })
        .collect()
}

#[test]
fn gps_noise_is_deterministic_per_seed_and_uav() {
    let a = reported_track(noisy(42), false);
    assert_eq!(a, reported_track(noisy(42), false));
    assert_ne!(a, reported_track(noisy(43), false));
    // Another UAV in the plant does not shift this UAV's noise stream.
    assert_eq!(a, reported_track(noisy(42), true));
}

#[test]
fn gps_noise_leaves_true_state_exact_and_has_configured_sigma() {
    let mut p = plant(noisy(42));
    let mut exact = paper(0.1);
    for q in [&mut p, &mut exact] {
        q.add_uav(1, [0.0, 0.0, 20.0]).unwrap();
        q.set_command(1, [1.0, 0.5, 0.0]).unwrap();
    }
    let mut sum_sq = 0.0;
    let n = 2000;
    for _ in 0..n {
        p.step();
        exact.step();
        let t = p.true_state(1).unwrap();
        assert_eq!(t, exact.true_state(1).unwrap());
        let r = p.reported_state(1).unwrap();
        assert_eq!(r, p.reported_state(1).unwrap(), "one fix per step");
        assert_eq!(r.velocity, t.velocity);
        sum_sq += (r.position[0] - t.position[0]).powi(2);
    }
    let sigma = (sum_sq / f64::from(n)).sqrt();
    // Fixed seed: deterministic; the standard error of sigma is ~1.6 %, the margin is 10 %.
    assert!((sigma - 2.0).abs() < 0.2, "sigma {sigma}");
    assert_eq!(exact.reported_state(1), exact.true_state(1));
}

#[test]
fn bad_configs_are_typed_errors() {
    let d = PlantConfig::default;
    let cases: Vec<(PlantConfig, PlantConfigError)> = vec![
        (
            PlantConfig {
                sample_period_s: 0.0,
                ..d()
            },
            PlantConfigError::SamplePeriod(0.0),
        ),
        (
            PlantConfig {
                sample_period_s: -1.0,
                ..d()
            },
            PlantConfigError::SamplePeriod(-1.0),
        ),
        (
            PlantConfig {
                accel_limit_mps2: Some(0.0),
                ..d()
            },
            PlantConfigError::AccelLimit(0.0),
        ),
        (
            PlantConfig {
                lag_time_constant_s: Some(-1.0),
                ..d()
            },
            PlantConfigError::LagTimeConstant(-1.0),
        ),
        (
            PlantConfig {
                wind_mps: [0.0, f64::INFINITY, 0.0],
                ..d()
            },
            PlantConfigError::Wind([0.0, f64::INFINITY, 0.0]),
        ),
        (
            PlantConfig {
                gust_sigma_mps: -0.1,
                ..d()
            },
            PlantConfigError::GustSigma(-0.1),
        ),
        (
            PlantConfig {
                gust_time_constant_s: -2.0,
                ..d()
            },
            PlantConfigError::GustTimeConstant(-2.0),
        ),
        (
            PlantConfig {
                gps_noise_sigma_m: f64::INFINITY,
                ..d()
            },
            PlantConfigError::GpsNoiseSigma(f64::INFINITY),
        ),
    ];
    for (config, err) in cases {
        assert_eq!(Plant::new(config).unwrap_err(), err);
    }
    assert!(matches!(
        Plant::new(PlantConfig {
            sample_period_s: f64::NAN,
            ..d()
        }),
        Err(PlantConfigError::SamplePeriod(_))
    ));
}

#[test]
fn bad_uavs_and_commands_are_typed_errors() {
    let mut p = paper(0.1);
    p.add_uav(1, [0.0; 3]).unwrap();
    assert_eq!(p.add_uav(1, [1.0; 3]), Err(AddUavError::DuplicateId(1)));
    assert!(matches!(
        p.add_uav(2, [f64::NAN, 0.0, 0.0]),
        Err(AddUavError::NonFinitePosition { id: 2, .. })
    ));
    assert!(!p.contains(2));
    assert_eq!(p.set_command(9, [0.0; 3]), Err(CommandError::UnknownUav(9)));
    p.set_command(1, [1.0, 2.0, 3.0]).unwrap();
    assert!(matches!(
        p.set_command(1, [f64::NAN, 0.0, 0.0]),
        Err(CommandError::NonFiniteCommand { id: 1, .. })
    ));
    assert_eq!(p.command(1), Some([1.0, 2.0, 3.0]), "old command kept");
    assert_eq!(p.ids().collect::<Vec<_>>(), vec![1]);
    p.remove_uav(1);
    p.remove_uav(1);
    assert!(p.is_empty());
    assert_eq!(p.true_state(1), None);
}

#[test]
fn ids_are_ascending() {
    let mut p = paper(0.1);
    for id in [25600, 102, 113, 107] {
        p.add_uav(id, [0.0; 3]).unwrap();
    }
    assert_eq!(p.ids().collect::<Vec<_>>(), vec![102, 107, 113, 25600]);
    assert_eq!(p.len(), 4);
}

fn commands() -> impl Strategy<Value = Vec<[f64; 3]>> {
    prop::collection::vec(prop::array::uniform3(-10.0f64..10.0), 1..60)
}

proptest! {
    /// Bit-exact against eq. 9–14 written out, at the default T = 0.1.
    #[test]
    fn matches_equations_bit_for_bit(cmds in commands(), start in prop::array::uniform3(-100.0f64..100.0)) {
        let start = [start[0], start[1], start[2] + 1000.0];
        let mut p = paper(0.1);
        p.add_uav(3, start).unwrap();
        let t = 0.1;
        let (mut x, mut x_prev) = (start, start);
        for u in cmds {
            p.set_command(3, u).unwrap();
            p.step();
            let next: [f64; 3] = std::array::from_fn(|i| x[i] + t * u[i]);
            let v: [f64; 3] = std::array::from_fn(|i| (x[i] - x_prev[i]) / t);
            x_prev = x;
            x = next;
            let s = p.true_state(3).unwrap();
            prop_assert_eq!(s.position, x);
            prop_assert_eq!(s.velocity, v);
        }
    }

    #[test]
    fn never_below_ground(cmds in commands(), z0 in 0.0f64..5.0) {
        let mut p = paper(0.1);
        p.add_uav(1, [0.0, 0.0, z0]).unwrap();
        for u in cmds {
            p.set_command(1, u).unwrap();
            p.step();
            let s = p.true_state(1).unwrap();
            prop_assert!(s.position[2] >= 0.0);
            if s.position[2] == 0.0 {
                prop_assert!(s.velocity[2] >= 0.0);
            }
        }
    }

    /// Speed changes by at most a·T per step (high start: the ground clamp is not involved).
    #[test]
    fn accel_limit_bounds_velocity_change(cmds in commands(), a in 0.5f64..5.0, lag in prop::option::of(0.05f64..3.0)) {
        let mut p = plant(PlantConfig { accel_limit_mps2: Some(a), lag_time_constant_s: lag, ..PlantConfig::default() });
        p.add_uav(1, [0.0, 0.0, 1000.0]).unwrap();
        let mut v_prev = [0.0; 3];
        for u in cmds {
            p.set_command(1, u).unwrap();
            p.step();
            let v = p.true_state(1).unwrap().velocity;
            let dv = ((v[0] - v_prev[0]).powi(2) + (v[1] - v_prev[1]).powi(2) + (v[2] - v_prev[2]).powi(2)).sqrt();
            prop_assert!(dv <= a * 0.1 + 1e-9, "dv {} > {}", dv, a * 0.1);
            v_prev = v;
        }
    }

    /// Under a lag alone the applied velocity moves toward the command, never past it.
    #[test]
    fn lag_does_not_overshoot(target in -10.0f64..10.0, tau in 0.05f64..3.0, steps in 1usize..80) {
        let mut p = plant(PlantConfig { lag_time_constant_s: Some(tau), ..PlantConfig::default() });
        p.add_uav(1, [0.0, 0.0, 1000.0]).unwrap();
        p.set_command(1, [target, 0.0, 0.0]).unwrap();
        let mut prev = 0.0f64;
        for _ in 0..steps {
            p.step();
            let v = p.true_state(1).unwrap().velocity[0];
            prop_assert!((v - prev) * target.signum() >= -1e-12);
            prop_assert!(v.abs() <= target.abs() + 1e-9);
            prev = v;
        }
    }
}
