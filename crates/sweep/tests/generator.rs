//! The built-in random campaign: every run is a valid scenario that keeps the campaign's
//! constraints, and run k depends on k alone.

use scenario::{Fault, Obstacle, RouteMode, geometry};
use sweep::campaign::{self, Campaign, CampaignKind};

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 == 0.0 {
        0.0
    } else {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    };
    dist(p, [a[0] + t * dx, a[1] + t * dy])
}

/// Distance from `p` to the obstacle (0 inside).
fn clearance(p: [f64; 2], o: &Obstacle) -> f64 {
    match o {
        Obstacle::Circle { center, radius_m } => (dist(p, *center) - radius_m).max(0.0),
        Obstacle::Polygon { vertices } => {
            if geometry::in_polygon(p, vertices) {
                return 0.0;
            }
            (0..vertices.len())
                .map(|i| seg_dist(p, vertices[i], vertices[(i + 1) % vertices.len()]))
                .fold(f64::INFINITY, f64::min)
        }
    }
}

#[test]
fn random_runs_are_valid_and_keep_the_constraints() {
    let c = campaign::builtin("random-encounters").unwrap();
    assert_eq!(c.runs(), 1000);
    let CampaignKind::Random(spec) = &c.kind else {
        panic!("random-encounters is random")
    };
    let axes = c.axes();
    let mut layouts = std::collections::BTreeSet::new();
    let (mut obstacles, mut outages, mut realism, mut wind) = (0, 0, 0, 0);
    for k in 0..300 {
        let (s, params) = c.run(k).unwrap_or_else(|e| panic!("run {k}: {e}"));
        // What `hil check` does.
        let back = scenario::parse("check.toml", &s.to_toml()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back, s, "run {k} does not round-trip");
        assert_eq!(s.name, format!("random-encounters-{k}"));
        assert_eq!(params.keys().cloned().collect::<Vec<_>>().len(), axes.len());
        for a in &axes {
            assert!(params.contains_key(a), "run {k} lacks param {a}");
        }

        let n = s.uavs.len() as i64;
        assert!(
            (spec.uavs.count.lo..=spec.uavs.count.hi).contains(&n),
            "run {k}: {n} UAVs"
        );
        assert_eq!(params["uavs"], n);
        let area = params["area_m"].as_f64().unwrap();
        assert!(
            (spec.uavs.area_m.lo..=spec.uavs.area_m.hi).contains(&area),
            "run {k}: area {area}"
        );
        layouts.insert(params["layout"].as_str().unwrap().to_owned());
        let h = area / 2.0 + 1e-9;
        let spacing = spec.uavs.min_spacing_m - 1e-9;
        let goals: Vec<[f64; 2]> = s.uavs.iter().map(|u| *u.route.last().unwrap()).collect();
        for (i, u) in s.uavs.iter().enumerate() {
            assert!((1..=3).contains(&u.priority));
            for p in std::iter::once(&u.start).chain(&u.route) {
                assert!(p[0].abs() <= h && p[1].abs() <= h, "run {k}: {p:?} outside");
            }
            if u.mode == RouteMode::Patrol {
                assert_eq!(u.route.len(), 2);
            }
            for (j, v) in s.uavs[..i].iter().enumerate() {
                let d = dist(u.start, v.start);
                assert!(d >= spacing, "run {k}: starts {i}, {j} are {d} m apart");
                let d = dist(goals[i], goals[j]);
                assert!(d >= spacing, "run {k}: goals {i}, {j} are {d} m apart");
            }
        }

        let r = s.params.safe_distance_m + s.params.margin_m;
        let placed = s.obstacles.len() as i64;
        assert!(
            placed <= spec.obstacles.count.hi,
            "run {k}: {placed} obstacles"
        );
        assert_eq!(params["obstacles"], placed);
        obstacles += placed;
        for (oi, o) in s.obstacles.iter().enumerate() {
            for u in &s.uavs {
                for p in std::iter::once(&u.start).chain(&u.route) {
                    let c = clearance(*p, o);
                    assert!(
                        c >= r,
                        "run {k}: obstacle {oi} is {c} m from {p:?} (R = {r})"
                    );
                }
            }
        }

        let n_out = s
            .faults
            .iter()
            .filter(|f| matches!(f, Fault::Outage { .. }))
            .count() as i64;
        assert_eq!(n_out as usize, s.faults.len());
        let oc = spec.network.outage_count;
        assert!((oc.lo..=oc.hi).contains(&n_out), "run {k}: {n_out} outages");
        assert_eq!(params["outages"], n_out);
        outages += n_out;
        for f in &s.faults {
            if let Fault::Outage { from_s, to_s, .. } = f {
                let len = to_s - from_s;
                let l = spec.network.outage_length_s;
                assert!(
                    len >= l.lo - 0.011 && len <= l.hi + 0.011,
                    "run {k}: outage {len} s"
                );
            }
        }

        let loss = s.network.loss;
        assert!(loss >= spec.network.loss.lo && loss <= spec.network.loss.hi);
        assert_eq!(params["network.loss"], loss);
        if params["realism"] == true {
            realism += 1;
            let a = s.plant.accel_limit_mps2.unwrap();
            assert!((spec.plant.accel_limit_mps2.lo..=spec.plant.accel_limit_mps2.hi).contains(&a));
        } else {
            assert_eq!(s.plant.accel_limit_mps2, None);
            assert_eq!(s.plant.gps_noise_m, 0.0);
        }
        let w = s.plant.wind_mps[0].hypot(s.plant.wind_mps[1]);
        if params["wind"] == true {
            wind += 1;
            assert!(w <= spec.plant.wind_mps.hi + 0.01, "run {k}: wind {w}");
        } else {
            assert_eq!(w, 0.0);
            assert_eq!(s.plant.gust_mps, 0.0);
        }
        assert!(s.duration_s <= 3600.0 && s.duration_s > 0.0);
    }
    // The ranges are actually explored.
    assert_eq!(layouts.len(), 4, "{layouts:?}");
    assert!(obstacles > 200, "{obstacles} obstacles in 300 runs");
    assert!(outages > 150, "{outages} outages in 300 runs");
    assert!((100..200).contains(&realism), "realism in {realism} of 300");
    assert!((40..120).contains(&wind), "wind in {wind} of 300");
}

