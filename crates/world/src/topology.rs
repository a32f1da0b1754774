//! Which UAVs can hear each other: the graphs of the paper's Figure 2 and a few more.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use crate::error::AirConfigError;

/// The link graph of the mesh. Links are undirected.
///
/// `Ring`, `Line` and `Tree` are built over the UAV ids in the order given to
/// [`crate::Air::new`]; with ids `[a, b, c, d]`:
/// - `Line`: a–b, b–c, c–d;
/// - `Ring`: the line plus d–a (for three or more UAVs);
/// - `Tree { fanout: 2 }`: the heap layout, a–b, a–c, b–d (node i's parent is (i − 1) / fanout).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", try_from = "RawTopology")]
pub enum Topology {
    /// Every UAV hears every other.
    Full,
    /// Every UAV hears those within `range_m` (3-D distance between true positions).
    Range {
        /// Radio range (m).
        range_m: f64,
    },
    /// Each UAV hears its two neighbours in the id order, the last closing the ring.
    Ring,
    /// Each UAV hears its neighbours in the id order; the ends hear one each.
    Line,
    /// A tree in heap layout over the id order: the first id is the root.
    Tree {
        /// Children per node (>= 1; 1 is a line).
        fanout: usize,
    },
    /// Exactly these links.
    Explicit {
        /// Undirected links as pairs of UAV ids.
        edges: Vec<(u32, u32)>,
    },
}

/// The serde form, flat so that unknown or misplaced fields are errors for every kind
/// (serde ignores extra fields of unit variants in internally tagged enums).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTopology {
    kind: Kind,
    range_m: Option<f64>,
    fanout: Option<usize>,
    edges: Option<Vec<(u32, u32)>>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum Kind {
    Full,
    Range,
    Ring,
    Line,
    Tree,
    Explicit,
}

impl TryFrom<RawTopology> for Topology {
    type Error = String;

    fn try_from(raw: RawTopology) -> Result<Self, String> {
        let RawTopology {
            kind,
            range_m,
            fanout,
            edges,
        } = raw;
        let topology = match (kind, range_m, fanout, edges) {
            (Kind::Full, None, None, None) => Topology::Full,
            (Kind::Ring, None, None, None) => Topology::Ring,
            (Kind::Line, None, None, None) => Topology::Line,
            (Kind::Range, Some(range_m), None, None) => Topology::Range { range_m },
            (Kind::Tree, None, Some(fanout), None) => Topology::Tree { fanout },
            (Kind::Explicit, None, None, Some(edges)) => Topology::Explicit { edges },
            (kind, ..) => {
                let wants = match kind {
                    Kind::Full | Kind::Ring | Kind::Line => "no other field",
                    Kind::Range => "exactly the field `range_m`",
                    Kind::Tree => "exactly the field `fanout`",
                    Kind::Explicit => "exactly the field `edges`",
                };
                return Err(format!("this topology kind takes {wants}"));
            }
        };
        Ok(topology)
    }
}

/// The topology resolved over concrete ids: an index map and, unless full, an adjacency matrix.
#[derive(Debug, Clone)]
pub(crate) struct Links {
    ids: Vec<u32>,
    index: HashMap<u32, usize>,
    /// Row-major n×n; `None` means every pair is linked (Full and Range).
    matrix: Option<Vec<bool>>,
    /// Range limit, for `Topology::Range`.
    range_m: Option<f64>,
}

impl Links {
    pub(crate) fn new(topology: &Topology, ids: &[u32]) -> Result<Self, AirConfigError> {
        let mut index = HashMap::with_capacity(ids.len());
        for (i, &id) in ids.iter().enumerate() {
            if index.insert(id, i).is_some() {
                return Err(AirConfigError::DuplicateId(id));
            }
        }
        let n = ids.len();
        let mut links = Self {
            ids: ids.to_vec(),
            index,
            matrix: None,
            range_m: None,
        };
        let mut pairs: Vec<(usize, usize)> = Vec::new();
        match topology {
            Topology::Full => return Ok(links),
            Topology::Range { range_m } => {
                if !(range_m.is_finite() && *range_m > 0.0) {
                    return Err(AirConfigError::Range(*range_m));
                }
                links.range_m = Some(*range_m);
                return Ok(links);
            }
            Topology::Line => pairs.extend((1..n).map(|i| (i - 1, i))),
            Topology::Ring => {
                pairs.extend((1..n).map(|i| (i - 1, i)));
                // Two UAVs already share their one link; closing it again would be a no-op.
                if n >= 3 {
                    pairs.push((n - 1, 0));
                }
            }
            Topology::Tree { fanout } => {
                if *fanout == 0 {
                    return Err(AirConfigError::TreeFanout);
                }
                pairs.extend((1..n).map(|i| ((i - 1) / fanout, i)));
            }
            Topology::Explicit { edges } => {
                for &(a, b) in edges {
                    if a == b {
                        return Err(AirConfigError::SelfLoop(a));
                    }
                    let idx = |x: u32| {
                        links
                            .index
                            .get(&x)
                            .copied()
                            .ok_or(AirConfigError::EdgeUnknownUav { a, b, unknown: x })
                    };
                    pairs.push((idx(a)?, idx(b)?));
                }
            }
        }
        let mut matrix = vec![false; n * n];
        for (i, j) in pairs {
            matrix[i * n + j] = true;
            matrix[j * n + i] = true;
        }
        links.matrix = Some(matrix);
        Ok(links)
    }

    pub(crate) fn ids(&self) -> &[u32] {
        &self.ids
    }

    pub(crate) fn index_of(&self, id: u32) -> Option<usize> {
        self.index.get(&id).copied()
    }

    pub(crate) fn range_m(&self) -> Option<f64> {
        self.range_m
    }

    /// Whether indices i and j are linked by the graph (range not considered).
    pub(crate) fn linked_idx(&self, i: usize, j: usize) -> bool {
        if i == j {
            return false;
        }
        match &self.matrix {
            None => true,
            Some(m) => m[i * self.ids.len() + j],
        }
    }

    /// Whether two ids are linked by the graph (range not considered; unknown ids are not linked).
    pub(crate) fn linked(&self, a: u32, b: u32) -> bool {
        match (self.index_of(a), self.index_of(b)) {
            (Some(i), Some(j)) => self.linked_idx(i, j),
            _ => false,
        }
    }
}
