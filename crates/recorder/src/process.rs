//! `hil record`: the recorder process. It takes the recorder links (TCP: plant tap, air
//! reports, payloads' decisions, heartbeats and statuses, GCS commands), still listens on its
//! UDP socket and on the GCS and uplink groups (forgeries on the air, boards without
//! `--recorder`), and writes everything once into one MCAP file, the decoded message on its
//! topic and the exact bytes on `/net/raw`. Chunks are closed every second, so a recording cut
//! short by a crash reads up to its last second.

use std::collections::BTreeMap;
use std::sync::atomic::Ordering;
use std::sync::mpsc::RecvTimeoutError;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use proto::{Message, Verifier};

use crate::dedup::Seen;
use crate::links::Links;
use crate::mcap_sink::McapSink;
use crate::reject_sampler::{RejectSampler, Surplus, Verdict};
use crate::sink::{Recorded, Sink};

/// After the stop signal, the recorder waits for its links to end; it gives up when nothing
/// came over them for this long…
const DRAIN_IDLE: Duration = Duration::from_secs(10);
/// …or after this long in all (`hil run` waits 60 s before it kills the recorder).
const DRAIN_MAX: Duration = Duration::from_secs(50);

enum Inbound {
    /// A datagram and when it was received (wall µs: its freshness is judged at arrival).
    Datagram(Vec<u8>, u64),
    Link(net::LinkEvent),
}