#[test]
fn run_k_depends_on_k_alone() {
    let a = campaign::builtin("random-encounters").unwrap();
    let b = campaign::builtin("random-encounters").unwrap();
    let forward: Vec<String> = (0..20).map(|k| a.run(k).unwrap().0.to_toml()).collect();
    // Another campaign value, in another order, one run at a time.
    for k in (0..20).rev() {
        assert_eq!(b.run(k).unwrap().0.to_toml(), forward[k as usize]);
        assert_eq!(a.run(k).unwrap(), a.run(k).unwrap());
    }
    assert_eq!(
        b.run(999).unwrap().0.to_toml(),
        a.run(999).unwrap().0.to_toml()
    );
    // Runs differ, and so do their seeds.
    assert_ne!(forward[0], forward[1]);
    assert_ne!(a.run(0).unwrap().0.seed, a.run(1).unwrap().0.seed);
    assert_eq!(a.run(3).unwrap().0.seed, campaign::run_seed(a.seed, 3));
    // Another campaign seed, other scenarios.
    let text = campaign::builtin_source("random-encounters")
        .unwrap()
        .replace("seed = 1", "seed = 2");
    let c = Campaign::parse(&text, std::path::Path::new("other.toml")).unwrap();
    assert_ne!(c.run(0).unwrap().0.to_toml(), forward[0]);
    // Past the end.
    let e = a.run(1000).unwrap_err();
    assert!(e.to_string().contains("run 1000 does not exist"), "{e}");
}

#[test]
fn builtins_parse_and_show_their_source() {
    for name in campaign::builtin_names() {
        let c = campaign::builtin(name).unwrap_or_else(|| {
            let src = campaign::builtin_source(name).unwrap();
            panic!(
                "{}",
                Campaign::parse(src, std::path::Path::new(name)).unwrap_err()
            )
        });
        assert_eq!(c.name, *name);
        assert!(!c.description.is_empty());
        assert_eq!(c.to_toml(), campaign::builtin_source(name).unwrap());
        assert!(c.runs() > 0);
    }
    assert!(campaign::builtin("nope").is_none());
}
