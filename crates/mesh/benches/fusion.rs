//! One heartbeat interval of one UAV in a full mesh of N UAVs: receive the N - 1 neighbours'
//! heartbeats, end the interval, build the next heartbeat. Steady state: the table already holds
//! everyone; each heartbeat brings its sender's new own entry and relays the others.

#![allow(missing_docs)] // criterion_group! generates an undocumented public fn

use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use mesh::{Fusion, FusionConfig};
use proto::uav_to_uav::{Entry, UavMode};

fn entry(id: u32, t: f64) -> Entry {
    Entry {
        id,
        valency: 0,
        total_known: 0,
        position: [f64::from(id % 97) * 20.0, f64::from(id / 97) * 20.0, 60.0],
        velocity: [1.0, 0.5, 0.0],
        gps_time_s: t,
        mode: UavMode::Mission,
        replacement_id: 0,
        target_id: 0,
        want_target_id: 0,
        cost: 1.0,
        status: 0,
        priority: 1,
    }
}

/// UAV 0's fusion after `warm` rounds and the heartbeats it receives in the next round.
fn steady_state(n: usize, max_entries: usize) -> (Fusion, Vec<(u32, Vec<Entry>)>) {
    let config = FusionConfig {
        max_age_s: 5.0,
        interval_s: 1.0,
    };
    let ids: Vec<u32> = (0..n as u32).map(|i| 102 + 51 * i).collect();
    let mut swarm: Vec<Fusion> = ids
        .iter()
        .map(|&id| Fusion::new(id, config).unwrap())
        .collect();
    let warm = 3;
    for round in 0..=warm {
        let t = f64::from(round);
        let heartbeats: Vec<Vec<Entry>> = swarm
            .iter_mut()
            .zip(&ids)
            .map(|(f, &id)| {
                f.update_own(entry(id, t));
                f.heartbeat(max_entries)
            })
            .collect();
        if round == warm {
            let inbound = ids[1..]
                .iter()
                .copied()
                .zip(heartbeats[1..].iter().cloned());
            return (swarm[0].clone(), inbound.collect());
        }
        for (to, f) in swarm.iter_mut().enumerate() {
            for (from, hb) in heartbeats.iter().enumerate().filter(|(k, _)| *k != to) {
                f.receive(t, ids[from], hb);
            }
            f.end_interval(t + 0.5);
        }
    }
    unreachable!("returns in the last round")
}

fn interval(c: &mut Criterion) {
    let mut group = c.benchmark_group("interval");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    // What the payload sends: as many entries as fit in the default datagram budget.
    let fit = proto::heartbeat_entries_for_budget(proto::DEFAULT_HEARTBEAT_BUDGET);
    for (label, cap) in [
        ("all_entries".to_string(), usize::MAX),
        (format!("{fit}_entries"), fit),
    ] {
        for n in [8usize, 64, 500] {
            let (fusion, inbound) = steady_state(n, cap);
            let max_entries = cap.min(n);
            group.bench_with_input(BenchmarkId::new(&label, n), &n, |b, _| {
                b.iter_batched(
                    || fusion.clone(),
                    |mut f| {
                        for (sender, hb) in &inbound {
                            black_box(f.receive(3.2, *sender, hb));
                        }
                        black_box(f.end_interval(3.5));
                        black_box(f.heartbeat(max_entries))
                    },
                    BatchSize::SmallInput,
                );
            });
        }
    }
    group.finish();
}

criterion_group!(benches, interval);
criterion_main!(benches);
