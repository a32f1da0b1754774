//! Theorem 1 on the weakly connected graphs of Figure 2: full mesh, tree, ring and line of 8 UAVs.

#![allow(clippy::needless_range_loop)] // index loops over per-UAV arrays (ids, hops) read best

mod harness;

use harness::{Air, Graph, HIL_IDS, Swarm, all_hops, diameter, full, line, ring, tree};
use mesh::FusionConfig;

const ONE_HZ: f64 = 1.0;

fn config(max_age_s: f64) -> FusionConfig {
    FusionConfig {
        max_age_s,
        interval_s: ONE_HZ,
    }
}

fn graphs() -> Vec<(&'static str, Graph, usize)> {
    // (name, graph, its diameter: worked out by hand, checked against BFS)
    vec![
        ("full", full(8), 1),
        ("tree", tree(8), 5),
        ("ring", ring(8), 4),
        ("line", line(8), 7),
    ]
}

#[test]
fn diameters_are_as_drawn() {
    for (name, g, d) in graphs() {
        assert_eq!(diameter(&g), d, "{name}");
    }
}

/// Static information: every UAV sets its entry once; after diameter-many rounds all tables hold
/// every UAV's entry, and one round earlier some pair does not know each other yet.
#[test]
fn static_entries_reach_consensus_in_diameter_rounds() {
    for (name, g, d) in graphs() {
        let mut swarm = Swarm::new(&HIL_IDS, g, config(100.0), 64);
        for (i, p) in swarm.positions.iter_mut().enumerate() {
            *p = [i as f64 * 10.0, 0.0, 60.0];
        }
        let mut air = Air::perfect();
        swarm.step(&mut air); // round 0: own entries at gps 0, heard by direct neighbours
        swarm.frozen.fill(true);
        if d > 1 {
            swarm.run(d - 2, &mut air); // d - 1 rounds in all
            assert!(!swarm.all_know_all(), "{name}: complete before {d} rounds");
            swarm.step(&mut air);
        }
        for i in 0..8 {
            for j in 0..8 {
                let e = swarm.fusions[i].get(HIL_IDS[j]).unwrap_or_else(|| {
                    panic!(
                        "{name}: UAV {} lacks {} after {d} rounds",
                        HIL_IDS[i], HIL_IDS[j]
                    )
                });
                assert_eq!((e.gps_time_s, e.position[0]), (0.0, j as f64 * 10.0));
            }
            assert_eq!(swarm.fusions[i].total_known(), 8, "{name}");
        }
    }
}

/// Moving information (gps_time = round): after round r ≥ diameter, UAV i holds UAV j's entry of
/// round r - (hops(i, j) - 1): the latest that can have reached it, never older.
#[test]
fn every_uav_holds_the_latest_reachable_entry() {
    for (name, g, d) in graphs() {
        let hops = all_hops(&g);
        let mut swarm = Swarm::new(&HIL_IDS, g.clone(), config(100.0), 64);
        let mut air = Air::perfect();
        swarm.run(d, &mut air);
        for _ in 0..5 {
            let r = swarm.round as f64 - 1.0;
            for i in 0..8 {
                for j in (0..8).filter(|&j| j != i) {
                    let want = r - (hops[i][j] as f64 - 1.0);
                    assert_eq!(swarm.held(i, j), Some(want), "{name}: {i} holds {j}");
                }
                let f = &swarm.fusions[i];
                assert_eq!(f.valency() as usize, g[i].len(), "{name}: valency of {i}");
                assert_eq!(f.total_known(), 8);
            }
            swarm.step(&mut air);
        }
    }
}

/// Reordering and duplicating deliveries within a round changes nothing.
#[test]
fn reorder_and_duplication_do_not_change_the_tables() {
    for (name, g, d) in graphs() {
        let mut plain = Swarm::new(&HIL_IDS, g.clone(), config(100.0), 64);
        let mut mixed = Swarm::new(&HIL_IDS, g, config(100.0), 64);
        let mut calm = Air::perfect();
        let mut rough = Air {
            duplicate: 0.5,
            shuffle: true,
            ..Air::lossy(0.0, 7)
        };
        for _ in 0..d + 3 {
            plain.step(&mut calm);
            mixed.step(&mut rough);
            for i in 0..8 {
                for &id in &HIL_IDS {
                    assert_eq!(plain.fusions[i].get(id), mixed.fusions[i].get(id), "{name}");
                }
                assert_eq!(plain.fusions[i].valency(), mixed.fusions[i].valency());
            }
        }
    }
}

