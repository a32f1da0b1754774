use super::*;
use avoid::ObstacleShape;

fn agent(id: u32, x: f64, y: f64, vx: f64, vy: f64) -> Agent {
    Agent {
        id,
        position: DVec3::new(x, y, 60.0),
        velocity: DVec3::new(vx, vy, 0.0),
        priority: 2,
        radius_m: 7.5,
    }
}

fn as_neighbour(a: &Agent) -> Neighbour {
    Neighbour {
        id: a.id,
        position: a.position,
        velocity: a.velocity,
        priority: a.priority,
        age_s: 0.0,
        radius_m: a.radius_m,
    }
}

/// UAVs flying their routes (the last point the goal) at `V_M` with ORCA, perfect information,
/// the command applied for one period (dt = 0.25 s); returns the closest pair, the closest any
/// came to an obstacle's boundary, and whether all arrived within `limit_s`.
fn fly(
    mut uavs: Vec<Agent>,
    routes: &[Vec<DVec2>],
    shapes: &[ObstacleShape],
    limit_s: f64,
) -> (f64, f64, bool) {
    let params = Params::default();
    let obstacles = Obstacles::new(shapes, &params).unwrap();
    let dt = params.command_period_s;
    let (mut closest, mut clearance) = (f64::INFINITY, f64::INFINITY);
    let mut next = vec![0; uavs.len()];
    let mut t = 0.0;
    while t < limit_s {
        for ((a, route), k) in uavs.iter().zip(routes).zip(next.iter_mut()) {
            if *k + 1 < route.len() && a.position.truncate().distance(route[*k]) < 5.0 {
                *k += 1;
            }
        }
        let goals: Vec<DVec2> = routes.iter().zip(&next).map(|(r, k)| r[*k]).collect();
        let arrived = |(k, r): (&usize, &Vec<DVec2>)| *k + 1 == r.len();
        let at = |a: &Agent, g: &DVec2| a.position.truncate().distance(*g) < 1.0;
        if next.iter().zip(routes).all(arrived) && uavs.iter().zip(&goals).all(|(a, g)| at(a, g)) {
            return (closest, clearance, true);
        }
        let others: Vec<Neighbour> = uavs.iter().map(as_neighbour).collect();
        let commands: Vec<DVec3> = uavs
            .iter()
            .zip(&goals)
            .map(|(a, g)| {
                let to_goal = *g - a.position.truncate();
                let desired = to_goal.clamp_length_max(params.max_speed_mps).extend(0.0);
                decide(&params, a, desired, &others, &obstacles).chosen
            })
            .collect();
        for (a, v) in uavs.iter_mut().zip(commands) {
            a.velocity = v;
            a.position += v * dt;
            clearance = clearance.min(obstacles.clearance(a.position.truncate()));
        }
        for i in 0..uavs.len() {
            for j in i + 1..uavs.len() {
                let d = uavs[i]
                    .position
                    .truncate()
                    .distance(uavs[j].position.truncate());
                closest = closest.min(d);
            }
        }
        t += dt;
    }
    (closest, clearance, false)
}

#[test]
fn nobody_around_the_desired_velocity_is_flown() {
    let own = agent(1, 0.0, 0.0, 5.0, 0.0);
    let d = decide(
        &Params::default(),
        &own,
        DVec3::new(5.0, 0.0, 0.5),
        &[],
        &Obstacles::empty(),
    );
    assert_eq!(d.mode, DecisionMode::Free);
    assert!(d.chosen.distance(DVec3::new(5.0, 0.0, 0.5)) < 1e-6);
    assert_eq!(d.variant, Variant::Orca);
}

#[test]
fn alone_from_a_hover_the_acceleration_limit_is_no_avoidance() {
    let params = Params::default();
    let own = agent(1, 0.0, 0.0, 0.0, 0.0);
    let d = decide(
        &params,
        &own,
        DVec3::new(5.0, 0.0, 0.0),
        &[],
        &Obstacles::empty(),
    );
    assert_eq!(d.mode, DecisionMode::Free);
    let step = params.max_accel_mps2 * params.command_period_s;
    assert!((d.chosen.x - step).abs() < 1e-9, "{:?}", d.chosen);
}

#[test]
fn a_neighbour_climbing_through_the_own_height_is_gated_in() {
    // Reported 30 m below, climbing at 25 m/s, 2 s old: extrapolated 20 m above. Somewhere
    // between, it is at the own height (Step 1's gate as the paper's method applies it).
    let own = agent(1, 0.0, 0.0, 5.0, 0.0);
    let climbing = Neighbour {
        position: DVec3::new(30.0, 0.0, 30.0),
        velocity: DVec3::new(-5.0, 0.0, 25.0),
        age_s: 2.0,
        ..as_neighbour(&agent(2, 0.0, 0.0, 0.0, 0.0))
    };
    let d = decide(
        &Params::default(),
        &own,
        DVec3::new(5.0, 0.0, 0.0),
        &[climbing],
        &Obstacles::empty(),
    );
    assert_eq!(d.neighbours_in_range, 1);
}

#[test]
fn holding_among_neighbours_is_holding() {
    // A neighbour in range, none in conflict: a UAV asked to hold is commanded 0.
    let own = agent(1, 0.0, 0.0, 0.0, 0.0);
    let far = as_neighbour(&agent(2, 60.0, 0.0, 0.0, 0.0));
    let d = decide(
        &Params::default(),
        &own,
        DVec3::ZERO,
        &[far],
        &Obstacles::empty(),
    );
    assert_eq!(d.neighbours_in_range, 1);
    assert_eq!(d.chosen, DVec3::ZERO);
}

