//! A pure round-stepping swarm for the fusion tests: no sockets, no threads, no clock.
//!
//! Each round `r` at sim time `t = r` s: every UAV that is not silent updates its own entry
//! (`gps_time_s = r` unless frozen), builds its heartbeat and the harness delivers it to its graph
//! neighbours (each copy may be lost, duplicated or reordered); then every UAV ends the interval.
#![allow(dead_code)] // each test binary uses a part of the harness
#![allow(clippy::needless_range_loop)] // index loops over several per-UAV arrays read best

use std::collections::VecDeque;

use mesh::{Fusion, FusionConfig};
use proto::uav_to_uav::{Entry, UavMode};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub mod wire;

use wire::Wire;

/// The ids of the paper's HIL swarm (§5): arbitrary, not indices.
pub const HIL_IDS: [u32; 8] = [113, 112, 110, 111, 25600, 102, 103, 107];

/// An entry for `id` at GPS time `t`, at a position that encodes both (to check what is held).
pub fn entry(id: u32, t: f64, position: [f64; 3]) -> Entry {
    Entry {
        id,
        valency: 0,
        total_known: 0,
        position,
        velocity: [1.0, 0.0, 0.0],
        gps_time_s: t,
        mode: UavMode::Mission,
        replacement_id: 0,
        target_id: 0,
        want_target_id: 0,
        cost: 0.0,
        status: 0,
        priority: 1,
    }
}

/// Undirected graph as adjacency lists over indices 0..n.
pub type Graph = Vec<Vec<usize>>;

fn from_edges(n: usize, edges: impl IntoIterator<Item = (usize, usize)>) -> Graph {
    let mut g = vec![Vec::new(); n];
    for (a, b) in edges {
        if a != b && !g[a].contains(&b) {
            g[a].push(b);
            g[b].push(a);
        }
    }
    g
}

/// Every UAV hears every other.
pub fn full(n: usize) -> Graph {
    from_edges(n, (0..n).flat_map(|a| (a + 1..n).map(move |b| (a, b))))
}

/// A line 0 – 1 – … – n-1 (Figure 2c).
pub fn line(n: usize) -> Graph {
    from_edges(n, (1..n).map(|b| (b - 1, b)))
}

/// A ring (Figure 2b).
pub fn ring(n: usize) -> Graph {
    from_edges(n, (0..n).map(|a| (a, (a + 1) % n)))
}

/// A binary tree, parent of k is (k-1)/2 (Figure 2a).
pub fn tree(n: usize) -> Graph {
    from_edges(n, (1..n).map(|k| ((k - 1) / 2, k)))
}

/// Pairs closer than `range` are linked.
pub fn range_graph(positions: &[[f64; 3]], range: f64) -> Graph {
    let n = positions.len();
    let close = |a: usize, b: usize| {
        let d: f64 = (0..3)
            .map(|k| (positions[a][k] - positions[b][k]).powi(2))
            .sum();
        d.sqrt() < range
    };
    from_edges(
        n,
        (0..n).flat_map(|a| {
            (a + 1..n)
                .filter(move |&b| close(a, b))
                .map(move |b| (a, b))
        }),
    )
}

/// Hop distances from `from` (usize::MAX when unreachable).
pub fn hops(g: &Graph, from: usize) -> Vec<usize> {
    let mut d = vec![usize::MAX; g.len()];
    d[from] = 0;
    let mut q = VecDeque::from([from]);
    while let Some(a) = q.pop_front() {
        for &b in &g[a] {
            if d[b] == usize::MAX {
                d[b] = d[a] + 1;
                q.push_back(b);
            }
        }
    }
    d
}

/// All-pairs hop distances.
pub fn all_hops(g: &Graph) -> Vec<Vec<usize>> {
    (0..g.len()).map(|a| hops(g, a)).collect()
}

/// Longest shortest path (usize::MAX when disconnected).
pub fn diameter(g: &Graph) -> usize {
    all_hops(g).iter().flatten().copied().max().unwrap_or(0)
}

/// How the air delivers heartbeats.
pub struct Air {
    /// Probability that one copy to one neighbour is lost.
    pub loss: f64,
    /// Probability that a delivered copy arrives twice.
    pub duplicate: f64,
    /// Shuffle the order of the deliveries within a round.
    pub shuffle: bool,
    /// Seeded generator (ChaCha8: the same stream everywhere).
    pub rng: ChaCha8Rng,
}

impl Air {
    /// Every copy arrives once, in order.
    pub fn perfect() -> Self {
        Self::lossy(0.0, 0)
    }

