//! 500 UAVs whose heartbeats carry only what fits in the default 1400-byte datagram (15 entries),
//! sealed and opened on the real wire, with the payload's default 3 s maximum age.
//!
//! At 1 Hz an entry is at least h − 1 s old h hops away, so with a 3 s maximum age nothing travels
//! further than 4 hops, whatever the selection: in a range-limited 500-UAV mesh "everyone knows
//! everyone" cannot hold. What must hold, and is checked: the avoidance range is kept fresh (the
//! freshest-nearest part), farther UAVs come round within a rotation period (the rotating part),
//! and nothing is ever fresher than the hops allow.

#![allow(clippy::needless_range_loop)] // index loops over per-UAV arrays (ids, hops) read best

mod harness;

use std::collections::HashMap;

use harness::{Air, Swarm, all_hops, full, random_ids, range_graph};
use mesh::FusionConfig;
use mesh::select::rotating_slots;
use proto::{DEFAULT_HEARTBEAT_BUDGET, heartbeat_datagram_len, heartbeat_entries_for_budget};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const N: usize = 500;
const COLS: usize = 25;
/// Twice the paper's 15 m safe distance.
const SPACING_M: f64 = 30.0;
/// Hears the 8 grid neighbours (30 m and 42 m), not the next ring (60 m): shorter than the
/// avoidance range, so the avoidance depends on relayed entries.
const RADIO_RANGE_M: f64 = 50.0;
/// Neighbours the avoidance considers (the paper's 75 m).
const AVOIDANCE_RANGE_M: f64 = 75.0;
/// The payload's default `heartbeat_max_age_s`.
const MAX_AGE_S: f64 = 3.0;
/// Rounds simulated on the grid: two rotation periods after settling (checked below); a few
/// seconds in debug.
const ROUNDS: u64 = 22;
/// By round 4 entries have gone the 4 hops the maximum age allows: the tables stop growing and
/// the rotation runs over a steady set of ids.
const SETTLED: u64 = 5;

fn config() -> FusionConfig {
    FusionConfig {
        max_age_s: MAX_AGE_S,
        interval_s: 1.0,
    }
}

/// Grid cell (column, row) of UAV index `k`.
fn cell(k: usize) -> (i64, i64) {
    ((k % COLS) as i64, (k / COLS) as i64)
}

fn distance_m(a: usize, b: usize) -> f64 {
    let ((ax, ay), (bx, by)) = (cell(a), cell(b));
    SPACING_M * (((ax - bx).pow(2) + (ay - by).pow(2)) as f64).sqrt()
}

#[test]
fn full_mesh_of_500_knows_everyone_after_one_round() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let ids = random_ids(N, &mut rng);
    let mut swarm = Swarm::new(&ids, full(N), config(), 0).over_the_wire(DEFAULT_HEARTBEAT_BUDGET);
    swarm.run(2, &mut Air::perfect());
    for i in 0..N {
        let f = &swarm.fusions[i];
        assert_eq!((f.total_known() as usize, f.valency() as usize), (N, N - 1));
        // Every own entry is heard directly: nothing older than this round.
        assert!(f.neighbours(1.0).all(|(_, age)| age == 0.0));
    }
    let wire = swarm.wire.as_ref().expect("on the wire");
    let fit = heartbeat_entries_for_budget(DEFAULT_HEARTBEAT_BUDGET);
    assert_eq!(
        wire.most_entries, fit,
        "as many entries as fit in the budget"
    );
}

