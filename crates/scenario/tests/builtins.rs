//! The built-in scenarios: they parse, round-trip, and hold what the paper and DESIGN.md say.

use scenario::{
    Fault, GcsTimeline, Land, Obstacle, RouteMode, StartMission, Topology, builtin, builtin_names,
    geometry,
};

#[test]
fn every_builtin_round_trips_through_to_toml() {
    for name in builtin_names() {
        let s = builtin(name).unwrap_or_else(|| panic!("{name} does not parse"));
        let text = s.to_toml();
        let back = scenario::parse("roundtrip.toml", &text)
            .unwrap_or_else(|e| panic!("{name}:\n{e}\n{text}"));
        assert_eq!(back, s, "{name}");
    }
}

#[test]
fn builtins_keep_starts_apart_and_routes_out_of_obstacles() {
    for name in builtin_names() {
        let s = builtin(name).unwrap();
        for (i, a) in s.uavs.iter().enumerate() {
            for b in &s.uavs[..i] {
                let d = geometry::distance(a.start, b.start);
                assert!(
                    d >= s.params.safe_distance_m,
                    "{name}: UAVs {} and {} start {d} m apart",
                    a.id,
                    b.id
                );
            }
            for p in a.route.iter().chain([&a.start]) {
                for o in &s.obstacles {
                    let inside = match o {
                        Obstacle::Circle { center, radius_m } => {
                            geometry::in_circle(*p, *center, *radius_m)
                        }
                        Obstacle::Polygon { vertices } => geometry::in_polygon(*p, vertices),
                    };
                    assert!(!inside, "{name}: UAV {} point {p:?} inside {o:?}", a.id);
                }
            }
        }
    }
}

#[test]
fn crossing_patrol_matches_the_design() {
    let s = builtin(scenario::DEFAULT_SCENARIO).unwrap();
    assert_eq!(s.name, "hils-crossing-patrol");
    assert_eq!(s.duration_s, 900.0);
    let p = &s.params;
    assert_eq!(
        (p.safe_distance_m, p.heartbeat_hz, p.sample_hz, p.command_hz),
        (15.0, 1.0, 10.0, 4.0)
    );
    assert_eq!(p.cruise_altitude_m, 60.0);
    let ids: Vec<u32> = s.uavs.iter().map(|u| u.id).collect();
    assert_eq!(ids, [113, 112, 110, 111, 25600, 102, 103, 107]);
    for (u, lane) in s.uavs[..5].iter().zip([-80.0, -40.0, 0.0, 40.0, 80.0]) {
        assert_eq!(u.start, [-260.0, lane]);
        assert_eq!(u.route, vec![[-200.0, lane], [200.0, lane]]);
        assert_eq!(u.mode, RouteMode::Patrol);
    }
    for (u, lane) in s.uavs[5..].iter().zip([-40.0, 0.0, 40.0]) {
        assert_eq!(u.start, [lane, -260.0]);
        assert_eq!(u.route, vec![[lane, -200.0], [lane, 200.0]]);
        assert_eq!(u.mode, RouteMode::Patrol);
    }
    assert_eq!(
        s.gcs,
        GcsTimeline {
            launch_at_s: 0.0,
            start_mission: StartMission::AtAltitude,
            recover_after_patrols: Some(2),
            recover_at_s: None,
            land: Land::AtLaunch,
            command_retry_s: 1.0
        }
    );
    assert!(s.obstacles.is_empty() && s.faults.is_empty());
    assert_eq!(s.network.topology, Topology::Full);
}

#[test]
fn paper_cases_follow_the_tables() {
    // Case 1, Table 3 row "UAV 8 (-280, -70)": x = E = -70, y = N = -280; six patrol waypoints.
    let c1 = builtin("paper-case1").unwrap();
    assert_eq!(c1.uavs.len(), 10);
    let u8 = &c1.uavs[8];
    assert_eq!(
        (u8.id, u8.start, u8.route.len(), u8.mode),
        (8, [-70.0, -280.0], 6, RouteMode::Patrol)
    );
    let patrol: Vec<u32> = c1
        .uavs
        .iter()
        .filter(|u| u.mode == RouteMode::Patrol)
        .map(|u| u.id)
        .collect();
    assert_eq!(patrol, [4, 5, 6, 8]);
    assert_eq!(
        c1.obstacles,
        vec![Obstacle::Circle {
            center: [0.0, 0.0],
            radius_m: 30.0
        }]
    );

    let c2 = builtin("paper-case2").unwrap();
    assert!(matches!(&c2.obstacles[..], [Obstacle::Polygon { vertices }] if vertices.len() == 4));

    // Case 3: UAV 0 from (-250, -250) to Table 5's (N 1, E 110); UAV 1 from (E 350, N 100).
    let c3 = builtin("paper-case3").unwrap();
    assert_eq!(
        (c3.uavs[0].start, c3.uavs[0].route.clone()),
        ([-250.0, -250.0], vec![[110.0, 1.0]])
    );
    assert_eq!(
        (c3.uavs[1].start, c3.uavs[1].route.clone()),
        ([350.0, 100.0], vec![[0.0, -50.0]])
    );
    assert_eq!(
        c3.faults,
        vec![Fault::Outage {
            uav: 1,
            from_s: 75.0,
            to_s: 77.0
        }]
    );

    // Case 4: seven UAVs on a 200 m circle, each to the opposite point, past a circle at the centre.
    let c4 = builtin("paper-case4").unwrap();
    assert_eq!(c4.uavs.len(), 7);
    for u in &c4.uavs {
        let r = geometry::distance(u.start, [0.0, 0.0]);
        assert!((r - 200.0).abs() < 3.0, "UAV {} at radius {r}", u.id);
        assert_eq!(u.route, vec![[-u.start[0], -u.start[1]]]);
        assert_eq!(u.mode, RouteMode::Goto);
    }
    assert_eq!(
        (
            c4.params.max_range_m,
            c4.params.safe_distance_m,
            c4.params.max_speed_mps
        ),
        (75.0, 15.0, 5.0)
    );
    assert!(matches!(
        c4.obstacles[..],
        [Obstacle::Circle {
            center: [0.0, 0.0],
            ..
        }]
    ));
}

#[test]
fn builtin_sources_document_every_key_they_set() {
    // The built-ins are what users copy: each key line is preceded by a comment (or belongs to a
    // [[uav]] block, which the block comment above the first one documents).
    for name in builtin_names() {
        let text = scenario::builtin_source(name).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let mut in_uav = false;
        for (i, l) in lines.iter().enumerate() {
            let l = l.trim();
            if l.starts_with('[') {
                in_uav = l == "[[uav]]";
                continue;
            }
            if l.is_empty()
                || l.starts_with('#')
                || in_uav
                || [
                    "kind", "center", "radius_m", "vertices", "uav", "from_s", "to_s",
                ]
                .iter()
                .any(|k| l.starts_with(k))
            {
                continue;
            }
            let prev = lines[..i]
                .iter()
                .rev()
                .find(|p| !p.trim().is_empty())
                .map_or("", |p| p.trim());
            assert!(
                prev.starts_with('#') || prev.starts_with('['),
                "{name}:{}: `{l}` has no comment above it",
                i + 1
            );
        }
    }
}
