//! The fallbacks of section 7 of the crate docs ("No admissible velocity"), each set up on
//! purpose: the side rule relaxed, the longest time to collision, and an unusable own state.

mod oracle;

use avoid::{
    Agent, DVec2, DVec3, DecisionMode, Fallback, Neighbour, ObstacleShape, Obstacles, Params, Side,
    Source, decide,
};
use oracle::{Oracle, reachable_grid};

/// Half the default safe distance: two UAVs keep the paper's 15 m.
fn radius() -> f64 {
    Params::default().safe_distance_m / 2.0
}

fn agent(position: DVec2, velocity: DVec2) -> Agent {
    Agent {
        id: 1,
        position: position.extend(50.0),
        velocity: velocity.extend(0.0),
        priority: 1,
        radius_m: radius(),
    }
}

fn nb(id: u32, position: DVec2, velocity: DVec2) -> Neighbour {
    Neighbour {
        id,
        position: position.extend(50.0),
        velocity: velocity.extend(0.0),
        priority: 1,
        age_s: 0.0,
        radius_m: radius(),
    }
}

/// When `own` at velocity `v` first comes within `r_A + r_B` of a neighbour that keeps its
/// velocity (solved directly from |d + (v_B - v) t| = r_A + r_B); infinity if never.
fn time_to_collision(own: &Agent, v: DVec2, nbs: &[Neighbour]) -> f64 {
    nbs.iter()
        .map(|n| {
            let safe = own.radius_m + n.radius_m;
            let d = n.position.truncate() - own.position.truncate();
            let u = n.velocity.truncate() - v;
            let (a, b, c) = (
                u.length_squared(),
                d.dot(u),
                d.length_squared() - safe * safe,
            );
            let disc = b * b - a * c;
            if c <= 0.0 {
                0.0
            } else if b >= 0.0 || disc <= 0.0 {
                f64::INFINITY
            } else {
                (-b - disc.sqrt()) / a
            }
        })
        .fold(f64::INFINITY, f64::min)
}

fn assert_command_sane(p: &Params, d: &avoid::Decision) {
    assert_eq!(d.mode, DecisionMode::NoAdmissibleVelocity, "{d:?}");
    assert!(d.chosen.is_finite() && d.cost.is_finite(), "{d:?}");
    assert!(
        d.chosen.truncate().length() <= p.max_speed_mps + 1e-9,
        "{d:?}"
    );
}

#[test]
fn side_rule_relaxed_when_only_the_left_is_free() {
    // Head-on with a neighbour faster than V_M, so S3 (not closing in) is out of reach; an
    // obstacle edge just south of the UAV (inside its planning band) forbids any southward
    // velocity, which closes S2. Only S1, passing on the left, remains.
    let p = Params {
        max_accel_mps2: f64::INFINITY,
        ..Params::default()
    };
    let shapes = [ObstacleShape::Circle {
        center: DVec2::new(0.0, -27.0),
        radius_m: 10.0,
    }];
    let obs = Obstacles::new(&shapes, &p).unwrap();
    let own = agent(DVec2::ZERO, DVec2::new(5.0, 0.0));
    let nbs = [nb(2, DVec2::new(60.0, 0.0), DVec2::new(-6.0, 0.0))];
    let desired = DVec2::new(5.0, 0.0);
    let d = decide(&p, &own, desired.extend(0.0), &nbs, &obs);
    assert_command_sane(&p, &d);
    assert_eq!(d.fallback, Some(Fallback::SideRuleRelaxed), "{d:?}");
    let v = d.chosen.truncate();
    let oracle = Oracle::new(&p, &own, desired, &nbs, &shapes, &obs);
    assert!(
        oracle.violated(v, true, 1e-6).is_none(),
        "outside every cone: {d:?}"
    );
    assert!(
        oracle.violated(v, false, 1e-6).is_some(),
        "but on the left: {d:?}"
    );
    let grid = reachable_grid(p.max_speed_mps, DVec2::ZERO, f64::INFINITY, 201);
    assert!(
        grid.iter()
            .all(|&g| !oracle.clearly_admissible(g, false, 1e-3))
    );
    let cone = d
        .constraints
        .iter()
        .find(|c| matches!(c.source, Source::Neighbour { .. }));
    assert_eq!(cone.and_then(|c| c.side), Some(Side::Left), "{d:?}");
}

/// Eight UAVs 28–38.5 m away around the UAV, all converging at 6 m/s: every velocity within V_M
/// lies in some cone (the nearest neighbour's bearing is within 22.5° of any heading, every cone
/// is at least 27° wide each way), so only the longest time to collision is left. The unequal
/// distances put the best velocity off the candidates (hover, the ring of directions).
fn converging_ring() -> Vec<Neighbour> {
    (0..8)
        .map(|k| {
            let u = DVec2::from_angle(k as f64 * std::f64::consts::TAU / 8.0 + 0.1);
            nb(k + 2, u * (28.0 + 1.5 * k as f64), -u * 6.0)
        })
        .collect()
}

