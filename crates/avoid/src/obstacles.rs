//! Static obstacles (sections 3.3.2 and 3.3.3), preprocessed once.

use glam::DVec2;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::params::{Params, ParamsError};
use crate::polygon;

/// A static obstacle as a user describes it (x east, y north, metres).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObstacleShape {
    /// A circle (section 3.3.2).
    Circle {
        /// Centre.
        center: DVec2,
        /// Radius of the obstacle itself, before the safe width is added.
        radius_m: f64,
    },
    /// A simple polygon, convex or not, in either winding (section 3.3.3).
    Polygon {
        /// Vertices; the closing edge is implied (a repeated first vertex is tolerated).
        vertices: Vec<DVec2>,
    },
}

/// Why [`Obstacles::new`] rejected an obstacle list. `index` is the position in the slice.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ObstacleError {
    /// The parameters used for the expansion are invalid.
    #[error("invalid parameters: {0}")]
    Params(#[from] ParamsError),
    /// A coordinate or radius is NaN or infinite.
    #[error("obstacle {index}: a coordinate or the radius is not a finite number")]
    NotFinite {
        /// Position of the obstacle in the input slice.
        index: usize,
    },
    /// A circle has a negative radius.
    #[error("obstacle {index}: negative radius {radius_m} m")]
    NegativeRadius {
        /// Position of the obstacle in the input slice.
        index: usize,
        /// The rejected radius.
        radius_m: f64,
    },
    /// A polygon has fewer than three distinct, non-collinear vertices.
    #[error("obstacle {index}: a polygon needs at least 3 distinct vertices, got {count}")]
    TooFewVertices {
        /// Position of the obstacle in the input slice.
        index: usize,
        /// Distinct, non-collinear vertices found.
        count: usize,
    },
    /// A polygon encloses no area.
    #[error("obstacle {index}: the polygon has zero area")]
    ZeroArea {
        /// Position of the obstacle in the input slice.
        index: usize,
    },
    /// Two edges of a polygon cross or touch (edge `i` joins vertex `i` and `i + 1` of the
    /// cleaned vertex list).
    #[error("obstacle {index}: polygon edges {edge_a} and {edge_b} intersect")]
    SelfIntersecting {
        /// Position of the obstacle in the input slice.
        index: usize,
        /// First edge.
        edge_a: usize,
        /// Second edge.
        edge_b: usize,
    },
}

/// A circle after preprocessing.
#[derive(Clone, Debug)]
pub(crate) struct CircleObstacle {
    pub index: usize,
    pub center: DVec2,
    pub radius: f64,
}

/// One convex piece of a polygon after preprocessing.
#[derive(Clone, Debug)]
pub(crate) struct Piece {
    pub obstacle: usize,
    pub original: Vec<DVec2>,
    pub expanded: Vec<DVec2>,
    /// Outward unit normal and offset of each edge of `expanded`: inside iff `n·x <= d` for all.
    pub edges: Vec<(DVec2, f64)>,
    /// Centroid of `expanded` (equations 6–8), the end of the ray of Figure 12.
    pub centroid: DVec2,
    /// A circle around `expanded`, for the range check of Step 4.
    pub bound_radius: f64,
}

/// Static obstacles, preprocessed once by [`Obstacles::new`]: circles, and polygons split into
/// convex pieces (Hertel–Mehlhorn over geo's ear-cut triangles) that are each expanded by the
/// safe width `R = safe_distance_m` plus `margin_m` (rounded corners, circumscribed), with
/// their centroids.
/// The expansion width is fixed here; `decide` reads only `obstacle_tau_s` and
/// `obstacle_range_m` from its own parameters.
#[derive(Clone, Debug, Default)]
pub struct Obstacles {
    pub(crate) circles: Vec<CircleObstacle>,
    pub(crate) pieces: Vec<Piece>,
    polygons: Vec<(usize, Vec<DVec2>)>,
    pub(crate) safe_width: f64,
    pub(crate) margin: f64,
}

/// A read-only view of one convex piece, for plots and replay.
#[derive(Clone, Copy, Debug)]
pub struct ConvexPiece<'a> {
    /// Index of the polygon in the slice given to [`Obstacles::new`].
    pub obstacle: usize,
    /// The piece of the original polygon (counter-clockwise).
    pub original: &'a [DVec2],
    /// The piece expanded by the safe width and the margin (counter-clockwise, convex).
    pub expanded: &'a [DVec2],
    /// Centroid of the expanded piece (equations 6–8).
    pub centroid: DVec2,
}

