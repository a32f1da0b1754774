//! `to_toml` writes every form the schema has, and `parse` reads it back equal.

use scenario::{
    Fault, GcsTimeline, Land, Network, Obstacle, Params, PlantOptions, RouteMode, Scenario,
    StartMission, Topology, Uav, Variant,
};

fn uav(id: u32, x: f64) -> Uav {
    Uav {
        id,
        start: [x, -100.0],
        route: vec![[x, 0.0], [x, 100.0]],
        mode: RouteMode::Patrol,
        priority: 3,
        altitude_m: None,
    }
}

fn everything(topology: Topology) -> Scenario {
    Scenario {
        name: "all-forms".into(),
        description: "Every optional form \"quoted\"\nand a newline.".into(),
        duration_s: 123.25,
        seed: u64::MAX, // above i64::MAX: stored as the same bits
        params: Params {
            variant: Variant::Rvo,
            margin_m: 0.0,
            sample_hz: 20.0,
            ..Params::default()
        },
        network: Network {
            topology,
            loss: 0.125,
            latency_ms: 0.0,
            jitter_ms: 2.5,
        },
        uavs: vec![
            uav(0, -50.0),
            Uav {
                mode: RouteMode::Goto,
                altitude_m: Some(42.5),
                priority: 1,
                ..uav(7, 0.0)
            },
            uav(4_000_000_000, 50.0),
        ],
        obstacles: vec![
            Obstacle::Circle {
                center: [0.1, 50.0],
                radius_m: 1e-3,
            },
            // Concave ("C" opening east), away from every route.
            Obstacle::Polygon {
                vertices: vec![
                    [200.0, 0.0],
                    [210.0, 0.0],
                    [210.0, 3.0],
                    [203.0, 3.0],
                    [203.0, 7.0],
                    [210.0, 7.0],
                    [210.0, 10.0],
                    [200.0, 10.0],
                ],
            },
        ],
        faults: vec![
            Fault::Outage {
                uav: 7,
                from_s: 0.0,
                to_s: 1.5,
            },
            Fault::Loss {
                from_s: 10.0,
                to_s: 20.0,
                loss: 1.0,
            },
            Fault::Latency {
                from_s: 10.0,
                to_s: 120.0,
                extra_ms: 250.0,
            },
        ],
        gcs: GcsTimeline {
            launch_at_s: 1.0,
            start_mission: StartMission::AtS(30.0),
            recover_after_patrols: None,
            recover_at_s: Some(100.0),
            land: Land::AtS(110.0),
            command_retry_s: 0.5,
        },
        plant: PlantOptions {
            accel_limit_mps2: Some(3.0),
            lag_s: Some(0.25),
            wind_mps: [1.0, -2.0, 0.0],
            gust_mps: 0.75,
            gps_noise_m: 0.5,
        },
    }
}

#[test]
fn every_form_round_trips() {
    for topology in [
        Topology::Full,
        Topology::Range { range_m: 120.0 },
        Topology::Ring,
        Topology::Line,
        Topology::Tree { fanout: 2 },
        Topology::Explicit {
            edges: vec![(0, 7), (7, 4_000_000_000)],
        },
    ] {
        let s = everything(topology);
        let text = s.to_toml();
        let back = scenario::parse("all.toml", &text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, s, "{text}");
        assert_eq!(back.to_toml(), text);
    }
}

#[test]
fn defaults_are_the_papers_values() {
    let s = scenario::parse(
        "min.toml",
        "name = \"m\"\nduration_s = 60\n[[uav]]\nid = 1\nstart = [0, 0]\nroute = [[10, 0]]\n",
    )
    .unwrap();
    let p = &s.params;
    assert_eq!(
        (
            p.safe_distance_m,
            p.max_speed_mps,
            p.max_range_m,
            p.max_height_diff_m
        ),
        (15.0, 5.0, 75.0, 10.0)
    );
    assert_eq!(
        (p.heartbeat_hz, p.sample_hz, p.command_hz, p.margin_m),
        (1.0, 10.0, 4.0, 3.0)
    );
    assert_eq!(s.network, Network::default());
    assert_eq!(s.gcs, GcsTimeline::default());
    assert_eq!(s.plant, PlantOptions::default());
    assert_eq!(
        (s.uavs[0].mode, s.uavs[0].priority, s.seed),
        (RouteMode::Goto, 2, 0)
    );
}
