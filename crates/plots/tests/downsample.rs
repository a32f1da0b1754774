//! `downsample` never loses the close approach, the ends, or the order of the samples.

use proptest::prelude::*;

fn min_d(s: &[(f64, f64)]) -> f64 {
    s.iter().map(|p| p.1).fold(f64::INFINITY, f64::min)
}

/// `sub` is a subsequence of `all` (same points, same order).
fn is_subsequence(sub: &[(f64, f64)], all: &[(f64, f64)]) -> bool {
    let mut it = all.iter();
    sub.iter().all(|p| it.any(|q| q == p))
}

proptest! {
    #[test]
    fn keeps_minimum_and_ends(
        d in proptest::collection::vec(0.0f64..500.0, 0..3000),
        max_points in 3usize..400,
    ) {
        let series: Vec<(f64, f64)> = d.iter().enumerate().map(|(i, &d)| (i as f64 * 0.1, d)).collect();
        let out = plots::downsample(&series, max_points);
        prop_assert!(out.len() <= max_points);
        prop_assert!(is_subsequence(&out, &series));
        if let (Some(first), Some(last)) = (series.first(), series.last()) {
            prop_assert_eq!(out.first(), Some(first));
            prop_assert_eq!(out.last(), Some(last));
            prop_assert_eq!(min_d(&out), min_d(&series));
        } else {
            prop_assert!(out.is_empty());
        }
        if series.len() <= max_points {
            prop_assert_eq!(out, series);
        }
    }

    #[test]
    fn tiny_budgets_keep_the_minimum(d in proptest::collection::vec(0.0f64..500.0, 1..200), max_points in 1usize..3) {
        let series: Vec<(f64, f64)> = d.iter().enumerate().map(|(i, &d)| (i as f64, d)).collect();
        let out = plots::downsample(&series, max_points);
        prop_assert!(out.len() <= max_points);
        prop_assert_eq!(min_d(&out), min_d(&series));
    }
}

#[test]
fn uses_its_budget_on_long_series() {
    let series: Vec<(f64, f64)> = (0..9000)
        .map(|i| (i as f64 * 0.1, (i as f64 * 0.01).sin() * 50.0 + 60.0))
        .collect();
    let out = plots::downsample(&series, 2000);
    assert!(out.len() > 1900 && out.len() <= 2000, "{}", out.len());
}

#[test]
fn non_finite_points_are_dropped() {
    let series = [
        (0.0, 5.0),
        (f64::NAN, 1.0),
        (1.0, f64::NAN),
        (2.0, f64::NEG_INFINITY),
        (3.0, 2.0),
        (4.0, 7.0),
    ];
    assert_eq!(
        plots::downsample(&series, 10),
        vec![(0.0, 5.0), (3.0, 2.0), (4.0, 7.0)]
    );
    let out = plots::downsample(&series, 3);
    assert_eq!(out, vec![(0.0, 5.0), (3.0, 2.0), (4.0, 7.0)]);
    assert!(plots::downsample(&[(f64::NAN, f64::NAN)], 5).is_empty());
    assert!(plots::downsample(&[], 5).is_empty());
    assert!(plots::downsample(&series, 0).is_empty());
}