#[test]
fn a_head_on_pair_keeps_the_safe_distance_and_both_arrive() {
    let uavs = vec![
        agent(1, -150.0, 0.0, 0.0, 0.0),
        agent(2, 150.0, 0.3, 0.0, 0.0),
    ];
    let routes = [vec![DVec2::new(150.0, 0.0)], vec![DVec2::new(-150.0, 0.3)]];
    let (closest, _, arrived) = fly(uavs, &routes, &[], 200.0);
    assert!(arrived);
    assert!(closest >= 15.0, "closest pair {closest:.2} m");
}

#[test]
fn an_antipodal_circle_of_eight_keeps_the_safe_distance() {
    let n = 8;
    let (uavs, routes): (Vec<Agent>, Vec<Vec<DVec2>>) = (0..n)
        .map(|k| {
            let p = DVec2::from_angle(std::f64::consts::TAU * k as f64 / n as f64) * 200.0;
            (agent(k as u32 + 1, p.x, p.y, 0.0, 0.0), vec![-p])
        })
        .unzip();
    let (closest, _, arrived) = fly(uavs, &routes, &[], 400.0);
    assert!(arrived);
    assert!(closest >= 15.0, "closest pair {closest:.2} m");
}

/// ORCA is a local method: straight at its goal, a UAV may hold in front of an obstacle on the
/// way, but outside the safe width (the payload's route layer gives it the way round); with a
/// waypoint beside the obstacle it goes round and arrives, still outside the safe width.
#[test]
fn a_uav_keeps_outside_the_safe_width_and_goes_round_on_a_route() {
    let rectangle = [(-20.0, -60.0), (20.0, -60.0), (20.0, 60.0), (-20.0, 60.0)];
    for (shape, beside) in [
        (
            ObstacleShape::Circle {
                center: DVec2::new(0.0, 2.0),
                radius_m: 30.0,
            },
            DVec2::new(0.0, -60.0),
        ),
        (
            ObstacleShape::Polygon {
                vertices: rectangle.iter().map(|&(x, y)| DVec2::new(x, y)).collect(),
            },
            DVec2::new(0.0, -90.0),
        ),
    ] {
        let start = || vec![agent(1, -200.0, 0.0, 0.0, 0.0)];
        let goal = DVec2::new(200.0, 0.0);
        let shapes = [shape];
        let (_, clearance, _) = fly(start(), &[vec![goal]], &shapes, 300.0);
        assert!(clearance >= 15.0, "clearance {clearance:.2} m");
        let (_, clearance, arrived) = fly(start(), &[vec![beside, goal]], &shapes, 300.0);
        assert!(arrived, "round {shapes:?}");
        assert!(clearance >= 15.0, "clearance {clearance:.2} m");
    }
}

#[test]
fn the_acceleration_limit_holds_and_an_intruder_is_reported() {
    let params = Params::default();
    let own = agent(1, 0.0, 0.0, 5.0, 0.0);
    let intruder = as_neighbour(&agent(2, 10.0, 0.0, -5.0, 0.0));
    let d = decide(
        &params,
        &own,
        DVec3::new(5.0, 0.0, 0.0),
        &[intruder],
        &Obstacles::empty(),
    );
    let step = d.chosen.truncate().distance(own.velocity.truncate());
    assert!(step <= params.max_accel_mps2 * params.command_period_s + 1e-9);
    assert_eq!(d.mode, DecisionMode::Separating);
    assert_eq!(d.intruders, 1);
    assert_eq!(d.constraints[0].kind, ConstraintKind::MoveApart);
}

#[test]
fn unusable_inputs_give_a_finite_decision_or_a_hold() {
    let params = Params::default();
    let mut own = agent(1, 0.0, 0.0, f64::NAN, 0.0);
    let bad = Neighbour {
        position: DVec3::new(f64::INFINITY, 0.0, 60.0),
        ..as_neighbour(&agent(2, 0.0, 0.0, 0.0, 0.0))
    };
    let d = decide(
        &params,
        &own,
        DVec3::new(f64::NAN, 1.0, 0.0),
        &[bad],
        &Obstacles::empty(),
    );
    assert!(d.chosen.is_finite());
    assert_eq!(d.neighbours_ignored, 1);
    own.position.x = f64::NAN;
    let d = decide(
        &params,
        &own,
        DVec3::new(5.0, 0.0, 0.0),
        &[],
        &Obstacles::empty(),
    );
    assert_eq!(d.fallback, Some(Fallback::InvalidOwnState));
    assert_eq!(d.chosen, DVec3::ZERO);
}

#[test]
fn the_same_inputs_give_the_same_decision() {
    let params = Params::default();
    let own = agent(1, 0.0, 0.0, 4.0, 1.0);
    // Overlapping, with the relative velocity that meets the centre in one step: the case in
    // which dodgy_2d would pick a random direction.
    let other = agent(2, 1.0, 0.0, 0.0, 1.0);
    let nb = as_neighbour(&other);
    let a = decide(
        &params,
        &own,
        DVec3::new(5.0, 0.0, 0.0),
        &[nb],
        &Obstacles::empty(),
    );
    let b = decide(
        &params,
        &own,
        DVec3::new(5.0, 0.0, 0.0),
        &[nb],
        &Obstacles::empty(),
    );
    assert_eq!(a, b);
}
