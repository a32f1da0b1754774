//! The GCS mission timeline, sans IO: it reads the swarm's status reports and decides which
//! command to broadcast, repeating each one until every addressed UAV shows it took effect.

use std::collections::{BTreeMap, VecDeque};

use proto::gcs_to_uav::{Command, GcsCommand, MissionParams, Target};
use proto::uav_to_gcs::UavStatus;
use proto::uav_to_uav::UavMode;

/// How long every UAV must have reported `Landed` before the timeline is done (s). A payload
/// says Landed from its own height estimate (GPS, noisy), possibly a few decimetres up, and then
/// presses down; the run ends on the ground, where the judge looks, not above it.
pub const LANDED_SETTLE_S: f64 = 3.0;

/// When the timeline moves on from one phase to the next (sim seconds).
#[derive(Clone, Debug, PartialEq)]
pub struct TimelineConfig {
    /// Launch no earlier than this.
    pub launch_at_s: f64,
    /// Start the mission at this time; `None`: as soon as every UAV is at altitude.
    pub start_mission_at_s: Option<f64>,
    /// Recover once every UAV has done this many mission cycles (patrol cycles; a goto counts
    /// one on arrival). `None` with no `recover_at_s`: never recover by condition.
    pub recover_after_cycles: Option<u32>,
    /// Recover at this time at the latest.
    pub recover_at_s: Option<f64>,
    /// Command a landing at this time; `None`: the UAVs land on arriving at their launch point.
    pub land_at_s: Option<f64>,
    /// Repeat the current command this often until it took effect.
    pub retry_s: f64,
    /// A UAV silent this long is lost: the timeline goes on without it.
    pub lost_after_s: f64,
    /// A heard UAV that has not followed a repeated command for this long is reported.
    pub ack_timeout_s: f64,
}

/// Where the timeline is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Phase {
    /// Sending each UAV its mission until its status shows the mission id.
    Params,
    /// Waiting for the launch time, then launching until every UAV left the ground.
    Launch,
    /// Waiting for every UAV at altitude, then starting the mission.
    StartMission,
    /// Waiting for the mission cycles, then recovering.
    Recover,
    /// Waiting for every UAV to land (or commanding it at `land_at_s`).
    Land,
    /// Every UAV landed (or is lost).
    Done,
}

/// What the GCS reports.
#[derive(Clone, Debug, PartialEq)]
pub enum GcsEvent {
    /// The timeline entered a phase.
    PhaseChanged {
        /// Sim time.
        t_s: f64,
        /// The new phase.
        phase: Phase,
    },
    /// A UAV has not been heard for `lost_after_s`.
    UavLost {
        /// Sim time.
        t_s: f64,
        /// The UAV.
        id: u32,
        /// The phase it was lost in.
        phase: Phase,
    },
    /// A UAV is heard but has not done what the phase's command asks for `ack_timeout_s`
    /// (reported once per phase).
    NotTakingEffect {
        /// Sim time.
        t_s: f64,
        /// The UAV.
        id: u32,
        /// The phase whose command it has not followed.
        phase: Phase,
    },
    /// A UAV was heard again after being reported lost.
    UavBack {
        /// Sim time.
        t_s: f64,
        /// The UAV.
        id: u32,
    },
    /// A resumed timeline heard the swarm and takes up the mission in this phase.
    Resumed {
        /// Sim time.
        t_s: f64,
        /// The phase the statuses put it in.
        phase: Phase,
    },
}

#[derive(Clone, Debug, Default)]
struct UavView {
    status: Option<UavStatus>,
    last_heard_s: Option<f64>,
    lost: bool,
}

/// The GCS logic of one run.
pub struct Timeline {
    config: TimelineConfig,
    missions: BTreeMap<u32, MissionParams>,
    uavs: BTreeMap<u32, UavView>,
    phase: Phase,
    next_seq: u32,
    /// The command of the current phase, with its seq.
    current: Current,
    next_send_s: f64,
    started_s: f64,
    /// When the current phase's command was first sent, and who was reported for ignoring it.
    command_since_s: Option<f64>,
    reported: Vec<u32>,
    outbox: VecDeque<GcsCommand>,
    events: VecDeque<GcsEvent>,
    /// A resumed timeline listens before it commands (see [`Timeline::resume`]); the time it
    /// first heard a UAV.
    listening: Option<Option<f64>>,
    /// Since when every UAV has been landed or lost (see [`LANDED_SETTLE_S`]).
    all_landed_since_s: Option<f64>,
}