#[test]
fn longest_time_to_collision_when_every_velocity_is_in_a_cone() {
    let nbs = converging_ring();
    for accel in [f64::INFINITY, 2.0] {
        let p = Params {
            max_accel_mps2: accel,
            ..Params::default()
        };
        let va = DVec2::new(1.0, 0.5);
        let own = agent(DVec2::ZERO, va);
        let desired = DVec2::new(5.0, 0.0);
        let d = decide(&p, &own, desired.extend(0.0), &nbs, &Obstacles::empty());
        assert_command_sane(&p, &d);
        let Some(Fallback::LongestTimeToCollision {
            time_to_collision_s,
        }) = d.fallback
        else {
            panic!("{d:?}");
        };
        let v = d.chosen.truncate();
        let ttc = time_to_collision(&own, v, &nbs);
        assert!(
            (time_to_collision_s.unwrap() - ttc).abs() < 1e-9,
            "{ttc} {d:?}"
        );
        let dv = accel * p.command_period_s;
        let grid = reachable_grid(p.max_speed_mps, va, dv, 201);
        let (best_v, best) = grid
            .iter()
            .map(|&g| (g, time_to_collision(&own, g, &nbs)))
            .fold((v, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        // The grid (spacing 0.05 m/s, 5 mm/s with the acceleration limit) may land a little
        // closer to the optimum than the search; 0.1 % of the time is what it may miss.
        assert!(
            ttc >= 0.999 * best,
            "{ttc} s at {v}, but {best} s at {best_v}: {d:?}"
        );
        let oracle = Oracle::new(&p, &own, desired, &nbs, &[], &Obstacles::empty());
        assert!(
            grid.iter()
                .all(|&g| oracle.violated(g, true, 0.0).is_some())
        );
    }
}

#[test]
fn invalid_own_state_holds() {
    let p = Params::default();
    let nbs = [nb(2, DVec2::new(40.0, 0.0), DVec2::new(-5.0, 0.0))];
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let own = Agent {
            position: DVec3::new(bad, 0.0, 50.0),
            ..agent(DVec2::ZERO, DVec2::new(5.0, 0.0))
        };
        let d = decide(
            &p,
            &own,
            DVec3::new(5.0, 0.0, 1.0),
            &nbs,
            &Obstacles::empty(),
        );
        assert_command_sane(&p, &d);
        assert_eq!(d.fallback, Some(Fallback::InvalidOwnState), "{d:?}");
        assert_eq!(d.chosen, DVec3::ZERO, "hold: {d:?}");
    }
}

/// A wall across the way the longest time to collision would go: the fallback takes a velocity
/// clear of the wall's cone (stopping is one) when one is reachable, else one from which the
/// UAV can still brake before the wall.
#[test]
fn longest_time_to_collision_never_heads_into_an_obstacle() {
    let nbs = converging_ring();
    for accel in [f64::INFINITY, 2.0] {
        let p = Params {
            max_accel_mps2: accel,
            ..Params::default()
        };
        let va = DVec2::new(1.0, 0.5);
        let own = agent(DVec2::ZERO, va);
        let desired = DVec3::new(5.0, 0.0, 0.0);
        let free = decide(&p, &own, desired, &nbs, &Obstacles::empty());
        let escape = free.chosen.truncate().normalize();
        // A 200 m wide, 20 m thick wall 25 m out along the escape, square to it.
        let (along, across) = (escape, escape.perp());
        let corner = |a: f64, c: f64| along * a + across * c;
        let wall = ObstacleShape::Polygon {
            vertices: vec![
                corner(25.0, -100.0),
                corner(45.0, -100.0),
                corner(45.0, 100.0),
                corner(25.0, 100.0),
            ],
        };
        let obstacles = Obstacles::new(&[wall], &p).unwrap();
        let d = decide(&p, &own, desired, &nbs, &obstacles);
        assert_command_sane(&p, &d);
        assert!(
            matches!(d.fallback, Some(Fallback::LongestTimeToCollision { .. })),
            "{d:?}"
        );
        let wall = d
            .constraints
            .iter()
            .find(|c| matches!(c.source, Source::Obstacle { .. }));
        if accel.is_infinite() {
            // Stopping is reachable, so the command keeps clear of the wall's cone.
            assert!(wall.is_none_or(|c| !c.violated), "{d:?}");
            // Without the rule the escape heads for the wall.
            let towards = |d: &avoid::Decision| d.chosen.truncate().dot(along);
            assert!(towards(&d) < towards(&free), "{d:?}");
        } else {
            // Nothing clear of the cone is reachable: the UAV can still brake before the wall.
            let v = d.chosen.truncate().length();
            let braking_s = p.command_period_s + v / accel;
            let wall_s = wall.and_then(|c| c.time_to_collision_chosen_s);
            assert!(wall_s.is_none_or(|t| t > braking_s), "{d:?}");
        }
    }
}

#[test]
fn longest_time_to_collision_opens_from_an_intruder_first() {
    // The converging ring leaves no admissible velocity; a neighbour 12 m east is already
    // inside the safe distance. The fallback must open from it at the separation speed before
    // it weighs the ring's cones: ranked by time alone, any velocity opening from it by 1 cm/s
    // counted as never colliding with it.
    let mut nbs = converging_ring();
    nbs.push(nb(20, DVec2::new(12.0, 0.0), DVec2::ZERO));
    let p = Params {
        max_accel_mps2: f64::INFINITY,
        ..Params::default()
    };
    let own = agent(DVec2::ZERO, DVec2::new(1.0, 0.5));
    let d = decide(
        &p,
        &own,
        DVec3::new(5.0, 0.0, 0.0),
        &nbs,
        &Obstacles::empty(),
    );
    assert_command_sane(&p, &d);
    assert!(
        matches!(d.fallback, Some(Fallback::LongestTimeToCollision { .. })),
        "{d:?}"
    );
    let opening = -d.chosen.x;
    assert!(
        opening >= p.separation_speed_mps - 1e-9,
        "opens at {opening} m/s: {d:?}"
    );
}
