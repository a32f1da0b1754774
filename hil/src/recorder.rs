//! `hil record`: the recorder process. It listens on its own socket (plant tap, air reports,
//! decisions) and on the GCS and uplink groups, and writes everything into one MCAP file, the
//! decoded message on its topic and the exact bytes on `/net/raw`. Chunks are closed every
//! second, so a recording cut short by a crash reads up to its last second.

use std::collections::BTreeMap;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4};
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::sync::mpsc::channel;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use proto::{Message, Verifier};

use crate::mcap_sink::McapSink;
use crate::sink::{Recorded, Sink};

/// Options of `hil record`.
#[derive(Debug, clap::Args)]
pub struct RecordArgs {
    /// Scenario (for the 3-D scene: obstacles and safe distance).
    pub scenario: String,
    /// The recorder's own socket.
    #[arg(long)]
    pub listen: SocketAddr,
    /// GCS → UAV group to listen to.
    #[arg(long)]
    pub downlink: SocketAddrV4,
    /// UAV → GCS group to listen to.
    #[arg(long)]
    pub uplink: SocketAddrV4,
    /// Interface address of the groups.
    #[arg(long, default_value = "127.0.0.1")]
    pub interface: Ipv4Addr,
    /// The MCAP file to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Swarm key file (datagrams that do not verify are recorded on /net/rejected).
    #[arg(long, conflicts_with = "no_key")]
    pub key: Option<PathBuf>,
    /// Run without a key.
    #[arg(long)]
    pub no_key: bool,
    /// Write the per-topic counts as JSON here on exit.
    #[arg(long)]
    pub counters_out: Option<PathBuf>,
}

/// Records until SIGINT/SIGTERM, then finishes the file properly.
pub fn run(args: RecordArgs) -> Result<()> {
    let scenario = crate::load_scenario(&args.scenario)?;
    let key = crate::key_from_args(args.key.as_deref(), args.no_key)?;
    let stop = crate::stop_flag()?;
    let (tx, inbox) = channel();
    net::spawn_receiver(
        "tap",
        net::unicast(args.listen).with_context(|| format!("recorder socket {}", args.listen))?,
        tx.clone(),
        |bytes, _| bytes,
    )?;
    net::spawn_receiver(
        "downlink",
        net::multicast_receiver(args.downlink, args.interface)?,
        tx.clone(),
        |bytes, _| bytes,
    )?;
    net::spawn_receiver(
        "uplink",
        net::multicast_receiver(args.uplink, args.interface)?,
        tx,
        |bytes, _| bytes,
    )?;
    let recorder = record::create_file(&args.out, record::RecorderConfig::default())
        .with_context(|| format!("creating {}", args.out.display()))?;
    let mut sink = McapSink::new(recorder, &scenario);
    let mut decoder = Decoder {
        verifier: Verifier::new(key, Default::default()),
        t_s: 0.0,
        received: 0,
        undecodable: 0,
    };
    let mut last_flush = Instant::now();
    tracing::info!(out = %args.out.display(), "recorder up");
    loop {
        match inbox.recv_timeout(Duration::from_millis(100)) {
            Ok(bytes) => decoder.record(&bytes, &mut sink),
            Err(_) if stop.load(Ordering::Relaxed) => break,
            Err(_) => {}
        }
        if last_flush.elapsed() >= Duration::from_secs(1) {
            last_flush = Instant::now();
            sink.flush();
        }
    }
    // What arrived before the stop signal is still written.
    while let Ok(bytes) = inbox.try_recv() {
        decoder.record(&bytes, &mut sink);
    }
    let counts: BTreeMap<String, u64> = sink.counts().clone();
    let errors = sink.errors();
    sink.finish().context("finishing the MCAP file")?;
    tracing::info!(received = decoder.received, "recorder stopped");
    if let Some(path) = &args.counters_out {
        let report = serde_json::json!({
            "received": decoder.received,
            "undecodable": decoder.undecodable,
            "write_errors": errors,
            "rejected": decoder.verifier.counters(),
            "topics": counts,
        });
        std::fs::write(path, serde_json::to_vec_pretty(&report)?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

struct Decoder {
    verifier: Verifier,
    /// Latest sim time seen: the log time of messages that carry none.
    t_s: f64,
    received: u64,
    undecodable: u64,
}

impl Decoder {
    fn record(&mut self, bytes: &[u8], sink: &mut dyn Sink) {
        self.received += 1;
        let (header, message) = match self.verifier.open(net::wall_us(), bytes) {
            Ok(ok) => ok,
            Err(reject) => {
                if proto::decode(bytes).is_err() {
                    self.undecodable += 1;
                }
                let t = self.t_s;
                sink.record(
                    t,
                    Recorded::Rejected {
                        receiver: None,
                        reason: reject.to_string(),
                        bytes,
                    },
                );
                return;
            }
        };
        let id = header.sender;
        match &message {
            Message::State(s) => self.t_s = self.t_s.max(s.t_s),
            Message::Truth(s) => self.t_s = self.t_s.max(s.t_s),
            Message::Air(r) => self.t_s = self.t_s.max(r.t_s),
            _ => {}
        }
        let t = self.t_s;
        match &message {
            Message::State(sample) => sink.record(t, Recorded::State { id, sample }),
            Message::Truth(sample) => sink.record(t, Recorded::Truth { id, sample }),
            Message::Command(command) => sink.record(t, Recorded::Command { id, command }),
            Message::Heartbeat(heartbeat) => sink.record(
                t,
                Recorded::Heartbeat {
                    id,
                    heartbeat,
                    bytes,
                },
            ),
            Message::Status(status) => sink.record(t, Recorded::Status { id, status, bytes }),
            Message::Gcs(command) => sink.record(t, Recorded::Gcs { command, bytes }),
            Message::Air(report) => sink.record(t, Recorded::Air(report)),
            Message::Decision(trace) => {
                match serde_json::from_str::<avoid::Decision>(&trace.json) {
                    Ok(decision) => sink.record(
                        trace.t_s,
                        Recorded::Decision {
                            id,
                            decision: &decision,
                        },
                    ),
                    Err(e) => tracing::warn!(id, error = %e, "decision trace does not parse"),
                }
            }
            Message::BridgeHello(_) => {}
        }
    }
}