impl Timeline {
    /// A timeline for these missions (one per UAV), starting at sim time `now_s`.
    pub fn new(config: TimelineConfig, missions: Vec<MissionParams>, now_s: f64) -> Self {
        let uavs = missions
            .iter()
            .map(|m| (m.uav_id, UavView::default()))
            .collect();
        let missions = missions.into_iter().map(|m| (m.uav_id, m)).collect();
        Self {
            config,
            missions,
            uavs,
            phase: Phase::Params,
            next_seq: 1,
            current: Current::None,
            next_send_s: now_s,
            started_s: now_s,
            command_since_s: None,
            reported: Vec::new(),
            outbox: VecDeque::new(),
            events: VecDeque::new(),
            listening: None,
            all_landed_since_s: None,
        }
    }

    /// A timeline that takes over a swarm already flying (the GCS crashed and was restarted):
    /// it sends nothing until it has heard every UAV's status, or `lost_after_s` after the first
    /// (then it goes on without the silent ones). The phases whose effect the statuses already
    /// show (mission loaded, launched, on mission, cycles done) are passed at once, so the
    /// mission goes on where it is instead of starting again.
    pub fn resume(config: TimelineConfig, missions: Vec<MissionParams>) -> Self {
        let mut timeline = Self::new(config, missions, 0.0);
        timeline.listening = Some(None);
        timeline
    }

    /// Whether a resumed timeline is still listening before it commands.
    pub fn is_listening(&self) -> bool {
        self.listening.is_some()
    }

    /// Ends the listening of a resumed timeline once every UAV is heard or the wait is over.
    fn check_listening(&mut self, now_s: f64) {
        let Some(first_heard) = self.listening else {
            return;
        };
        let everyone_heard = self.uavs.values().all(|v| v.status.is_some());
        let waited_out = first_heard.is_some_and(|t| now_s - t > self.config.lost_after_s);
        if everyone_heard || waited_out {
            self.listening = None;
            self.advance(now_s);
            self.events.push_back(GcsEvent::Resumed {
                t_s: now_s,
                phase: self.phase,
            });
            self.send_now(now_s);
        }
    }

    /// The phase now.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The latest status of every UAV (`None`: never heard).
    pub fn statuses(&self) -> impl Iterator<Item = (u32, Option<&UavStatus>, bool)> {
        self.uavs
            .iter()
            .map(|(id, v)| (*id, v.status.as_ref(), v.lost))
    }

    /// UAVs that were lost (silent for `lost_after_s`) and not heard again.
    pub fn lost(&self) -> Vec<u32> {
        self.uavs
            .iter()
            .filter(|(_, v)| v.lost)
            .map(|(id, _)| *id)
            .collect()
    }

    /// True when every UAV has landed (none lost): the GCS's success.
    pub fn all_landed(&self) -> bool {
        self.uavs
            .values()
            .all(|v| !v.lost && matches!(v.status.as_ref().map(|s| s.mode), Some(UavMode::Landed)))
    }

    /// A status report from UAV `sender`.
    pub fn handle_status(&mut self, now_s: f64, sender: u32, status: &UavStatus) {
        let Some(view) = self.uavs.get_mut(&sender) else {
            return; // not part of this mission
        };
        view.status = Some(*status);
        view.last_heard_s = Some(now_s);
        if self.listening == Some(None) {
            // Sim time starts for a resumed timeline when it first hears the swarm.
            self.listening = Some(Some(now_s));
            self.started_s = now_s;
        }
        if view.lost {
            view.lost = false;
            self.events.push_back(GcsEvent::UavBack {
                t_s: now_s,
                id: sender,
            });
        }
        self.advance(now_s);
        self.check_listening(now_s);
    }

