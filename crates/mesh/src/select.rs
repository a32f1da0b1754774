//! Which of the known entries go into a heartbeat that cannot carry them all.
//!
//! Half of the free slots (rounded up) rotate through all known ids in id order, continuing after
//! the last id sent: every entry goes out at least once every `ceil(others / rotating)` heartbeats,
//! which is what bounds the staleness of far UAVs, as far as the maximum age lets entries travel
//! (see the crate docs). The other slots take the freshest entries (by whole heartbeat intervals
//! of age), nearest to the own position first: the neighbours the avoidance of the receivers
//! needs most.

use proto::uav_to_uav::Entry;

/// Rotation state of the heartbeat selection: the last id sent by the rotating part.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Rotation {
    cursor: Option<u32>,
}

/// How many of `slots` free slots the rotating part gets.
pub fn rotating_slots(slots: usize) -> usize {
    slots.div_ceil(2)
}

/// Chooses at most `slots` of `others` (one entry per id; the table passes them sorted by id, else
/// they are sorted here); the choice is returned sorted by id.
///
/// `own_position` and `now_s` rank the freshest-nearest part; `interval_s` is the age bucket, so
/// that all entries heard in the same interval rank by distance alone.
pub fn select<'a>(
    mut others: Vec<&'a Entry>,
    slots: usize,
    own_position: [f64; 3],
    now_s: f64,
    interval_s: f64,
    rotation: &mut Rotation,
) -> Vec<&'a Entry> {
    if !others.windows(2).all(|w| w[0].id < w[1].id) {
        others.sort_unstable_by_key(|e| e.id);
        others.dedup_by_key(|e| e.id);
    }
    if others.len() <= slots {
        return others;
    }
    let n = others.len();
    let rotating = rotating_slots(slots);
    // First index after the cursor, wrapping: ids, not indices, so the rotation survives ids
    // joining and leaving the table.
    let start = match rotation.cursor {
        Some(c) => others.partition_point(|e| e.id <= c) % n,
        None => 0,
    };
    let mut taken = vec![false; n];
    let mut chosen = Vec::with_capacity(slots);
    for k in 0..rotating {
        let i = (start + k) % n;
        taken[i] = true;
        chosen.push(others[i]);
    }
    rotation.cursor = chosen.last().map(|e| e.id);

    let fresh = slots - rotating;
    if fresh > 0 {
        let mut rest: Vec<(i64, f64, u32, usize)> = others
            .iter()
            .enumerate()
            .filter(|(i, _)| !taken[*i])
            .map(|(i, e)| {
                let bucket = ((now_s - e.gps_time_s) / interval_s).floor().max(0.0) as i64;
                (bucket, distance_sq(e.position, own_position), e.id, i)
            })
            .collect();
        let rank = |a: &(i64, f64, u32, usize), b: &(i64, f64, u32, usize)| {
            a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2))
        };
        if rest.len() > fresh {
            rest.select_nth_unstable_by(fresh - 1, rank);
            rest.truncate(fresh);
        }
        chosen.extend(rest.iter().map(|r| others[r.3]));
    }
    chosen.sort_unstable_by_key(|e| e.id);
    chosen
}

fn distance_sq(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proto::uav_to_uav::UavMode;

    fn entry(id: u32, t: f64, x: f64) -> Entry {
        Entry {
            id,
            valency: 0,
            total_known: 0,
            position: [x, 0.0, 0.0],
            velocity: [0.0; 3],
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

    #[test]
    fn everything_fits_is_sent_whole_sorted() {
        let es = [
            entry(30, 0.0, 0.0),
            entry(10, 0.0, 0.0),
            entry(20, 0.0, 0.0),
        ];
        let mut rot = Rotation::default();
        let got = select(es.iter().collect(), 3, [0.0; 3], 0.0, 1.0, &mut rot);
        assert_eq!(
            got.iter().map(|e| e.id).collect::<Vec<_>>(),
            vec![10, 20, 30]
        );
        assert_eq!(rot, Rotation::default());
    }

    #[test]
    fn rotation_covers_every_id_within_the_bound() {
        let es: Vec<Entry> = (0..25)
            .map(|i| entry(1000 + 7 * i, 0.0, f64::from(i)))
            .collect();
        let mut rot = Rotation::default();
        let slots = 6;
        let period = es.len().div_ceil(rotating_slots(slots));
        let mut seen = std::collections::HashSet::new();
        for _ in 0..period {
            let got = select(es.iter().collect(), slots, [0.0; 3], 0.0, 1.0, &mut rot);
            assert_eq!(got.len(), slots);
            seen.extend(got.iter().map(|e| e.id));
        }
        assert_eq!(seen.len(), es.len());
    }

    #[test]
    fn fresh_part_prefers_recent_then_near() {
        // Ids 1..=4 are old and near; ids 5..=8 fresh, 8 nearest of them.
        let mut es: Vec<Entry> = (1..=4).map(|i| entry(i, 0.0, f64::from(i))).collect();
        es.extend((5..=8).map(|i| entry(i, 10.0, f64::from(100 - i))));
        let mut rot = Rotation::default();
        // 2 slots: 1 rotating (id 1), 1 fresh-nearest (id 8).
        let got = select(es.iter().collect(), 2, [0.0; 3], 10.5, 1.0, &mut rot);
        assert_eq!(got.iter().map(|e| e.id).collect::<Vec<_>>(), vec![1, 8]);
        let got = select(es.iter().collect(), 2, [0.0; 3], 10.5, 1.0, &mut rot);
        assert_eq!(got.iter().map(|e| e.id).collect::<Vec<_>>(), vec![2, 8]);
    }
}
