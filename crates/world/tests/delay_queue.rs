//! DelayQueue: (time, insertion) order, due times, NaN safety.

use proptest::prelude::*;
use world::DelayQueue;

#[test]
fn releases_in_time_then_insertion_order() {
    let mut q = DelayQueue::new();
    q.push(2.0, "c");
    q.push(1.0, "a");
    q.push(2.0, "d");
    q.push(1.0, "b");
    q.push(3.0, "e");
    assert_eq!(q.next_due_s(), Some(1.0));
    assert_eq!(q.pop_due(0.999), None);
    let due: Vec<_> = q.drain_due(2.0).collect();
    assert_eq!(due, vec![(1.0, "a"), (1.0, "b"), (2.0, "c"), (2.0, "d")]);
    assert_eq!(q.len(), 1);
    assert_eq!(q.pop_due(10.0), Some((3.0, "e")));
    assert!(q.is_empty());
    assert_eq!(q.next_due_s(), None);
}

#[test]
fn nan_time_is_never_due() {
    let mut q = DelayQueue::new();
    q.push(f64::NAN, 1);
    q.push(1.0, 2);
    assert_eq!(q.drain_due(f64::MAX).collect::<Vec<_>>(), vec![(1.0, 2)]);
    assert_eq!(q.pop_due(f64::INFINITY), None);
    assert_eq!(q.len(), 1);
    q.clear();
    assert!(q.is_empty());
}

proptest! {
    /// Draining at increasing times gives exactly a stable sort of the pushes by time.
    #[test]
    fn matches_stable_sort(times in prop::collection::vec(0u8..20, 0..200), cuts in prop::collection::vec(0u8..25, 1..6)) {
        let mut q = DelayQueue::new();
        for (i, t) in times.iter().enumerate() {
            q.push(f64::from(*t) * 0.5, i);
        }
        let mut cuts: Vec<f64> = cuts.into_iter().map(|c| f64::from(c) * 0.5).collect();
        cuts.sort_by(f64::total_cmp);
        cuts.push(f64::INFINITY);
        let mut got = Vec::new();
        for now in cuts {
            for (at, i) in q.drain_due(now) {
                prop_assert!(at <= now);
                got.push(i);
            }
        }
        let mut expected: Vec<usize> = (0..times.len()).collect();
        expected.sort_by_key(|&i| times[i]);
        prop_assert_eq!(got, expected);
    }
}
