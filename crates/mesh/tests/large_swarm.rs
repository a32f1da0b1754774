//! 500 UAVs with 20 entries per heartbeat: the rotating selection still spreads every entry.

#![allow(clippy::needless_range_loop)] // index loops over per-UAV arrays (ids, hops) read best

mod harness;

use harness::{Air, Swarm, all_hops, diameter, full, random_ids, range_graph};
use mesh::FusionConfig;
use mesh::select::rotating_slots;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const N: usize = 500;
const PER_HEARTBEAT: usize = 20;

/// Rounds within which a UAV that knows all others sends each of them at least once.
fn rotation_period() -> usize {
    (N - 1).div_ceil(rotating_slots(PER_HEARTBEAT - 1))
}

#[test]
fn full_mesh_of_500_knows_everyone_after_one_round() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let ids = random_ids(N, &mut rng);
    let config = FusionConfig {
        max_age_s: 5.0,
        interval_s: 1.0,
    };
    let mut swarm = Swarm::new(&ids, full(N), config, PER_HEARTBEAT);
    let mut air = Air::perfect();
    swarm.run(2, &mut air);
    for i in 0..N {
        let f = &swarm.fusions[i];
        assert_eq!((f.total_known() as usize, f.valency() as usize), (N, N - 1));
        // Every own entry is heard directly: nothing older than this round.
        assert!(f.neighbours(1.0).all(|(_, age)| age == 0.0));
    }
}

/// A range graph (random positions, 250 m radio range, about 24 neighbours, diameter about 12):
/// every UAV comes to know every other, and then UAV j's entry at UAV i is never older than
/// (hops(i, j) - 1) × rotation period: each relay sends each id at least once per period.
#[test]
fn range_graph_of_500_converges_with_bounded_staleness() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let ids = random_ids(N, &mut rng);
    let positions: Vec<[f64; 3]> = (0..N)
        .map(|_| {
            [
                rng.random_range(0.0..2000.0),
                rng.random_range(0.0..2000.0),
                60.0,
            ]
        })
        .collect();
    let graph = range_graph(&positions, 250.0);
    let diam = diameter(&graph);
    assert!(diam < usize::MAX, "the range graph must be connected");
    let hops = all_hops(&graph);
    let period = rotation_period();
    let bound = |i: usize, j: usize| ((hops[i][j] - 1) * period) as f64;
    let worst_bound = ((diam - 1) * period) as f64;
    let config = FusionConfig {
        max_age_s: worst_bound + 1.0,
        interval_s: 1.0,
    };
    let mut swarm = Swarm::new(&ids, graph, config, PER_HEARTBEAT);
    swarm.positions = positions;
    let mut air = Air::perfect();

    // Checking all 249 500 pairs is most of the cost in a debug build: check every 5th round.
    let mut rounds = 0;
    while rounds % 5 != 0 || !swarm.all_know_all() {
        assert!(
            rounds <= 2 * diam * period,
            "not converged after {rounds} rounds"
        );
        swarm.step(&mut air);
        rounds += 1;
    }
    let mut worst_age = 0.0f64;
    let mut worst_near = 0.0f64;
    for k in 1..=period {
        swarm.step(&mut air);
        if k % 5 != 0 {
            continue;
        }
        let now = swarm.round as f64 - 1.0;
        for i in 0..N {
            for j in (0..N).filter(|&j| j != i) {
                let age = now - swarm.held(i, j).expect("known");
                assert!(
                    age <= bound(i, j),
                    "{i} holds {j} {age} s old, bound {}",
                    bound(i, j)
                );
                worst_age = worst_age.max(age);
                if hops[i][j] == 2 {
                    worst_near = worst_near.max(age);
                }
            }
        }
    }
    println!(
        "500 UAVs, range graph: diameter {diam}, rotation period {period} rounds, all know all \
         within {rounds} rounds; worst staleness {worst_age} s (bound {worst_bound} s), \
         worst at 2 hops {worst_near} s (bound {period} s)"
    );
}
