//! One decision with 0, 1, 8 and 32 neighbours and 0 or 3 obstacles (`cargo bench -p avoid`).

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

use avoid::{
    Agent, DVec2, DVec3, Neighbour, ObstacleShape, Obstacles, Params, Scratch, decide, decide_with,
};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

/// Neighbours on a spiral around the own UAV (25–73 m away), each flying a different way, so
/// that several cones overlap the desired velocity.
fn neighbours(n: usize) -> Vec<Neighbour> {
    // Half the default safe distance each: the paper's 15 m between two UAVs.
    let radius_m = Params::default().safe_distance_m / 2.0;
    (0..n)
        .map(|k| {
            let a = k as f64 * 2.399_963;
            let r = 25.0 + 48.0 * (k as f64 + 0.5) / n.max(1) as f64;
            let pos = DVec2::from_angle(a) * r;
            let vel = DVec2::from_angle(a * 1.7 + 1.0) * 4.0;
            Neighbour {
                id: k as u32 + 2,
                position: pos.extend(60.0),
                velocity: vel.extend(0.0),
                priority: 1 + (k % 3) as u8,
                age_s: 0.3,
                radius_m,
            }
        })
        .collect()
}

fn obstacles(with: bool, params: &Params) -> Obstacles {
    if !with {
        return Obstacles::empty();
    }
    let v = |pts: &[(f64, f64)]| pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
    Obstacles::new(
        &[
            ObstacleShape::Circle {
                center: DVec2::new(80.0, 10.0),
                radius_m: 30.0,
            },
            ObstacleShape::Polygon {
                vertices: v(&[(-60.0, 50.0), (-20.0, 50.0), (-20.0, 90.0), (-60.0, 90.0)]),
            },
            ObstacleShape::Polygon {
                vertices: v(&[
                    (0.0, -90.0),
                    (80.0, -90.0),
                    (80.0, -65.0),
                    (25.0, -65.0),
                    (25.0, -40.0),
                    (0.0, -40.0),
                ]),
            },
        ],
        params,
    )
    .expect("valid obstacles")
}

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