    /// Copies are lost with probability `loss`.
    pub fn lossy(loss: f64, seed: u64) -> Self {
        Self {
            loss,
            duplicate: 0.0,
            shuffle: false,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }
}

/// The swarm under test.
pub struct Swarm {
    /// UAV ids by index.
    pub ids: Vec<u32>,
    /// Fusion of each UAV.
    pub fusions: Vec<Fusion>,
    /// Who hears whom.
    pub graph: Graph,
    /// Position of each UAV (fixed; the entries carry it).
    pub positions: Vec<[f64; 3]>,
    /// Entries per heartbeat.
    pub max_entries: usize,
    /// Silent UAVs neither send nor update their own entry.
    pub silent: Vec<bool>,
    /// UAVs whose own entry is no longer updated (still broadcast).
    pub frozen: Vec<bool>,
    /// Rounds stepped so far.
    pub round: u64,
    /// When set, every heartbeat is sealed and opened on its way (see [`Swarm::over_the_wire`]).
    pub wire: Option<Wire>,
}

impl Swarm {
    /// A swarm of `ids` on `graph`, all positions at the origin unless set.
    pub fn new(ids: &[u32], graph: Graph, config: FusionConfig, max_entries: usize) -> Self {
        let n = ids.len();
        assert_eq!(graph.len(), n);
        Self {
            ids: ids.to_vec(),
            fusions: ids
                .iter()
                .map(|&id| Fusion::new(id, config).expect("valid config"))
                .collect(),
            graph,
            positions: vec![[0.0; 3]; n],
            max_entries,
            silent: vec![false; n],
            frozen: vec![false; n],
            round: 0,
            wire: None,
        }
    }

    /// Heartbeats as the payload sends them: as many entries as fit in a signed datagram of
    /// `budget` bytes, sealed and opened on their way.
    pub fn over_the_wire(mut self, budget: usize) -> Self {
        self.max_entries = proto::heartbeat_entries_for_budget(budget);
        self.wire = Some(Wire::new(&self.ids, budget));
        self
    }

    /// Steps one round (see the module docs).
    pub fn step(&mut self, air: &mut Air) {
        let t = self.round as f64;
        let n = self.ids.len();
        let mut heartbeats: Vec<Option<Vec<Entry>>> = vec![None; n];
        for i in 0..n {
            if self.silent[i] {
                continue;
            }
            if !self.frozen[i] {
                self.fusions[i].update_own(entry(self.ids[i], t, self.positions[i]));
            }
            let hb = self.fusions[i].heartbeat(self.max_entries);
            heartbeats[i] = Some(match &mut self.wire {
                Some(wire) => wire.carry(i, t, hb),
                None => hb,
            });
        }
        let mut deliveries: Vec<(usize, usize)> = Vec::new();
        for (from, hb) in heartbeats.iter().enumerate() {
            if hb.is_none() {
                continue;
            }
            for &to in &self.graph[from] {
                if self.silent[to] || air.rng.random_bool(air.loss) {
                    continue;
                }
                deliveries.push((from, to));
                if air.rng.random_bool(air.duplicate) {
                    deliveries.push((from, to));
                }
            }
        }
        if air.shuffle {
            deliveries.shuffle(&mut air.rng);
        }
        for (from, to) in deliveries {
            let hb = heartbeats[from].as_deref().unwrap_or_default();
            self.fusions[to].receive(t, self.ids[from], hb);
        }
        for f in &mut self.fusions {
            f.end_interval(t);
        }
        self.round += 1;
    }

    /// Steps `k` rounds.
    pub fn run(&mut self, k: usize, air: &mut Air) {
        for _ in 0..k {
            self.step(air);
        }
    }

    /// GPS time of `j`'s entry held by `i`.
    pub fn held(&self, i: usize, j: usize) -> Option<f64> {
        self.fusions[i].get(self.ids[j]).map(|e| e.gps_time_s)
    }

    /// Whether every UAV holds an entry of every other UAV.
    pub fn all_know_all(&self) -> bool {
        let n = self.ids.len();
        (0..n).all(|i| (0..n).all(|j| self.held(i, j).is_some()))
    }
}

/// Distinct ids drawn from `rng`, all above 100 (arbitrary u32s, not indices).
pub fn random_ids(n: usize, rng: &mut ChaCha8Rng) -> Vec<u32> {
    let mut ids = std::collections::BTreeSet::new();
    while ids.len() < n {
        ids.insert(rng.random_range(101..=40_000u32));
    }
    let mut ids: Vec<u32> = ids.into_iter().collect();
    ids.shuffle(rng);
    ids
}