    /// Time passed: check for lost UAVs, phase changes and repeats.
    pub fn handle_timeout(&mut self, now_s: f64) {
        if self.listening == Some(None) {
            return; // a resumed timeline that has heard nobody yet: its clock has not started
        }
        self.check_listening(now_s);
        let lost_after = self.config.lost_after_s;
        let started = self.started_s;
        for (id, view) in &mut self.uavs {
            let heard = view.last_heard_s.unwrap_or(started);
            if !view.lost && now_s - heard > lost_after {
                view.lost = true;
                self.events.push_back(GcsEvent::UavLost {
                    t_s: now_s,
                    id: *id,
                    phase: self.phase,
                });
            }
        }
        self.advance(now_s);
        self.report_not_taking_effect(now_s);
        if now_s >= self.next_send_s {
            self.next_send_s = now_s + self.config.retry_s;
            self.send_current();
        }
    }

    /// Reports, once per phase, each heard UAV that has not followed the phase's command for
    /// `ack_timeout_s` although it was repeated.
    fn report_not_taking_effect(&mut self, now_s: f64) {
        let Some(since) = self.command_since_s else {
            return;
        };
        if now_s - since < self.config.ack_timeout_s {
            return;
        }
        let pending: Vec<u32> = self
            .active()
            .filter(|(id, s)| !self.took_effect(**id, s) && !self.reported.contains(id))
            .map(|(id, _)| *id)
            .collect();
        for id in pending {
            self.reported.push(id);
            self.events.push_back(GcsEvent::NotTakingEffect {
                t_s: now_s,
                id,
                phase: self.phase,
            });
        }
    }

    /// When [`Timeline::handle_timeout`] is due.
    pub fn poll_timeout(&self) -> f64 {
        self.next_send_s
    }

    /// A command typed by hand (bench work with real boards): sent once, with a new seq.
    pub fn manual(&mut self, target: Target, command: Command) {
        let command_seq = self.take_seq();
        self.outbox.push_back(GcsCommand {
            target,
            command_seq,
            command,
        });
    }

    /// The next command to broadcast.
    pub fn poll_transmit(&mut self) -> Option<GcsCommand> {
        self.outbox.pop_front()
    }

    /// The next event.
    pub fn poll_event(&mut self) -> Option<GcsEvent> {
        self.events.pop_front()
    }

    /// UAVs that count for phase conditions: heard and not lost.
    fn active(&self) -> impl Iterator<Item = (&u32, &UavStatus)> {
        self.uavs
            .iter()
            .filter(|(_, v)| !v.lost)
            .filter_map(|(id, v)| v.status.as_ref().map(|s| (id, s)))
    }

    /// Every UAV not lost is heard from and `pred` holds for each (id, last status).
    fn everyone(&self, pred: impl Fn(u32, &UavStatus) -> bool) -> bool {
        let known = self.uavs.values().filter(|v| !v.lost).count();
        known > 0 && self.active().count() == known && self.active().all(|(id, s)| pred(*id, s))
    }

    /// Whether UAV `id` with status `s` has done what the current phase asks of it.
    fn took_effect(&self, id: u32, s: &UavStatus) -> bool {
        use UavMode as M;
        match self.phase {
            Phase::Params => self
                .missions
                .get(&id)
                .is_some_and(|m| m.mission_id == s.mission_id),
            // A UAV in failsafe (no plant state) has not taken any command yet: wait for it.
            Phase::Launch => matches!(
                s.mode,
                M::Launch | M::Mission | M::Hold | M::Recover | M::Land
            ),
            Phase::StartMission => matches!(s.mode, M::Mission | M::Recover | M::Land | M::Landed),
            Phase::Recover => matches!(s.mode, M::Recover | M::Land | M::Landed),
            Phase::Land | Phase::Done => s.mode == M::Landed,
        }
    }

    /// Every UAV not lost shows the current phase's command took effect.
    fn everyone_took_effect(&self) -> bool {
        self.everyone(|id, s| self.took_effect(id, s))
    }

    fn advance(&mut self, now_s: f64) {
        loop {
            let next = match self.phase {
                Phase::Done => None,
                Phase::Land => self.settled_on_the_ground(now_s).then_some(Phase::Done),
                Phase::Params => self.everyone_took_effect().then_some(Phase::Launch),
                Phase::Launch => self.everyone_took_effect().then_some(Phase::StartMission),
                Phase::StartMission => self.everyone_took_effect().then_some(Phase::Recover),
                Phase::Recover => self.everyone_took_effect().then_some(Phase::Land),
            };
            let Some(next) = next else { break };
            self.phase = next;
            self.current = Current::None;
            self.command_since_s = None;
            self.reported.clear();
            self.events.push_back(GcsEvent::PhaseChanged {
                t_s: now_s,
                phase: next,
            });
        }
        self.choose_command(now_s);
    }

