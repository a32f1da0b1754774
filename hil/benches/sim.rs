#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn
//! `hil sim` speed: the real-time factor (sim seconds per wall second) of the eight-UAV crossing
//! patrol, and of a 1,000-UAV swarm, with every datagram sealed and verified and no recording.

use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use recorder::sink::NullSink;
use sim::{SimOptions, simulate};

/// 1,000 UAVs on a 25 × 40 grid, 60 m apart, patrolling 200 m east and west in alternate rows,
/// heard within 300 m; 60 s of sim time (launch to a 10 m cruise altitude, then patrol).
fn thousand() -> scenario::Scenario {
    let mut toml = String::from(
        "name = \"bench-1000\"\nduration_s = 60.0\nseed = 1\n\
         [params]\ncruise_altitude_m = 10.0\n\
         [network]\ntopology = \"range\"\nrange_m = 300.0\n",
    );
    let mut id = 1;
    for row in 0..25 {
        for col in 0..40 {
            let (x, y) = (col as f64 * 60.0, row as f64 * 60.0);
            let dx = if row % 2 == 0 { 200.0 } else { -200.0 };
            toml += &format!(
                "[[uav]]\nid = {id}\nstart = [{x}, {y}]\nroute = [[{x}, {y}], [{}, {y}]]\nmode = \"patrol\"\n",
                x + dx
            );
            id += 1;
        }
    }
    scenario::parse("bench-1000.toml", &toml).expect("bench scenario")
}

fn real_time_factor(scenario: &scenario::Scenario) -> (f64, Duration) {
    let options = SimOptions {
        seed: None,
        key: Some(sim::key_from_seed(1)),
        ..Default::default()
    };
    let started = Instant::now();
    let summary = simulate(scenario, &options, &mut NullSink).expect("simulate");
    let wall = started.elapsed();
    (summary.duration_s / wall.as_secs_f64(), wall)
}

fn bench(c: &mut Criterion) {
    let patrol = scenario::builtin(scenario::DEFAULT_SCENARIO).unwrap();
    let (rtf, wall) = real_time_factor(&patrol);
    eprintln!("crossing patrol: real-time factor {rtf:.0}x ({wall:.2?} wall)");
    let mut group = c.benchmark_group("sim");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    group.bench_function("crossing_patrol_full_run", |b| {
        b.iter(|| real_time_factor(&patrol))
    });
    group.finish();
    let big = thousand();
    let (rtf, wall) = real_time_factor(&big);
    eprintln!("1000 UAVs: real-time factor {rtf:.2}x ({wall:.2?} wall for 60 s sim)");
}

criterion_group!(benches, bench);
criterion_main!(benches);
