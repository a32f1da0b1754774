//! Property tests: the table depends only on the set of heartbeats received, and never regresses.

mod harness;

use std::collections::HashMap;

use harness::entry;
use mesh::message_box::{compare, latest_per_id};
use mesh::{Fusion, FusionConfig};
use proptest::prelude::*;
use proto::uav_to_uav::Entry;

const OWN: u32 = 7;
const CONFIG: FusionConfig = FusionConfig {
    max_age_s: 4.0,
    interval_s: 1.0,
};

/// An entry for one of a few ids, with few distinct times and states so that ties happen.
fn arb_entry() -> impl Strategy<Value = Entry> {
    (1u32..12, 0u32..12, 0u8..3, 0u16..3).prop_map(|(id, t, x, valency)| Entry {
        valency,
        ..entry(id, f64::from(t), [f64::from(x), 0.0, 0.0])
    })
}

/// A heartbeat: sender and entries.
fn arb_heartbeat() -> impl Strategy<Value = (u32, Vec<Entry>)> {
    (1u32..12, prop::collection::vec(arb_entry(), 0..8))
}

fn table(f: &Fusion) -> Vec<Option<Entry>> {
    (0..13).map(|id| f.get(id).copied()).collect()
}

proptest! {
    /// Any permutation and duplication of one interval's heartbeats gives the same table, valency
    /// and heartbeat.
    #[test]
    fn order_and_duplication_do_not_matter(
        heartbeats in prop::collection::vec(arb_heartbeat(), 0..12),
        order in Just(()).prop_flat_map(|_| prop::collection::vec(any::<prop::sample::Index>(), 0..30)),
        shuffle_seed in any::<u64>(),
        now in 8.0f64..14.0,
    ) {
        let mut a = Fusion::new(OWN, CONFIG).unwrap();
        let mut b = Fusion::new(OWN, CONFIG).unwrap();
        for hb in &heartbeats {
            a.receive(now, hb.0, &hb.1);
        }
        // b: a shuffled copy of all heartbeats, plus duplicates picked by `order`.
        let mut seq: Vec<usize> = (0..heartbeats.len()).collect();
        if !heartbeats.is_empty() {
            seq.extend(order.iter().map(|ix| ix.index(heartbeats.len())));
        }
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(shuffle_seed);
        rand::seq::SliceRandom::shuffle(seq.as_mut_slice(), &mut rng);
        for &k in &seq {
            b.receive(now, heartbeats[k].0, &heartbeats[k].1);
        }
        prop_assert_eq!(table(&a), table(&b));
        let (ra, rb) = (a.end_interval(now + 0.5), b.end_interval(now + 0.5));
        prop_assert_eq!(ra.valency, rb.valency);
        prop_assert_eq!(ra.dropped, rb.dropped);
        prop_assert_eq!(table(&a), table(&b));
        a.update_own(entry(OWN, now, [0.0; 3]));
        b.update_own(entry(OWN, now, [0.0; 3]));
        prop_assert_eq!(a.heartbeat(usize::MAX), b.heartbeat(usize::MAX));
    }

    /// Whatever arrives, in whatever order and at whatever (even backward) times, an id's entry
    /// never goes back: it is always at least the latest one held before, and once dropped it
    /// comes back only with newer information.
    #[test]
    fn the_table_never_regresses(
        steps in prop::collection::vec(
            (arb_heartbeat(), -1.0f64..3.0, any::<bool>()), 1..40),
    ) {
        let mut f = Fusion::new(OWN, CONFIG).unwrap();
        let mut high: HashMap<u32, Entry> = HashMap::new();
        let mut now = 0.0;
        for ((sender, entries), dt, end) in steps {
            now += dt; // may go back: fusion keeps its own clock monotonic
            f.receive(now, sender, &entries);
            if end {
                f.end_interval(now);
            }
            for id in 1..12 {
                if let Some(e) = f.get(id) {
                    if let Some(h) = high.get(&id) {
                        prop_assert!(compare(e, h).is_ge(), "id {id} went back: {e:?} < {h:?}");
                    }
                    high.insert(id, *e);
                }
            }
        }
    }

    /// Folding on arrival gives what the paper's per-interval search (Algorithm 1 over the whole
    /// MessageBox) gives: the latest entry of every id but the own one.
    #[test]
    fn online_fold_equals_algorithm_1_over_the_box(
        heartbeats in prop::collection::vec(arb_heartbeat(), 0..12),
    ) {
        let wide = FusionConfig { max_age_s: 100.0, interval_s: 1.0 };
        let mut f = Fusion::new(OWN, wide).unwrap();
        for hb in heartbeats.iter().filter(|hb| hb.0 != OWN) {
            f.receive(12.0, hb.0, &hb.1);
        }
        let boxed = heartbeats.iter().filter(|hb| hb.0 != OWN).flat_map(|hb| &hb.1);
        let want: Vec<Entry> = latest_per_id(boxed).into_iter().filter(|e| e.id != OWN).collect();
        let got: Vec<Entry> = (1..12).filter(|&id| id != OWN).filter_map(|id| f.get(id).copied()).collect();
        prop_assert_eq!(got, want);
    }
}
