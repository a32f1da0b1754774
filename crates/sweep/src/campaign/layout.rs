//! Start and goal points of the layouts, and the smallest area each needs for a spacing.
//!
//! Every layout lies in the square [-A/2, A/2]² and keeps starts (and goals) at least the
//! spacing apart once `A >= needed_area(n, spacing)`.

use std::f64::consts::PI;

use rand::Rng;
use rand::seq::index::sample;

use super::model::Layout;

/// Slack on the needed area, so that rounding the points to 0.1 m keeps the spacing.
const SLACK: f64 = 1.02;

/// Lanes span this share of the side (the rest keeps group corners apart).
const LANES: f64 = 0.8;

/// The side of the smallest square in which `layout` keeps `n` UAVs `spacing` apart.
pub(crate) fn needed_area(layout: Layout, n: usize, spacing: f64) -> f64 {
    let lanes = |m: usize| spacing * m.saturating_sub(1) as f64 / LANES;
    SLACK
        * match layout {
            // Neighbours on the circle of diameter A are A·sin(π/n) apart.
            Layout::Antipodal if n <= 1 => 0.0,
            Layout::Antipodal => spacing / (PI / n as f64).sin(),
            // k×k cells of side A/k, one point per cell, jittered by at most (cell − spacing)/2.
            Layout::RandomSquare => spacing * (n as f64).sqrt().ceil(),
            // Lanes of each group; the two groups' launch corners are 0.1·√2·A apart.
            Layout::CrossingGroups => lanes(n.div_ceil(2)).max(spacing / (0.1 * 2f64.sqrt())),
            Layout::PatrolLanes => lanes(n),
        }
}

/// `n` (start, goal) pairs in the square of side `a`.
pub(crate) fn place(
    layout: Layout,
    n: usize,
    a: f64,
    spacing: f64,
    rng: &mut impl Rng,
) -> Vec<([f64; 2], [f64; 2])> {
    let h = a / 2.0;
    let lane = |i: usize, m: usize| {
        if m <= 1 {
            0.0
        } else {
            -LANES * h + i as f64 * LANES * a / (m - 1) as f64
        }
    };
    let pairs: Vec<([f64; 2], [f64; 2])> = match layout {
        Layout::Antipodal => {
            let phase = rng.random_range(0.0..2.0 * PI);
            (0..n)
                .map(|i| {
                    let t = phase + 2.0 * PI * i as f64 / n as f64;
                    let (s, c) = t.sin_cos();
                    ([h * c, h * s], [-h * c, -h * s])
                })
                .collect()
        }
        Layout::RandomSquare => {
            let k = (n as f64).sqrt().ceil().max(1.0) as usize;
            let cell = a / k as f64;
            let jitter = ((cell - spacing) / 2.0).max(0.0);
            let point = |c: usize, rng: &mut dyn rand::RngCore| {
                let (i, j) = (c % k, c / k);
                let mut d = || {
                    if jitter > 0.0 {
                        rng.random_range(-jitter..=jitter)
                    } else {
                        0.0
                    }
                };
                let x = -h + (i as f64 + 0.5) * cell + d();
                let y = -h + (j as f64 + 0.5) * cell + d();
                [x, y]
            };
            let starts = sample(rng, k * k, n).into_vec();
            let goals = sample(rng, k * k, n).into_vec();
            starts
                .into_iter()
                .zip(goals)
                .map(|(s, g)| (point(s, rng), point(g, rng)))
                .collect()
        }
        Layout::CrossingGroups => {
            let na = n.div_ceil(2);
            let nb = n - na;
            let west_east = (0..na).map(|i| {
                let y = lane(i, na);
                ([-h, y], [h, y])
            });
            let south_north = (0..nb).map(|j| {
                let x = lane(j, nb);
                ([x, -h], [x, h])
            });
            west_east.chain(south_north).collect()
        }
        Layout::PatrolLanes => (0..n)
            .map(|i| {
                let y = lane(i, n);
                if i % 2 == 0 {
                    ([-h, y], [h, y])
                } else {
                    ([h, y], [-h, y])
                }
            })
            .collect(),
    };
    // A random quarter turn keeps the square and varies the headings.
    let turns = rng.random_range(0..4);
    let turn = |p: [f64; 2]| {
        let mut p = p;
        for _ in 0..turns {
            p = [-p[1], p[0]];
        }
        [round(p[0]), round(p[1])]
    };
    pairs.into_iter().map(|(s, g)| (turn(s), turn(g))).collect()
}

/// To 0.1 m: readable scenario files.
pub(crate) fn round(x: f64) -> f64 {
    let r = (x * 10.0).round() / 10.0;
    if r == 0.0 { 0.0 } else { r }
}
