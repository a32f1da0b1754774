//! Cost of the per-tick work of a driver: plant steps, air routing, queue traffic.

#![allow(missing_docs)] // criterion_group! generates an undocumented pub fn.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use world::{Air, AirConfig, DelayQueue, Fate, Plant, PlantConfig, Topology};

fn plant_with(n: u32, config: PlantConfig) -> Plant {
    let mut p = Plant::new(config).unwrap();
    for id in 0..n {
        p.add_uav(id, [f64::from(id) * 20.0, 0.0, 60.0]).unwrap();
        p.set_command(id, [1.0, 0.5, 0.0]).unwrap();
    }
    p
}

fn bench_plant(c: &mut Criterion) {
    let mut p = plant_with(128, PlantConfig::default());
    c.bench_function("plant_step_128_paper", |b| {
        b.iter(|| black_box(&mut p).step())
    });
    let realism = PlantConfig {
        accel_limit_mps2: Some(2.0),
        lag_time_constant_s: Some(0.5),
        wind_mps: [1.0, 0.0, 0.0],
        gust_sigma_mps: 0.5,
        gps_noise_sigma_m: 1.0,
        ..PlantConfig::default()
    };
    let mut p = plant_with(128, realism);
    c.bench_function("plant_step_128_all_realism", |b| {
        b.iter(|| black_box(&mut p).step())
    });
}

fn bench_air(c: &mut Criterion) {
    let ids: Vec<u32> = (0..128).collect();
    let plant = plant_with(128, PlantConfig::default());
    let positions = |id: u32| plant.true_state(id).map(|s| s.position);
    let config = AirConfig {
        topology: Topology::Range { range_m: 500.0 },
        loss: 0.1,
        latency_ms: 5.0,
        jitter_ms: 2.0,
        ..AirConfig::default()
    };
    let mut air = Air::new(config, &ids).unwrap();
    let mut buf = Vec::new();
    let mut t = 0.0;
    c.bench_function("air_route_range_1_to_127", |b| {
        b.iter(|| {
            t += 1.0;
            air.route_into(t, 5, &positions, &mut buf);
            black_box(buf.len())
        })
    });
    let mut air = Air::new(
        AirConfig {
            topology: Topology::Ring,
            ..AirConfig::default()
        },
        &ids,
    )
    .unwrap();
    c.bench_function("air_route_ring_1_to_127", |b| {
        b.iter(|| {
            air.route_into(0.0, 5, &positions, &mut buf);
            black_box(buf.len())
        })
    });
}

fn bench_queue(c: &mut Criterion) {
    let mut q = DelayQueue::new();
    let mut t = 0.0;
    c.bench_function("delay_queue_push_pop_127", |b| {
        b.iter(|| {
            t += 1.0;
            for k in 0..127u32 {
                q.push(
                    t + f64::from(k % 7) * 0.001,
                    Fate::Deliver { latency_s: 0.0 },
                );
            }
            black_box(q.drain_due(t + 1.0).count())
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(500)).sample_size(30);
    targets = bench_plant, bench_air, bench_queue
}
criterion_main!(benches);
