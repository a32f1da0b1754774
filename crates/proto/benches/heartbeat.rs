//! Encode + sign, and verify + decode, of an 8-entry heartbeat.
#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use proto::uav_to_uav::{Entry, Heartbeat, UavMode};
use proto::{Key, Message, Signer, Verifier, VerifyConfig, decode};

fn heartbeat() -> Message {
    let entries = (0..8u32)
        .map(|i| Entry {
            id: 100 + i,
            valency: 7,
            total_known: 8,
            position: [f64::from(i) * 40.0, -80.0, 60.0],
            velocity: [5.0, 0.0, 0.0],
            gps_time_s: 12.5,
            mode: UavMode::Mission,
            replacement_id: 0,
            target_id: 0,
            want_target_id: 0,
            cost: 1.0,
            status: 0,
            priority: 2,
        })
        .collect();
    Message::Heartbeat(Heartbeat { entries })
}

fn bench(c: &mut Criterion) {
    let key = Key::from_bytes([0x42; 32]);
    let msg = heartbeat();
    let mut signer = Signer::new(100, Some(key.clone()));
    let mut now = 1_000_000u64;
    c.bench_function("heartbeat8/encode+sign", |b| {
        b.iter(|| {
            now += 1;
            black_box(signer.seal(now, black_box(&msg)).unwrap())
        })
    });
    let bytes = Signer::new(100, Some(key.clone()))
        .seal(1_000_000, &msg)
        .unwrap();
    // The size BENCHMARKS.md quotes; fixed-int encoding makes it independent of the values.
    assert_eq!(bytes.len(), proto::heartbeat_datagram_len(8));
    eprintln!("heartbeat8: {} bytes signed", bytes.len());
    c.bench_function("heartbeat8/verify+decode", |b| {
        // A fresh verifier per datagram (setup is not timed), otherwise the second is a replay.
        b.iter_batched(
            || Verifier::new(Some(key.clone()), VerifyConfig::default()),
            |mut v| black_box(v.open(1_000_000, black_box(&bytes)).unwrap()),
            BatchSize::SmallInput,
        )
    });
    c.bench_function("heartbeat8/decode (no tag check)", |b| {
        b.iter(|| black_box(decode(black_box(&bytes)).unwrap()))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1)).sample_size(50);
    targets = bench
}
criterion_main!(benches);