impl Obstacles {
    /// Validates and preprocesses `shapes` with the safe width and margin of `params`.
    pub fn new(shapes: &[ObstacleShape], params: &Params) -> Result<Self, ObstacleError> {
        let params = params.clone().validated()?;
        let width = params.safe_distance_m + params.margin_m;
        let mut out = Obstacles {
            safe_width: params.safe_distance_m,
            margin: params.margin_m,
            ..Obstacles::default()
        };
        for (index, shape) in shapes.iter().enumerate() {
            match shape {
                ObstacleShape::Circle { center, radius_m } => {
                    if !center.is_finite() || !radius_m.is_finite() {
                        return Err(ObstacleError::NotFinite { index });
                    }
                    if *radius_m < 0.0 {
                        return Err(ObstacleError::NegativeRadius {
                            index,
                            radius_m: *radius_m,
                        });
                    }
                    out.circles.push(CircleObstacle {
                        index,
                        center: *center,
                        radius: *radius_m,
                    });
                }
                ObstacleShape::Polygon { vertices } => {
                    if vertices.iter().any(|v| !v.is_finite()) {
                        return Err(ObstacleError::NotFinite { index });
                    }
                    let mut v = match polygon::clean(vertices) {
                        Ok(v) => v,
                        Err(_) if polygon::signed_area(vertices).abs() < 1e-6 => {
                            return Err(ObstacleError::ZeroArea { index });
                        }
                        Err(at) => {
                            let n = vertices.len().max(1);
                            return Err(ObstacleError::SelfIntersecting {
                                index,
                                edge_a: (at + n - 1) % n,
                                edge_b: at,
                            });
                        }
                    };
                    if v.len() < 3 {
                        return Err(ObstacleError::TooFewVertices {
                            index,
                            count: v.len(),
                        });
                    }
                    if let Some((edge_a, edge_b)) = polygon::self_intersection(&v) {
                        return Err(ObstacleError::SelfIntersecting {
                            index,
                            edge_a,
                            edge_b,
                        });
                    }
                    let area = polygon::signed_area(&v);
                    if area.abs() < 1e-6 {
                        return Err(ObstacleError::ZeroArea { index });
                    }
                    if area < 0.0 {
                        v.reverse();
                    }
                    for original in polygon::convex_decomposition(&v) {
                        out.pieces.push(make_piece(index, original, width));
                    }
                    out.polygons.push((index, v));
                }
            }
        }
        Ok(out)
    }

    /// No obstacles.
    pub fn empty() -> Self {
        Self::default()
    }

    /// Number of obstacles (circles and polygons).
    pub fn len(&self) -> usize {
        self.circles.len() + self.polygons.len()
    }

    /// True when there is no obstacle.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Distance from `p` to the nearest original (unexpanded) obstacle boundary, negative
    /// inside an obstacle; `f64::INFINITY` when there is none. A UAV is safe from the
    /// obstacles while this stays at least `safe_distance_m`.
    pub fn clearance(&self, p: DVec2) -> f64 {
        let c = self
            .circles
            .iter()
            .map(|c| p.distance(c.center) - c.radius)
            .fold(f64::INFINITY, f64::min);
        self.polygons
            .iter()
            .map(|(_, v)| polygon::signed_distance(v, p))
            .fold(c, f64::min)
    }

    /// The convex pieces of all polygons, in input order.
    pub fn convex_pieces(&self) -> impl Iterator<Item = ConvexPiece<'_>> {
        self.pieces.iter().map(|p| ConvexPiece {
            obstacle: p.obstacle,
            original: &p.original,
            expanded: &p.expanded,
            centroid: p.centroid,
        })
    }

    /// The circles as given: index in the slice given to [`Obstacles::new`], centre, radius.
    /// For avoidance methods other than this crate's (the payload core's ORCA).
    pub fn circles(&self) -> impl Iterator<Item = (usize, DVec2, f64)> + '_ {
        self.circles.iter().map(|c| (c.index, c.center, c.radius))
    }

    /// The polygons as given, cleaned and counter-clockwise: index in the slice given to
    /// [`Obstacles::new`], vertices (the closing edge implied).
    pub fn polygons(&self) -> impl Iterator<Item = (usize, &[DVec2])> + '_ {
        self.polygons.iter().map(|(i, v)| (*i, &v[..]))
    }

    /// Width by which obstacles are expanded for planning (`safe_distance_m + margin_m`).
    pub fn planning_width_m(&self) -> f64 {
        self.safe_width + self.margin
    }
}

fn make_piece(obstacle: usize, original: Vec<DVec2>, width: f64) -> Piece {
    let expanded = polygon::expand_convex(&original, width);
    let n = expanded.len();
    let edges = (0..n)
        .map(|i| {
            let (a, b) = (expanded[i], expanded[(i + 1) % n]);
            // Counter-clockwise: the outward normal is the edge turned clockwise.
            let nrm = DVec2::new((b - a).y, -(b - a).x).normalize_or_zero();
            (nrm, nrm.dot(a))
        })
        .collect();
    let centroid = polygon::centroid(&expanded)
        .unwrap_or_else(|| expanded.iter().copied().sum::<DVec2>() / n.max(1) as f64);
    let bound_radius = expanded
        .iter()
        .map(|v| v.distance(centroid))
        .fold(0.0, f64::max);
    Piece {
        obstacle,
        original,
        expanded,
        edges,
        centroid,
        bound_radius,
    }
}
