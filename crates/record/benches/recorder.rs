//! Recorder throughput and size on disk.
//!
//! `cargo bench -p record --bench recorder` prints, before the criterion groups, the bytes per
//! message and an extrapolated "MCAP bytes per UAV-hour" for one UAV's traffic.

use std::hint::black_box;
use std::io::Cursor;
use std::time::Duration;

use criterion::{Criterion, Throughput};
use record::{JsonSchema, Recorder, RecorderConfig, topics};
use serde::Serialize;

/// Deterministic noise, so numbers compress like real telemetry rather than like constants.
struct Lcg(u64);
impl Lcg {
    fn next_f64(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn byte(&mut self) -> u8 {
        (self.next_f64() * 256.0) as u8
    }
}

/// About 200 bytes of JSON, like a plant state.
#[derive(Serialize)]
struct State {
    id: u32,
    t_ns: u64,
    position: [f64; 3],
    velocity: [f64; 3],
    heading_rad: f64,
    mode: &'static str,
}

#[derive(Serialize)]
struct Cmd {
    id: u32,
    seq: u64,
    velocity: [f64; 3],
}

#[derive(Serialize)]
struct Entry {
    id: u32,
    position: [f64; 3],
    velocity: [f64; 3],
    age_ms: u32,
}

#[derive(Serialize)]
struct Heartbeat {
    sender: u32,
    seq: u64,
    entries: Vec<Entry>,
}

#[derive(Serialize)]
struct Decision {
    id: u32,
    chosen: [f64; 3],
    preferred: [f64; 3],
    neighbours: Vec<u32>,
    admissible: bool,
    reason: &'static str,
}

#[derive(Serialize)]
struct Delivery {
    from: u32,
    to: u32,
    seq: u64,
    delivered: bool,
    latency_us: u32,
}

fn v3(rng: &mut Lcg, scale: f64) -> [f64; 3] {
    [
        rng.next_f64() * scale,
        rng.next_f64() * scale,
        rng.next_f64() * scale,
    ]
}

fn state(rng: &mut Lcg, t_ns: u64) -> State {
    State {
        id: 113,
        t_ns,
        position: v3(rng, 200.0),
        velocity: v3(rng, 5.0),
        heading_rad: rng.next_f64() * std::f64::consts::TAU,
        mode: "patrol",
    }
}

/// A datagram: a 24-byte header, a numeric body and a 32-byte HMAC tag (incompressible).
fn datagram(rng: &mut Lcg, len: usize) -> Vec<u8> {
    let mut d = Vec::with_capacity(len);
    d.extend_from_slice(b"SWHL\x01\x00\x00\x71");
    d.extend((8..len).map(|_| rng.byte()));
    d
}

fn config() -> RecorderConfig {
    RecorderConfig {
        chunk_size: 256 * 1024,
        compression: true,
        flush_every_ms_of_log_time: Some(1000),
    }
}

const SCHEMA: JsonSchema = JsonSchema::ANY_OBJECT;

/// One UAV for one hour: 10 Hz state and 10 Hz ground truth beside it, 4 Hz cmd, 1 Hz
/// heartbeat (8 entries), 4 Hz decision, 7 air deliveries per heartbeat, and every datagram
/// (state, cmd, heartbeat) raw on /net/raw.
fn uav_hour() -> (usize, u64) {
    let mut rng = Lcg(7);
    let mut rec = Recorder::new(Cursor::new(Vec::new()), config()).expect("recorder");
    let truth = topics::plant_truth(113);
    let (st, cm, hb, de) = (
        topics::plant_state(113),
        topics::uav_cmd(113),
        topics::uav_heartbeat(113),
        topics::uav_decision(113),
    );
    let mut messages = 0u64;
    for tick in 0..36_000u64 {
        // 100 ms ticks.
        let t = tick * 100_000_000;
        rec.write_json(&st, "swarm.PlantState", &SCHEMA, t, &state(&mut rng, t))
            .expect("state");
        rec.write_raw(topics::NET_RAW, t, &datagram(&mut rng, 110))
            .expect("raw");
        rec.write_json(&truth, "swarm.TruthSample", &SCHEMA, t, &state(&mut rng, t))
            .expect("truth");
        messages += 3;
        if tick % 10 == 0 || tick % 10 == 3 || tick % 10 == 5 || tick % 10 == 8 {
            let cmd = Cmd {
                id: 113,
                seq: tick,
                velocity: v3(&mut rng, 5.0),
            };
            rec.write_json(&cm, "swarm.Cmd", &SCHEMA, t, &cmd)
                .expect("cmd");
            rec.write_raw(topics::NET_RAW, t, &datagram(&mut rng, 90))
                .expect("raw");
            let decision = Decision {
                id: 113,
                chosen: v3(&mut rng, 5.0),
                preferred: v3(&mut rng, 5.0),
                neighbours: vec![112, 110, 102],
                admissible: true,
                reason: "right_side_pass",
            };
            rec.write_json(&de, "swarm.Decision", &SCHEMA, t, &decision)
                .expect("decision");
            messages += 3;
        }
        if tick.is_multiple_of(10) {
            let hbm = Heartbeat {
                sender: 113,
                seq: tick / 10,
                entries: (0..8)
                    .map(|i| Entry {
                        id: 100 + i,
                        position: v3(&mut rng, 200.0),
                        velocity: v3(&mut rng, 5.0),
                        age_ms: (rng.next_f64() * 1000.0) as u32,
                    })
                    .collect(),
            };
            rec.write_json(&hb, "swarm.Heartbeat", &SCHEMA, t, &hbm)
                .expect("hb");
            rec.write_raw(topics::NET_RAW, t, &datagram(&mut rng, 8 * 48 + 56))
                .expect("raw");
            messages += 2;
            for to in 0..7 {
                let d = Delivery {
                    from: 113,
                    to: 100 + to,
                    seq: tick / 10,
                    delivered: rng.next_f64() > 0.05,
                    latency_us: (rng.next_f64() * 5000.0) as u32,
                };
                rec.write_json(topics::AIR_DELIVERY, "swarm.Delivery", &SCHEMA, t, &d)
                    .expect("delivery");
                messages += 1;
            }
        }
    }
    let bytes = rec.finish().expect("finish").into_inner();
    (bytes.len(), messages)
}

const BATCH: u64 = 10_000;

fn json_bytes_per_message() -> (usize, usize) {
    let mut rng = Lcg(1);
    let one = serde_json::to_vec(&state(&mut rng, 0)).expect("json").len();
    let mut rec = Recorder::new(Cursor::new(Vec::new()), config()).expect("recorder");
    for i in 0..BATCH {
        let t = i * 10_000_000;
        rec.write_json("/plant/113/state", "s", &SCHEMA, t, &state(&mut rng, t))
            .expect("write");
    }
    (one, rec.finish().expect("finish").into_inner().len())
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("recorder");
    g.measurement_time(Duration::from_secs(4));
    g.sample_size(15);
    g.throughput(Throughput::Elements(BATCH));
    let mut rng = Lcg(1);
    let states: Vec<State> = (0..BATCH).map(|i| state(&mut rng, i)).collect();
    let raws: Vec<Vec<u8>> = (0..BATCH).map(|_| datagram(&mut rng, 300)).collect();
    g.bench_function("json_state_200B_zstd", |b| {
        b.iter(|| {
            let mut rec = Recorder::new(Cursor::new(Vec::new()), config()).expect("recorder");
            for (i, s) in states.iter().enumerate() {
                let t = i as u64 * 10_000_000;
                rec.write_json("/plant/113/state", "s", &SCHEMA, t, s)
                    .expect("write");
            }
            black_box(rec.finish().expect("finish"))
        })
    });
    g.bench_function("raw_300B_zstd", |b| {
        b.iter(|| {
            let mut rec = Recorder::new(Cursor::new(Vec::new()), config()).expect("recorder");
            for (i, d) in raws.iter().enumerate() {
                rec.write_raw(topics::NET_RAW, i as u64 * 10_000_000, d)
                    .expect("write");
            }
            black_box(rec.finish().expect("finish"))
        })
    });
    g.finish();
}

fn main() {
    let (one, total) = json_bytes_per_message();
    println!(
        "json state: {one} B of JSON per message, {:.1} B per message on disk (zstd, {BATCH} messages)",
        total as f64 / BATCH as f64
    );
    let (bytes, messages) = uav_hour();
    println!(
        "one UAV-hour: {messages} messages, {bytes} B ({:.2} MiB), {:.1} B per message",
        bytes as f64 / (1024.0 * 1024.0),
        bytes as f64 / messages as f64
    );
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c);
    c.final_summary();
}
