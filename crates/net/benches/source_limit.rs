//! What a flooded socket's receiver thread spends per datagram on the per-source limit: one
//! source over its limit (a flood from one socket), and a table full of 4,096 busy sources
//! refusing a new one (a flood from many ports). Compare `cargo bench -p proto --bench
//! heartbeat` (verify + decode), which the limit saves for every datagram it drops.
#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn.

use std::hint::black_box;
use std::net::SocketAddr;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use net::SourceLimit;
use net::source_limit::{Limiter, MAX_SOURCES};

fn bench(c: &mut Criterion) {
    let flooder = SocketAddr::from(([127, 0, 0, 1], 40_000));
    let mut one = Limiter::new(SourceLimit::per_second(80.0));
    let now = Instant::now();
    c.bench_function("source_limit/one source over its limit", |b| {
        b.iter(|| black_box(one.admit(black_box(flooder), now)))
    });
    let mut full = Limiter::new(SourceLimit::per_second(80.0));
    for port in 0..MAX_SOURCES as u16 {
        full.admit(SocketAddr::from(([127, 0, 0, 2], 10_000 + port)), now);
    }
    let stranger = SocketAddr::from(([127, 0, 0, 3], 9));
    c.bench_function("source_limit/new source, table full", |b| {
        b.iter(|| black_box(full.admit(black_box(stranger), now)))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1)).sample_size(50);
    targets = bench
}
criterion_main!(benches);
