//! `hil run`'s progress line: sim time, the swarm's modes and the minimum separation so far,
//! read from the heartbeats on the uplink group. Quiet when stderr is not a terminal.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::net::UdpSocket;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};
use proto::Message;
use proto::uav_to_uav::{Entry, UavMode};

/// The progress display.
pub struct Progress {
    socket: Option<UdpSocket>,
    bar: Option<ProgressBar>,
    uavs: BTreeMap<u32, Entry>,
    t_s: f64,
    min_separation: Option<f64>,
    buf: Vec<u8>,
}

impl Progress {
    /// Listens on the run's uplink group.
    pub fn new(layout: &net::RunLayout, duration_s: f64) -> Self {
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
            buf: vec![0; net::MAX_DATAGRAM],
        }
    }

    /// Reads what arrived and redraws.
    pub fn update(&mut self) {
        let Some(socket) = &self.socket else { return };
        while let Ok((n, _)) = socket.recv_from(&mut self.buf) {
            if let Ok((_, Message::Heartbeat(hb))) = proto::decode(&self.buf[..n])
                && let Some(own) = hb.entries.first()
            {
                self.t_s = self.t_s.max(own.gps_time_s);
                self.uavs.insert(own.id, *own);
            }
        }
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
