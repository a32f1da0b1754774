//! Point reduction that keeps what a reader of a separation plot looks for: the close approaches.

use crate::render::usable;

/// Reduces a time series to at most `max_points` points by min-max bucketing.
///
/// Non-finite points are dropped first. The first and the last point are always kept, and every
/// bucket keeps its minimum and its maximum (in time order), so the global minimum, the closest
/// approach of a pair, survives any reduction. With `max_points < 3` not all three can be kept;
/// then the global minimum comes first, then the first point.
///
/// ```
/// let series: Vec<(f64, f64)> = (0..10_000).map(|i| (i as f64 * 0.1, 100.0 - (i % 997) as f64 * 0.05)).collect();
/// let small = plots::downsample(&series, 500);
/// assert!(small.len() <= 500);
/// let min = |s: &[(f64, f64)]| s.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
/// assert_eq!(min(&small), min(&series));
/// ```
pub fn downsample(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    let finite: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(t, d)| t.is_finite() && d.is_finite())
        .collect();
    if finite.len() <= max_points {
        return finite;
    }
    let n = finite.len();
    let argmin = |range: std::ops::Range<usize>| {
        range
            .clone()
            .min_by(|&a, &b| finite[a].1.total_cmp(&finite[b].1))
            .unwrap_or(range.start)
    };
    let argmax = |range: std::ops::Range<usize>| {
        range
            .clone()
            .max_by(|&a, &b| finite[a].1.total_cmp(&finite[b].1))
            .unwrap_or(range.start)
    };
    match max_points {
        0 => return Vec::new(),
        1 => return vec![finite[argmin(0..n)]],
        2 => {
            let m = argmin(0..n);
            return if m == 0 {
                vec![finite[0], finite[n - 1]]
            } else {
                vec![finite[0], finite[m]]
            };
        }
        _ => {}
    }

    // Interior points 1..n-1 go into buckets of equal index width; each bucket spends two slots
    // (min and max), except that with an odd budget of one the single bucket keeps only its min.
    let interior = 1..n - 1;
    let budget = max_points - 2;
    let buckets = (budget / 2).max(1);
    let per_bucket_max = budget >= 2;
    let len = interior.len();
    let mut kept = Vec::with_capacity(max_points);
    kept.push(0);
    for b in 0..buckets {
        let lo = interior.start + b * len / buckets;
        let hi = interior.start + (b + 1) * len / buckets;
        if lo >= hi {
            continue;
        }
        let mn = argmin(lo..hi);
        if per_bucket_max {
            let mx = argmax(lo..hi);
            kept.push(mn.min(mx));
            if mx != mn {
                kept.push(mn.max(mx));
            }
        } else {
            kept.push(mn);
        }
    }
    kept.push(n - 1);
    kept.into_iter().map(|i| finite[i]).collect()
}

/// Splits a polyline into the runs that lie inside `lo..=hi` in y, with the crossing points
/// interpolated, so a curve that leaves the top of the plot stops at the frame instead of being
/// drawn over the title or flattened onto the border. Non-finite points break the line.
pub(crate) fn clip_y(points: &[(f64, f64)], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| p.0.is_finite() && p.1.is_finite() && p.1 >= lo && p.1 <= hi;
    let finite = |p: (f64, f64)| p.0.is_finite() && p.1.is_finite();
    let cross = |a: (f64, f64), b: (f64, f64), y: f64| {
        let f = (y - a.1) / (b.1 - a.1);
        (a.0 + f * (b.0 - a.0), y)
    };
    let mut runs = Vec::new();
    let mut run: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    for &p in points {
        if !finite(p) {
            if run.len() > 1 {
                runs.push(std::mem::take(&mut run));
            }
            run.clear();
            prev = None;
            continue;
        }
        match (prev, inside(p)) {
            (None, true) => run.push(p),
            (None, false) => {}
            (Some(a), true) => {
                if !inside(a) {
                    let edge = if a.1 > hi { hi } else { lo };
                    run.push(cross(a, p, edge));
                }
                run.push(p);
            }
            (Some(a), false) => {
                if inside(a) {
                    let edge = if p.1 > hi { hi } else { lo };
                    run.push(cross(a, p, edge));
                    if run.len() > 1 {
                        runs.push(std::mem::take(&mut run));
                    }
                    run.clear();
                } else if (a.1 > hi && p.1 < lo) || (a.1 < lo && p.1 > hi) {
                    // Jumps across the whole band in one step: keep the piece inside it.
                    let (e1, e2) = if a.1 > hi { (hi, lo) } else { (lo, hi) };
                    runs.push(vec![cross(a, p, e1), cross(a, p, e2)]);
                }
            }
        }
        prev = Some(p);
    }
    if run.len() > 1 {
        runs.push(run);
    } else if run.len() == 1 {
        // A lone point inside the band still shows as a dot-length segment.
        runs.push(vec![run[0], run[0]]);
    }
    runs
}

/// Drops points that are closer than `min_step` (data units) to the last kept point; the last
/// point is always kept. With `min_step` about half a pixel the drawn path is unchanged, and a
/// 10 Hz track of a long run no longer makes a multi-megabyte SVG.
pub(crate) fn thin_path(points: &[[f64; 2]], min_step: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut last_skipped: Option<(f64, f64)> = None;
    for p in points {
        if !(usable(p[0]) && usable(p[1])) {
            continue;
        }
        let q = (p[0], p[1]);
        match out.last() {
            Some(&l) if (q.0 - l.0).hypot(q.1 - l.1) < min_step => last_skipped = Some(q),
            _ => {
                out.push(q);
                last_skipped = None;
            }
        }
    }
    if let Some(q) = last_skipped {
        out.push(q);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_interpolates_exit_and_entry() {
        let runs = clip_y(&[(0.0, 0.0), (1.0, 20.0), (2.0, 0.0)], 0.0, 10.0);
        assert_eq!(
            runs,
            vec![vec![(0.0, 0.0), (0.5, 10.0)], vec![(1.5, 10.0), (2.0, 0.0)]]
        );
    }

    #[test]
    fn clip_breaks_at_nan() {
        let runs = clip_y(
            &[
                (0.0, 1.0),
                (1.0, 2.0),
                (f64::NAN, 1.0),
                (3.0, 1.0),
                (4.0, 1.0),
            ],
            0.0,
            10.0,
        );
        assert_eq!(runs.len(), 2);
    }

    #[test]
    fn thin_keeps_ends_and_drops_close_points() {
        let pts: Vec<[f64; 2]> = (0..=100).map(|i| [i as f64 * 0.01, 0.0]).collect();
        let out = thin_path(&pts, 0.1);
        assert_eq!(out.first(), Some(&(0.0, 0.0)));
        assert_eq!(out.last(), Some(&(1.0, 0.0)));
        assert!(out.len() <= 12, "{}", out.len());
    }
}