    /// Every UAV landed or lost, for [`LANDED_SETTLE_S`] now.
    fn settled_on_the_ground(&mut self, now_s: f64) -> bool {
        if !self.all_landed_or_lost() {
            self.all_landed_since_s = None;
            return false;
        }
        let since = *self.all_landed_since_s.get_or_insert(now_s);
        now_s - since >= LANDED_SETTLE_S
    }

    fn all_landed_or_lost(&self) -> bool {
        self.uavs
            .values()
            .all(|v| v.lost || matches!(v.status.as_ref().map(|s| s.mode), Some(UavMode::Landed)))
    }

    /// Decides the command of the current phase once its condition holds.
    fn choose_command(&mut self, now_s: f64) {
        if !matches!(self.current, Current::None) {
            return;
        }
        let c = &self.config;
        let command = match self.phase {
            Phase::Params => {
                let missions: Vec<MissionParams> = self.missions.values().cloned().collect();
                let per_uav = missions.into_iter().map(|m| (self.take_seq(), m)).collect();
                self.current = Current::Missions(per_uav);
                self.send_now(now_s);
                return;
            }
            Phase::Launch => (now_s >= c.launch_at_s).then_some(Command::Launch),
            Phase::StartMission => {
                let at_altitude = self.everyone(|_, s| s.at_altitude);
                let due = c.start_mission_at_s.map_or(at_altitude, |t| now_s >= t);
                due.then_some(Command::StartMission)
            }
            Phase::Recover => {
                let cycles_done = c
                    .recover_after_cycles
                    .is_some_and(|n| self.everyone(|_, s| s.patrol_cycles_done >= n));
                let due = c.recover_at_s.is_some_and(|t| now_s >= t);
                (cycles_done || due).then_some(Command::Recover)
            }
            Phase::Land => c
                .land_at_s
                .is_some_and(|t| now_s >= t)
                .then_some(Command::Land),
            Phase::Done => None,
        };
        if let Some(command) = command {
            let seq = self.take_seq();
            self.current = Current::All(seq, command);
            self.send_now(now_s);
        }
    }

    fn take_seq(&mut self) -> u32 {
        let seq = self.next_seq;
        self.next_seq += 1;
        seq
    }

    fn send_now(&mut self, now_s: f64) {
        self.command_since_s = Some(now_s);
        self.next_send_s = now_s + self.config.retry_s;
        self.send_current();
    }

    /// (Re)sends the current command: each mission to its UAV until it is acknowledged, other
    /// commands to all (a repeat has the same seq, so a UAV that already applied it ignores it;
    /// it also tells the UAVs the GCS is alive).
    fn send_current(&mut self) {
        if self.is_listening() {
            return;
        }
        match &self.current {
            // Waiting between phases (e.g. for the patrol cycles): say the GCS is alive, so
            // only a lost ground link makes a UAV report it silent.
            Current::None => self.outbox.push_back(GcsCommand {
                target: Target::All,
                command_seq: 0,
                command: Command::KeepAlive,
            }),
            Current::Missions(per_uav) => {
                for (seq, m) in per_uav {
                    let acked = self
                        .uavs
                        .get(&m.uav_id)
                        .and_then(|v| v.status.as_ref())
                        .is_some_and(|s| s.mission_id == m.mission_id);
                    if !acked {
                        self.outbox.push_back(GcsCommand {
                            target: Target::Ids(vec![m.uav_id]),
                            command_seq: *seq,
                            command: Command::Params(m.clone()),
                        });
                    }
                }
            }
            Current::All(seq, command) => self.outbox.push_back(GcsCommand {
                target: Target::All,
                command_seq: *seq,
                command: command.clone(),
            }),
        }
    }
}

/// The command(s) of the current phase.
enum Current {
    /// Nothing to send yet (the phase's condition does not hold).
    None,
    /// One mission per UAV, each with its own seq.
    Missions(Vec<(u32, MissionParams)>),
    /// One command for every UAV.
    All(u32, Command),
}
