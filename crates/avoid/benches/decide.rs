//! One decision with 0, 1, 8 and 32 neighbours and 0 or 3 obstacles (`cargo bench -p avoid`).

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

mod common;

use avoid::{Agent, DVec3, Neighbour, Obstacles, Params, Scratch, decide, decide_with};
use common::{neighbours, obstacles};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

/// The own velocity after 40 decisions fed back into themselves (position held): the usual
/// situation in flight, where the current velocity is the previous command.
fn settled(
    params: &Params,
    own: Agent,
    desired: DVec3,
    nbs: &[Neighbour],
    obs: &Obstacles,
) -> Agent {
    let mut own = own;
    for _ in 0..40 {
        own.velocity = decide(params, &own, desired, nbs, obs).chosen;
    }
    own
}

fn bench(c: &mut Criterion) {
    let params = Params::default();
    let start = Agent {
        id: 1,
        position: DVec3::new(0.0, 0.0, 60.0),
        velocity: DVec3::new(4.0, 1.0, 0.0),
        priority: 2,
        radius_m: params.safe_distance_m / 2.0,
    };
    let desired = DVec3::new(5.0, 0.0, 0.0);
    let mut group = c.benchmark_group("decide");
    group
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(40);
    for with_obstacles in [false, true] {
        let obs = obstacles(with_obstacles, &params);
        for n in [0usize, 1, 8, 32] {
            let nbs = neighbours(n);
            let label = format!("{n}nb_{}obs", if with_obstacles { 3 } else { 0 });
            // A new conflict: the current velocity still points into the cones.
            group.bench_with_input(BenchmarkId::new("conflict", &label), &nbs, |b, nbs| {
                b.iter(|| {
                    decide(
                        black_box(&params),
                        black_box(&start),
                        desired,
                        black_box(nbs),
                        &obs,
                    )
                })
            });
            let own = settled(&params, start, desired, &nbs, &obs);
            group.bench_with_input(BenchmarkId::new("steady", &label), &nbs, |b, nbs| {
                b.iter(|| {
                    decide(
                        black_box(&params),
                        black_box(&own),
                        desired,
                        black_box(nbs),
                        &obs,
                    )
                })
            });
            let mut scratch = Scratch::default();
            group.bench_with_input(
                BenchmarkId::new("steady_scratch", &label),
                &nbs,
                |b, nbs| {
                    b.iter(|| {
                        decide_with(
                            &mut scratch,
                            black_box(&params),
                            black_box(&own),
                            desired,
                            black_box(nbs),
                            &obs,
                        )
                    })
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
