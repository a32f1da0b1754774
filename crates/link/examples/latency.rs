//! One-way latency of a state sample, plant → payload, over iceoryx2 between two processes.
//!
//! `cargo run --release -p link --example latency [SAMPLES]` starts itself a second time as the
//! payload. The plant stamps each sample with CLOCK_REALTIME (shared by both processes) in
//! `seq`; the payload, woken by the iceoryx2 event, computes the one-way latency and echoes a
//! command, and the plant sends the next sample only after the echo, so nothing queues. Prints
//! the median and p99 of the one-way latency (payload side) and of the round trip (plant side).

use std::process::{Command, Stdio};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use link::shm::{ShmPayloadLink, ShmPlantEndpoint};
use link::{Namespace, PayloadLink, PlantEndpoint, StateSample, VelocityCommand};

const CHILD_ENV: &str = "LINK_LATENCY_CHILD";
const UAV: u32 = 1;
const TIMEOUT: Duration = Duration::from_secs(10);

fn realtime_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(0)
}

fn percentiles(mut v: Vec<u64>) -> (f64, f64) {
    v.sort_unstable();
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize] as f64 / 1000.0;
    (at(0.5), at(0.99))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let samples: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(10_000);
    if let Ok(ns) = std::env::var(CHILD_ENV) {
        return payload(&Namespace::new(&ns)?, samples);
    }

    let ns = Namespace::unique();
    let mut plant = ShmPlantEndpoint::create(&ns, UAV)?;
    let mut child = Command::new(std::env::current_exe()?)
        .arg(samples.to_string())
        .env(CHILD_ENV, ns.as_str())
        .stdout(Stdio::inherit())
        .spawn()?;
    // Wait until the payload is subscribed: it answers a probe sample.
    let probe = StateSample {
        t_s: -1.0,
        position: [0.0; 3],
        velocity: [0.0; 3],
        seq: 0,
    };
    while plant.wait_command(Duration::from_millis(50))?.is_none() {
        plant.publish_state(&probe)?;
    }

    let mut rtt = Vec::with_capacity(samples);
    for i in 0..samples {
        let s = StateSample {
            t_s: i as f64 * 0.1,
            position: [i as f64, 0.0, 60.0],
            velocity: [5.0, 0.0, 0.0],
            seq: realtime_ns(),
        };
        let start = Instant::now();
        plant.publish_state(&s)?;
        // Skip late answers to the probe: time this sample's own round trip.
        while plant
            .wait_command(TIMEOUT)?
            .ok_or("payload stopped answering")?
            .seq
            != s.seq
        {}
        rtt.push(start.elapsed().as_nanos() as u64);
    }
    let status = child.wait()?;
    let (median, p99) = percentiles(rtt);
    println!(
        "round trip plant → payload → plant: median {median:.1} µs, p99 {p99:.1} µs ({samples} samples)"
    );
    if !status.success() {
        return Err(format!("payload process failed: {status}").into());
    }
    Ok(())
}

fn payload(ns: &Namespace, samples: usize) -> Result<(), Box<dyn std::error::Error>> {
    let mut link = ShmPayloadLink::open(ns, UAV)?;
    let mut one_way = Vec::with_capacity(samples);
    while one_way.len() < samples {
        let s = link.wait_state(TIMEOUT)?.ok_or("plant stopped sending")?;
        if s.t_s >= 0.0 {
            one_way.push(realtime_ns().saturating_sub(s.seq));
        }
        link.send_command(&VelocityCommand {
            t_s: s.t_s,
            velocity: [0.0; 3],
            seq: s.seq,
        })?;
    }
    let (median, p99) = percentiles(one_way);
    println!(
        "one way plant → payload (iceoryx2 + event wake-up, two processes): median {median:.1} µs, p99 {p99:.1} µs ({samples} samples)"
    );
    Ok(())
}
