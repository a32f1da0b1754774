//! How long parsing and validating a scenario takes (it runs once per `hil` start and per
//! Monte Carlo run, so it only needs to be far below a millisecond or so).

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn parse_builtins(c: &mut Criterion) {
    let text = scenario::builtin_source(scenario::DEFAULT_SCENARIO).unwrap();
    c.bench_function("parse hils-crossing-patrol", |b| {
        b.iter(|| scenario::parse("bench.toml", black_box(text)).unwrap())
    });
    let s = scenario::builtin("paper-case1").unwrap();
    c.bench_function("to_toml paper-case1", |b| {
        b.iter(|| black_box(&s).to_toml())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(3)).sample_size(30);
    targets = parse_builtins
}
criterion_main!(benches);
