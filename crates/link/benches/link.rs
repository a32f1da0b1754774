//! Round trip of a state sample and its command: over iceoryx2 between two processes (this
//! binary re-executes itself as the payload) and in-process between two threads.
//! One-way figures: `cargo run --release -p link --example latency`.

// criterion_group! defines an undocumented pub fn.
#![allow(missing_docs)]

use std::process::{Child, Command};
use std::thread;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group};
use link::shm::{ShmPayloadLink, ShmPlantEndpoint};
use link::{Namespace, PayloadLink, PlantEndpoint, StateSample, VelocityCommand, mem};

const CHILD_ENV: &str = "LINK_BENCH_CHILD";
const TIMEOUT: Duration = Duration::from_secs(10);

fn sample(i: u64) -> StateSample {
    StateSample {
        t_s: i as f64 * 0.1,
        position: [1.0, 2.0, 60.0],
        velocity: [5.0, 0.0, 0.0],
        seq: i,
    }
}

/// Echoes every state sample as a command until a sample with `t_s < 0` says stop.
fn echo(mut link: impl PayloadLink) {
    while let Ok(Some(s)) = link.wait_state(TIMEOUT) {
        if s.t_s < 0.0 {
            return;
        }
        let cmd = VelocityCommand {
            t_s: s.t_s,
            velocity: [0.0; 3],
            seq: s.seq,
        };
        if link.send_command(&cmd).is_err() {
            return;
        }
    }
}

fn round_trips(plant: &mut impl PlantEndpoint, iters: u64) -> Duration {
    let start = Instant::now();
    for i in 0..iters {
        plant.publish_state(&sample(i)).unwrap();
        // Skip late echoes of the warm-up samples: time this sample's own round trip.
        while plant.wait_command(TIMEOUT).unwrap().expect("echo").seq != i {}
    }
    start.elapsed()
}

fn stop(plant: &mut impl PlantEndpoint) {
    let mut s = sample(0);
    s.t_s = -1.0;
    plant.publish_state(&s).unwrap();
}

fn spawn_echo_process(ns: &Namespace) -> Child {
    Command::new(std::env::current_exe().unwrap())
        .env(CHILD_ENV, ns.as_str())
        .spawn()
        .unwrap()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("state_command_round_trip");
    group
        .measurement_time(Duration::from_secs(3))
        .sample_size(30);

    let ns = Namespace::unique();
    let mut plant = ShmPlantEndpoint::create(&ns, 1).unwrap();
    let mut child = spawn_echo_process(&ns);
    // Wait until the payload process is subscribed and answering.
    let mut warm_up = sample(u64::MAX);
    warm_up.t_s = 0.0;
    while plant
        .wait_command(Duration::from_millis(50))
        .unwrap()
        .is_none()
    {
        plant.publish_state(&warm_up).unwrap();
    }
    group.bench_function("shm_two_processes", |b| {
        b.iter_custom(|n| round_trips(&mut plant, n))
    });
    stop(&mut plant);
    child.wait().unwrap();

    let (payload, mut plant) = mem::pair();
    let echo_thread = thread::spawn(move || echo(payload));
    group.bench_function("mem_two_threads", |b| {
        b.iter_custom(|n| round_trips(&mut plant, n))
    });
    stop(&mut plant);
    echo_thread.join().unwrap();
    group.finish();
}

criterion_group!(benches, bench);

fn main() {
    if let Ok(ns) = std::env::var(CHILD_ENV) {
        let ns = Namespace::new(&ns).unwrap();
        echo(ShmPayloadLink::open(&ns, 1).unwrap());
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
