//! The paper's method (VO, RVO) and ORCA side by side on the same agents: one decision with 8
//! and 32 neighbours, 0 or 3 obstacles (`cargo bench -p orca`). The agents are `avoid`'s bench
//! agents (neighbours on a spiral 25–73 m away, each flying a different way).

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

#[path = "../../avoid/benches/common/mod.rs"]
mod common;

use avoid::{Agent, DVec3, Params, Scratch, Variant, decide_with};
use common::{neighbours, obstacles};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("method");
    group
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(40);
    let desired = DVec3::new(5.0, 0.0, 0.0);
    for variant in [Variant::Vo, Variant::Rvo, Variant::Orca] {
        let params = Params {
            variant,
            ..Params::default()
        };
        let own = Agent {
            id: 1,
            position: DVec3::new(0.0, 0.0, 60.0),
            velocity: DVec3::new(4.0, 1.0, 0.0),
            priority: 2,
            radius_m: params.safe_distance_m / 2.0,
        };
        for with_obstacles in [false, true] {
            let obs = obstacles(with_obstacles, &params);
            for n in [8usize, 32] {
                let nbs = neighbours(n);
                let label = format!(
                    "{variant:?}/{n}nb_{}obs",
                    if with_obstacles { 3 } else { 0 }
                )
                .to_lowercase();
                let mut scratch = Scratch::default();
                group.bench_with_input(BenchmarkId::new("decide", &label), &nbs, |b, nbs| {
                    b.iter(|| match variant {
                        Variant::Orca => {
                            orca::decide(black_box(&params), black_box(&own), desired, nbs, &obs)
                        }
                        _ => decide_with(
                            &mut scratch,
                            black_box(&params),
                            black_box(&own),
                            desired,
                            nbs,
                            &obs,
                        ),
                    })
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