/// With 30 % of the copies lost, static entries still reach consensus, and moving entries stay
/// known with bounded staleness, for several seeds.
#[test]
fn converges_with_thirty_percent_loss() {
    for seed in 0..5u64 {
        for (name, g, d) in graphs() {
            let hops = all_hops(&g);
            let mut swarm = Swarm::new(&HIL_IDS, g.clone(), config(30.0), 64);
            let mut air = Air::lossy(0.3, seed);
            // Static: own entries frozen after round 0.
            swarm.step(&mut air);
            swarm.frozen.fill(true);
            let mut rounds = 1;
            while !swarm.all_know_all() {
                assert!(rounds < 40, "{name} seed {seed}: no consensus in 40 rounds");
                swarm.step(&mut air);
                rounds += 1;
            }
            assert!(rounds >= d, "{name}: faster than the diameter");

            // Moving: every entry stays known, never older than the loss-free staleness + 20 s.
            let mut swarm = Swarm::new(&HIL_IDS, g, config(30.0), 64);
            swarm.run(30, &mut air);
            let mut worst = 0.0f64;
            for _ in 0..50 {
                swarm.step(&mut air);
                let now = swarm.round as f64 - 1.0;
                for i in 0..8 {
                    for j in (0..8).filter(|&j| j != i) {
                        let held = swarm
                            .held(i, j)
                            .unwrap_or_else(|| panic!("{name} seed {seed}: {i} lost {j}"));
                        let age = now - held;
                        assert!(age >= hops[i][j] as f64 - 1.0, "fresher than possible");
                        worst = worst.max(age - (hops[i][j] as f64 - 1.0));
                    }
                }
            }
            assert!(
                worst <= 20.0,
                "{name} seed {seed}: extra staleness {worst} s"
            );
            println!(
                "{name} seed {seed}: consensus after {rounds} rounds, extra staleness ≤ {worst} s"
            );
        }
    }
}

/// A UAV that goes silent: its entry ages everywhere and is dropped after `max_age_s`, and no
/// relay brings it back; when it speaks again it is known again.
#[test]
fn silent_uav_ages_and_is_dropped() {
    // At 1 Hz an entry crosses the line's 7 hops in 6 s: a smaller maximum age would drop it
    // before the far end hears it, and the ends would never know each other. 7 s leaves one spare.
    let max_age = 7.0;
    for (name, g, d) in graphs() {
        assert!((d - 1) as f64 <= max_age, "{name}: diameter {d}");
        // Id 107: an end of the line and a leaf of the tree, so its silence splits no graph and
        // the others must keep knowing each other.
        let k = 7;
        let mut swarm = Swarm::new(&HIL_IDS, g, config(max_age), 64);
        let mut air = Air::perfect();
        swarm.run(d + 2, &mut air);
        let s = swarm.round; // silent from this round: last own entry at gps s - 1
        swarm.silent[k] = true;
        for extra in 0..max_age as u64 {
            swarm.step(&mut air);
            let now = swarm.round as f64 - 1.0;
            for i in (0..8).filter(|&i| i != k) {
                let age = swarm.fusions[i]
                    .neighbours(now)
                    .find(|(e, _)| e.id == HIL_IDS[k])
                    .map(|(_, age)| age);
                assert!(
                    age.is_some(),
                    "{name}: {i} dropped {k} early (round s+{extra})"
                );
                assert!(age <= Some(max_age));
            }
        }
        let now = swarm.round as f64 - 1.0;
        assert_eq!(
            now - (s as f64 - 1.0),
            max_age,
            "last round with the entry at max age"
        );
        for _ in 0..20 {
            swarm.step(&mut air);
            for i in (0..8).filter(|&i| i != k) {
                assert_eq!(swarm.held(i, k), None, "{name}: {i} still holds {k}");
                assert_eq!(swarm.fusions[i].total_known(), 7);
            }
        }
        swarm.silent[k] = false;
        swarm.run(d, &mut air);
        assert!(swarm.all_know_all(), "{name}: not known again");
    }
}