/// Records until SIGINT/SIGTERM, then finishes the file properly.
pub fn run(args: launch::RecordArgs) -> Result<()> {
    let scenario = launch::load_scenario(&args.scenario)?;
    let key = args.swarm_key.load()?;
    let stop = launch::stop_flag()?;
    let (tx, inbox) = net::receive_queue();
    let listener = std::net::TcpListener::bind(args.listen)
        .with_context(|| format!("recorder link listener {}", args.listen))?;
    net::spawn_link_listener(listener, tx.clone(), Inbound::Link)?;
    net::spawn_receiver(
        "tap",
        net::unicast(args.listen).with_context(|| format!("recorder socket {}", args.listen))?,
        tx.clone(),
        |bytes, _| Inbound::Datagram(bytes, net::wall_us()),
        // Nothing is limited: the recorder keeps what it hears (the plant's tap is one source).
        None,
    )?;
    net::spawn_receiver(
        "downlink",
        net::multicast_receiver(args.groups.downlink, args.groups.interface)?,
        tx.clone(),
        |bytes, _| Inbound::Datagram(bytes, net::wall_us()),
        None,
    )?;
    net::spawn_receiver(
        "uplink",
        net::multicast_receiver(args.groups.uplink, args.groups.interface)?,
        tx,
        |bytes, _| Inbound::Datagram(bytes, net::wall_us()),
        None,
    )?;
    let recorder = record::create_file(&args.out, record::RecorderConfig::default())
        .with_context(|| format!("creating {}", args.out.display()))?;
    let mut sink = McapSink::new(recorder, &scenario);
    let mut decoder = Decoder {
        verifier: Verifier::new(key.clone(), Default::default()),
        key,
        seen: Seen::default(),
        rejects: RejectSampler::default(),
        links: Links::default(),
        t_s: 0.0,
        received: 0,
        undecodable: 0,
        duplicates: 0,
    };
    let mut last_flush = Instant::now();
    tracing::info!(out = %args.out.display(), "recorder up");
    // Set at the stop signal: when the drain began, and when a link last brought something.
    let mut drain: Option<(Instant, Instant)> = None;
    loop {
        match inbox.recv_timeout(Duration::from_millis(100)) {
            Ok(inbound) => {
                if let (Inbound::Link(_), Some((_, progress))) = (&inbound, &mut drain) {
                    *progress = Instant::now();
                }
                decoder.handle(inbound, &mut sink);
            }
            Err(RecvTimeoutError::Timeout) => {
                if drain.is_some() && decoder.links.open() == 0 {
                    break;
                }
            }
            Err(RecvTimeoutError::Disconnected) => break,
        }
        if drain.is_none() && stop.load(Ordering::Relaxed) {
            let open = decoder.links.open();
            tracing::info!(open, "stopping: draining the recorder links");
            drain = Some((Instant::now(), Instant::now()));
        }
        if let Some((began, progress)) = drain
            && (progress.elapsed() >= DRAIN_IDLE || began.elapsed() >= DRAIN_MAX)
        {
            tracing::warn!(
                open = decoder.links.open(),
                "drain deadline: links still open"
            );
            break;
        }
        if last_flush.elapsed() >= Duration::from_secs(1) {
            last_flush = Instant::now();
            sink.flush();
        }
    }
    // Left only when a drain deadline passed: counted, not written (the deadline bounds the
    // recorder's stop, and `hil run` kills it after 60 s).
    let unprocessed = inbox.try_iter().count();
    let drain_s = drain.map_or(0.0, |(began, _)| began.elapsed().as_secs_f64());
    decoder
        .rejects
        .finish(&mut |s| record_surplus(&mut sink, s));
    let counts: BTreeMap<String, u64> = sink.counts().clone();
    let errors = sink.errors();
    sink.finish().context("finishing the MCAP file")?;
    tracing::info!(received = decoder.received, drain_s, "recorder stopped");
    if let Some(path) = &args.counters_out {
        let report = serde_json::json!({
            "received": decoder.received,
            "undecodable": decoder.undecodable,
            "duplicates": decoder.duplicates,
            "write_errors": errors,
            "rejected": decoder.verifier.counters(),
            "topics": counts,
            "links": decoder.links.report(),
            "drain_s": drain_s,
            "unprocessed_at_drain_deadline": unprocessed,
        });
        std::fs::write(path, serde_json::to_vec_pretty(&report)?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

struct Decoder {
    /// For datagrams (groups and the UDP socket); each link has its own.
    verifier: Verifier,
    key: Option<proto::Key>,
    seen: Seen,
    /// Bounds what a flood of rejected datagrams costs the recording.
    rejects: RejectSampler,
    links: Links,
    /// Verified datagrams not recorded because they already were (by any path).
    duplicates: u64,
    /// Latest sim time seen: the log time of messages that carry none.
    t_s: f64,
    received: u64,
    undecodable: u64,
}

impl Decoder {
    fn handle(&mut self, inbound: Inbound, sink: &mut dyn Sink) {
        match inbound {
            Inbound::Datagram(bytes, at_us) => self.record(&bytes, at_us, None, sink),
            Inbound::Link(net::LinkEvent::Data { conn, bytes, .. }) => {
                self.record(&bytes, net::wall_us(), Some(conn), sink)
            }
            Inbound::Link(net::LinkEvent::Opened { conn, peer }) => {
                tracing::debug!(conn, %peer, "link opened");
                self.links.opened(conn, peer, self.key.clone());
            }
            Inbound::Link(net::LinkEvent::Closed { conn, report }) => {
                tracing::debug!(conn, ?report, "link closed");
                if let Some(c) = self.links.conns.get_mut(&conn) {
                    c.closed = Some(report);
                }
            }
            Inbound::Link(net::LinkEvent::Refused { peer }) => {
                tracing::warn!(%peer, "too many recorder links: refused one");
                self.links.refused += 1;
            }
        }
    }

    /// Verifies, deduplicates and records one datagram (`conn`: it came over that link).
    fn record(&mut self, bytes: &[u8], at_us: u64, conn: Option<u64>, sink: &mut dyn Sink) {
        self.received += 1;
        let mut link = conn.and_then(|n| self.links.conns.get_mut(&n));
        let verifier = match link.as_deref_mut() {
            Some(c) => {
                c.frames += 1;
                &mut c.verifier
            }
            None => &mut self.verifier,
        };
        let (header, message) = match verifier.open(at_us, bytes) {
            Ok(ok) => {
                if let Some(c) = link.as_deref_mut() {
                    c.senders.insert(ok.0.sender);
                }
                if !self.seen.first_time(&ok.0) {
                    self.duplicates += 1;
                    if let Some(c) = link {
                        c.duplicates += 1;
                    }
                    return;
                }
                if let Some(c) = link {
                    c.recorded += 1;
                }
                ok
            }
            Err(reject) => {
                if let Some(c) = link {
                    c.rejected += 1;
                }
                if proto::decode(bytes).is_err() {
                    self.undecodable += 1;
                }
                let (t, reason) = (self.t_s, reject.to_string());
                let mut flush = |s: Surplus| record_surplus(sink, s);
                if self.rejects.note(t, &reason, bytes, &mut flush) == Verdict::Record {
                    let (receiver, count) = (None, 1);
                    let item = Recorded::Rejected {
                        receiver,
                        reason,
                        bytes,
                        count,
                    };
                    sink.record(t, item);
                }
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
            Message::VelocityCommand(command) => sink.record(t, Recorded::Command { id, command }),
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
                match serde_json::from_str::<avoid::DecisionRecord>(&trace.json) {
                    Ok(r) => sink.record(trace.t_s, Recorded::Decision { id, record: &r }),
                    Err(e) => tracing::warn!(id, error = %e, "decision trace does not parse"),
                }
            }
            Message::BridgeHello(_) => {}
        }
    }
}

/// One `/net/rejected` record for a second's surplus of one reason.
fn record_surplus(sink: &mut dyn Sink, s: Surplus) {
    let item = Recorded::Rejected {
        receiver: None,
        reason: s.reason,
        bytes: &s.bytes,
        count: s.count,
    };
    sink.record(s.t_s, item);
}