/// A 25 × 20 grid, 30 m apart, 8 radio neighbours each.
///
/// - Within the avoidance range (1 hop, or 2 hops through an orthogonal neighbour): held from
///   round 2 on, never older than 1 s. Each UAV's 8 neighbours' own entries are the only ones of
///   age bucket 0, and the 4 orthogonal ones are the nearest, so the 7 freshest-nearest slots
///   relay them every round.
/// - 3 hops away through such a relay, which holds the entry 1 s old all the time: once the tables
///   have settled, received 2 s old at least once every rotation period
///   `ceil(others known / rotating slots)`. A rotation that kept sending the same ids fails this.
/// - Every entry held is at least hops − 1 s old and at most the maximum age.
#[test]
fn grid_of_500_keeps_the_avoidance_range_fresh_and_rotates_the_rest() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let ids = random_ids(N, &mut rng);
    let index: HashMap<u32, usize> = ids.iter().enumerate().map(|(k, &id)| (id, k)).collect();
    let positions: Vec<[f64; 3]> = (0..N)
        .map(|k| {
            let (x, y) = cell(k);
            [x as f64 * SPACING_M, y as f64 * SPACING_M, 60.0]
        })
        .collect();
    let graph = range_graph(&positions, RADIO_RANGE_M);
    assert!(graph.iter().all(|n| n.len() <= 8) && graph[COLS + 1].len() == 8);
    let hops = all_hops(&graph);
    let mut swarm = Swarm::new(&ids, graph, config(), 0).over_the_wire(DEFAULT_HEARTBEAT_BUDGET);
    swarm.positions = positions;

    let near: Vec<(usize, usize)> = pairs(|i, j| distance_m(i, j) <= AVOIDANCE_RANGE_M);
    assert!(near.iter().all(|&(i, j)| hops[i][j] <= 2));
    // 3 hops away along a row or column, at most 2 across: a relay 2 hops from `j` through an
    // orthogonal neighbour of `j` is next to `i`.
    let far: Vec<(usize, usize)> = pairs(|i, j| {
        let ((ix, iy), (jx, jy)) = (cell(i), cell(j));
        let (dx, dy) = ((ix - jx).abs(), (iy - jy).abs());
        dx.max(dy) == 3 && dx.min(dy) <= 2
    });
    let mut last_fresh: Vec<u64> = vec![SETTLED; far.len()];
    let (mut worst_gap, mut most_others) = (0u64, 0usize);

    let mut air = Air::perfect();
    while swarm.round < ROUNDS {
        swarm.step(&mut air);
        let now = swarm.round as f64 - 1.0;
        for i in 0..N {
            let f = &swarm.fusions[i];
            most_others = most_others.max(f.total_known() as usize - 1);
            for (e, age) in f.neighbours(now) {
                let hop = hops[i][index[&e.id]] as f64;
                assert!(age >= hop - 1.0, "{i}: {} fresher than possible", e.id);
                assert!(age <= MAX_AGE_S, "{i}: {} kept {age} s", e.id);
            }
        }
        if swarm.round < 2 {
            continue;
        }
        for &(i, j) in &near {
            let age = swarm.held(i, j).map(|t| now - t);
            assert!(
                age.is_some_and(|a| a <= 1.0),
                "round {now}: {i} holds {j} ({:.0} m) {age:?} s old",
                distance_m(i, j)
            );
        }
        for (k, &(i, j)) in far.iter().enumerate() {
            if swarm.round > SETTLED && swarm.held(i, j).is_some_and(|t| now - t <= 2.0) {
                worst_gap = worst_gap.max(swarm.round - last_fresh[k]);
                last_fresh[k] = swarm.round;
            }
        }
    }
    let slots = heartbeat_entries_for_budget(DEFAULT_HEARTBEAT_BUDGET) - 1;
    let period = most_others.div_ceil(rotating_slots(slots)) as u64;
    assert!(
        ROUNDS >= SETTLED + 2 * period,
        "too few rounds to see {period}"
    );
    assert!(
        worst_gap <= period,
        "a 3-hop entry took {worst_gap} rounds (period {period})"
    );
    for (k, &(i, j)) in far.iter().enumerate() {
        let since = swarm.round - last_fresh[k];
        assert!(
            since <= period,
            "{i} went {since} rounds without {j} (period {period})"
        );
    }
    let wire = swarm.wire.as_ref().expect("on the wire");
    assert_eq!(wire.largest, heartbeat_datagram_len(slots + 1));
    println!(
        "500 UAVs on a grid: {} B datagrams ({} entries); at most {most_others} others known; \
         3-hop entries refreshed every {worst_gap} rounds at worst (rotation period {period})",
        wire.largest, wire.most_entries
    );
}

/// Ordered pairs (i, j), i ≠ j, for which `keep` holds.
fn pairs(keep: impl Fn(usize, usize) -> bool) -> Vec<(usize, usize)> {
    (0..N)
        .flat_map(|i| (0..N).map(move |j| (i, j)))
        .filter(|&(i, j)| i != j && keep(i, j))
        .collect()
}
