//! `hil run`'s progress line: sim time, the swarm's modes and the minimum separation so far,
//! read from the heartbeats on the uplink group — verified with the swarm key, so a forged
//! heartbeat cannot draw a failsafe or a near miss that never happened. Quiet when stderr is
//! not a terminal.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::net::UdpSocket;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};
use proto::uav_to_uav::{Entry, UavMode};
use proto::{Message, Verifier};

/// The progress display.
pub struct Progress {
    socket: Option<UdpSocket>,
    bar: Option<ProgressBar>,
    uavs: BTreeMap<u32, Entry>,
    t_s: f64,
    min_separation: Option<f64>,
    buf: Vec<u8>,
    verifier: Verifier,
}

impl Progress {
    /// Listens on the run's uplink group; believes only what `key` verifies.
    pub fn new(layout: &net::RunLayout, duration_s: f64, key: Option<proto::Key>) -> Self {
        let socket = net::multicast_receiver(layout.uplink, layout.interface).ok();
        if let Some(s) = &socket {
            let _ = s.set_nonblocking(true);
        }
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(duration_s as u64);
            bar.set_style(
                ProgressStyle::with_template("{spinner} sim {pos:>4}/{len} s  {msg}")
                    .unwrap_or_else(|_| ProgressStyle::default_spinner()),
            );
            bar.enable_steady_tick(Duration::from_millis(200));
            bar
        });
        Self {
            socket,
            bar,
            uavs: BTreeMap::new(),
            t_s: 0.0,
            min_separation: None,
            buf: vec![0; net::MAX_UDP_PAYLOAD],
            verifier: Verifier::new(key, Default::default()),
        }
    }

    /// One datagram from the uplink: a verified heartbeat updates the view, anything else is
    /// ignored.
    fn take(&mut self, bytes: &[u8]) {
        if let Ok((_, Message::Heartbeat(hb))) = self.verifier.open(net::wall_us(), bytes)
            && let Some(own) = hb.entries.first()
        {
            self.t_s = self.t_s.max(own.gps_time_s);
            self.uavs.insert(own.id, *own);
        }
    }

    /// Reads what arrived and redraws.
    pub fn update(&mut self) {
        let Some(socket) = self.socket.take() else {
            return;
        };
        let mut buf = std::mem::take(&mut self.buf);
        while let Ok((n, _)) = socket.recv_from(&mut buf) {
            self.take(&buf[..n]);
        }
        self.buf = buf;
        self.socket = Some(socket);
        let airborne: Vec<&Entry> = self.uavs.values().filter(|e| e.position[2] > 1.0).collect();
        for (i, a) in airborne.iter().enumerate() {
            for b in &airborne[i + 1..] {
                let d = (a.position[0] - b.position[0]).hypot(a.position[1] - b.position[1]);
                if self.min_separation.is_none_or(|m| d < m) {
                    self.min_separation = Some(d);
                }
            }
        }
        if let Some(bar) = &self.bar {
            let mut modes: BTreeMap<String, usize> = BTreeMap::new();
            for e in self.uavs.values() {
                *modes.entry(mode_name(e.mode).into()).or_default() += 1;
            }
            let modes: Vec<String> = modes.iter().map(|(m, n)| format!("{n} {m}")).collect();
            let sep = self
                .min_separation
                .map_or("-".into(), |d| format!("{d:.1} m"));
            bar.set_position(self.t_s as u64);
            bar.set_message(format!("{}  min separation {sep}", modes.join(", ")));
        }
    }

    /// A line above the bar (or on stderr).
    pub fn t_s(&self) -> f64 {
        self.t_s
    }

    /// Prints a line above the bar.
    pub fn println(&self, msg: &str) {
        match &self.bar {
            Some(bar) => bar.println(msg),
            None => eprintln!("{msg}"),
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

fn mode_name(m: UavMode) -> &'static str {
    match m {
        UavMode::Ground => "on ground",
        UavMode::Launch => "launching",
        UavMode::Mission => "on mission",
        UavMode::Recover => "recovering",
        UavMode::Land => "landing",
        UavMode::Landed => "landed",
        UavMode::Hold => "holding",
        UavMode::Failsafe => "FAILSAFE",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proto::uav_to_uav::Heartbeat;
    use proto::{Key, Signer};

    fn heartbeat(id: u32, mode: UavMode) -> Message {
        let own = Entry {
            id,
            valency: 0,
            total_known: 1,
            position: [0.0, 0.0, 60.0],
            velocity: [0.0; 3],
            gps_time_s: 42.0,
            mode,
            replacement_id: 0,
            target_id: 0,
            want_target_id: 0,
            cost: 0.0,
            status: 0,
            priority: 2,
        };
        Message::Heartbeat(Heartbeat { entries: vec![own] })
    }

    #[test]
    fn forged_heartbeats_do_not_reach_the_progress_line() {
        let key = Key::from_bytes([7; 32]);
        let mut p = Progress {
            socket: None,
            bar: None,
            uavs: BTreeMap::new(),
            t_s: 0.0,
            min_separation: None,
            buf: Vec::new(),
            verifier: Verifier::new(Some(key.clone()), Default::default()),
        };
        let now = net::wall_us();
        let forged = Signer::new(113, Some(Key::from_bytes([9; 32])))
            .seal(now, &heartbeat(113, UavMode::Failsafe))
            .unwrap();
        let unsigned = Signer::new(113, None)
            .seal(now, &heartbeat(113, UavMode::Failsafe))
            .unwrap();
        p.take(&forged);
        p.take(&unsigned);
        assert!(p.uavs.is_empty(), "a forged heartbeat was believed");
        let real = Signer::new(113, Some(key))
            .seal(now, &heartbeat(113, UavMode::Mission))
            .unwrap();
        p.take(&real);
        assert_eq!(p.uavs[&113].mode, UavMode::Mission);
        assert_eq!(p.t_s, 42.0);
    }
}
