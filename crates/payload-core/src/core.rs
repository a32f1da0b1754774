//! The payload state machine: handed the time and its inputs, it hands back what to send.

use std::collections::VecDeque;

use glam::{DVec2, DVec3};
use proto::RejectCounters;
use proto::gcs_to_uav::{Command, GcsCommand, Target};
use proto::plant_to_uav::StateSample;
use proto::uav_to_gcs::{PayloadCounters, UavStatus};
use proto::uav_to_plant::VelocityCommand;
use proto::uav_to_uav::{Entry, Heartbeat, UavMode, status};

use crate::config::{GcsSilencePolicy, PayloadConfig};
use crate::guidance;
use crate::lost::{FleetModel, LostNeighbours};
use crate::make_way::MakeWay;
use crate::mission::{Mission, Rates};
use crate::navigator::{Navigator, Replan, Steer};
use crate::output::{Event, Transmit};
use crate::position_filter::PositionFilter;
use crate::velocity_loop::VelocityLoop;

/// Loop settings used until the GCS sends a mission (the paper's HIL values).
pub const DEFAULT_RATES: Rates = Rates {
    command_hz: 4.0,
    heartbeat_hz: 1.0,
};
const DEFAULT_CRUISE_ALTITUDE_M: f64 = 60.0;
const DEFAULT_CLIMB_RATE_MPS: f64 = 2.0;
const DEFAULT_HEARTBEAT_MAX_AGE_S: f64 = 3.0;
const DEFAULT_GCS_SILENCE_S: f64 = 30.0;
/// State samples averaged to decide touchdown: 1 s at the paper's 10 Hz sampling.
const LANDING_WINDOW: usize = 10;
/// Samples (2 s at 10 Hz) whose mean height says whether the UAV is at its cruise altitude: a
/// noisy GPS fix alone (σ = 3 m) is almost never within the 1 m tolerance, and the GCS waits for
/// every UAV to be at altitude before it starts the mission.
const ALTITUDE_WINDOW: usize = 20;
/// Landing aims a little below ground so the plant's ground clamp ends the descent briskly.
const TOUCHDOWN_TARGET_Z: f64 = -0.5;
/// Downward speed commanded once landed (m/s): see `command`.
const LANDED_PRESS_MPS: f64 = 0.5;
/// Below this height a landing UAV no longer teaches the velocity loop about the wind (m).
const LAND_WIND_FLOOR_M: f64 = 2.0;

/// What the guidance and avoidance want flown.
enum Wanted {
    /// A velocity over the ground: the velocity loop cancels the wind.
    Ground(DVec3),
    /// A command as it is (on the ground, in failsafe).
    Air(DVec3),
}

/// Why a payload could not be built.
#[derive(Debug, thiserror::Error)]
pub enum PayloadError {
    /// The heartbeat fusion rejected its configuration.
    #[error("heartbeat fusion: {0}")]
    Fusion(#[from] mesh::ConfigError),
}

/// One UAV's payload software, sans IO (see the crate docs).
pub struct Payload {
    config: PayloadConfig,
    mode: UavMode,
    /// Where Hold and Failsafe go back to.
    resume_mode: UavMode,
    mission: Option<Mission>,
    default_avoid: avoid::Params,
    no_obstacles: avoid::Obstacles,
    /// The local avoidance methods; the mission's variant picks one.
    avoidance: crate::Methods,
    fusion: mesh::Fusion,
    state: Option<StateSample>,
    state_received_s: f64,
    hold_point: DVec3,
    land_point: DVec2,
    next_command_s: f64,
    next_heartbeat_s: f64,
    last_gcs_s: Option<f64>,
    gcs_silent: bool,
    last_command_seq: Option<u32>,
    duplicate_id_seen: bool,
    last_decision_mode: Option<avoid::DecisionMode>,
    /// The route layer: the waypoint the desired velocity points at, and stuck detection.
    navigator: Navigator,
    /// The route layer's word on the current command (Mission and Recover only).
    steer: Option<Steer>,
    /// Holding at its goal, whether it steps aside for a neighbour.
    make_way: MakeWay,
    /// Neighbours that fell silent in the air, kept clear of until they must have landed.
    lost: LostNeighbours,
    /// Wind estimate: chosen ground velocities become air-relative commands.
    velocity_loop: VelocityLoop,
    /// GPS fixes blended with the velocity: the position every loop flies by.
    position_filter: PositionFilter,
    /// Heights of the last samples while landing (see `settled_on_ground`).
    ground_window: VecDeque<f64>,
    /// Heights of the last [`ALTITUDE_WINDOW`] samples (see `at_altitude`).
    altitude_window: VecDeque<f64>,
    counters: PayloadCounters,
    transmits: VecDeque<Transmit>,
    events: VecDeque<Event>,
}

impl Payload {
    /// A payload on the ground with no mission yet.
    pub fn new(config: PayloadConfig) -> Result<Self, PayloadError> {
        let fusion = mesh::Fusion::new(
            config.id,
            mesh::FusionConfig {
                max_age_s: DEFAULT_HEARTBEAT_MAX_AGE_S,
                interval_s: 1.0 / DEFAULT_RATES.heartbeat_hz,
            },
        )?;
        // Spread the heartbeats of a swarm over the interval instead of all at t = k s.
        let phase = f64::from(config.id % 10) / 10.0 / DEFAULT_RATES.heartbeat_hz;
        Ok(Self {
            config,
            mode: UavMode::Ground,
            resume_mode: UavMode::Ground,
            mission: None,
            default_avoid: avoid::Params::default(),
            no_obstacles: avoid::Obstacles::empty(),
            avoidance: crate::Methods::default(),
            fusion,
            state: None,
            state_received_s: 0.0,
            hold_point: DVec3::ZERO,
            land_point: DVec2::ZERO,
            next_command_s: 0.0,
            next_heartbeat_s: phase,
            last_gcs_s: None,
            gcs_silent: false,
            last_command_seq: None,
            duplicate_id_seen: false,
            last_decision_mode: None,
            navigator: Navigator::default(),
            steer: None,
            make_way: MakeWay::default(),
            lost: LostNeighbours::default(),
            velocity_loop: VelocityLoop::default(),
            position_filter: PositionFilter::default(),
            ground_window: VecDeque::with_capacity(LANDING_WINDOW),
            altitude_window: VecDeque::with_capacity(ALTITUDE_WINDOW),
            counters: PayloadCounters::default(),
            transmits: VecDeque::new(),
            events: VecDeque::new(),
        })
    }

    /// This UAV's id.
    pub fn id(&self) -> u32 {
        self.config.id
    }

    /// The flight mode now.
    pub fn mode(&self) -> UavMode {
        self.mode
    }

    /// The mission in force, if the GCS sent one.
    pub fn mission(&self) -> Option<&Mission> {
        self.mission.as_ref()
    }

    /// The heartbeat fusion (neighbour table).
    pub fn fusion(&self) -> &mesh::Fusion {
        &self.fusion
    }

    /// The driver's datagram rejections, reported in the status.
    pub fn set_rejections(&mut self, rejected: RejectCounters) {
        self.counters.rejected = rejected;
    }

    /// Counters of what this payload sent and received.
    pub fn counters(&self) -> &PayloadCounters {
        &self.counters
    }

    /// A state sample from the plant (sim time `now_s`, normally `sample.t_s`).
    pub fn handle_state(&mut self, now_s: f64, sample: StateSample) {
        self.counters.states_received += 1;
        let sample = self.position_filter.filter(sample);
        if self.state.is_none() {
            self.hold_point = DVec3::from(sample.position);
            self.land_point = self.hold_point.truncate();
        }
        self.state = Some(sample);
        self.state_received_s = now_s;
        if self.altitude_window.len() == ALTITUDE_WINDOW {
            self.altitude_window.pop_front();
        }
        self.altitude_window.push_back(sample.position[2]);
        let max_wind = self.avoid_params().max_speed_mps;
        let in_wind = self.wind_acts();
        self.velocity_loop
            .observe(sample.t_s, DVec3::from(sample.velocity), in_wind, max_wind);
        if self.mode == UavMode::Failsafe {
            let back = self.resume_mode;
            self.set_mode(now_s, back);
        }
        self.progress(now_s);
        // Samples keep coming while the GCS is silent: the driver's timeouts alone would see
        // the silence only by chance.
        self.check_gcs(now_s);
        self.tick(now_s);
    }

    /// An authenticated heartbeat datagram from `sender`.
    pub fn handle_heartbeat(&mut self, now_s: f64, sender: u32, heartbeat: &Heartbeat) {
        self.counters.heartbeats_received += 1;
        let report = self.fusion.receive(now_s, sender, &heartbeat.entries);
        if report.conflict.is_some() {
            self.counters.duplicate_id_events += 1;
            self.duplicate_id_seen = true;
            self.events
                .push_back(Event::DuplicateId { t_s: now_s, sender });
        }
        self.tick(now_s);
    }

    /// An authenticated command from the GCS.
    pub fn handle_gcs(&mut self, now_s: f64, command: &GcsCommand) {
        let addressed = match &command.target {
            Target::All => true,
            Target::Ids(ids) => ids.contains(&self.config.id),
        };
        if !addressed {
            return;
        }
        self.last_gcs_s = Some(now_s);
        self.gcs_silent = false;
        if matches!(command.command, Command::KeepAlive) {
            return;
        }
        self.counters.commands_received += 1;
        // The GCS repeats a command until it sees it took effect: a repeat of an applied
        // command is a no-op; one that could not be applied (e.g. in failsafe) is tried again.
        if self.last_command_seq == Some(command.command_seq) {
            return;
        }
        if self.apply(now_s, command) {
            self.last_command_seq = Some(command.command_seq);
        }
        self.tick(now_s);
    }

    /// Time passed with no input (the driver calls this at [`Payload::poll_timeout`]).
    pub fn handle_timeout(&mut self, now_s: f64) {
        self.check_plant(now_s);
        self.check_gcs(now_s);
        self.tick(now_s);
    }

    /// The sim time at which [`Payload::handle_timeout`] must be called at the latest.
    pub fn poll_timeout(&self) -> f64 {
        let next = self.next_command_s.min(self.next_heartbeat_s);
        // The plant-stale deadline matters only while it can still fire: once the failsafe is
        // taken (or before the first sample) waiting for it would wake the driver at once, for
        // ever.
        if self.plant_loss_matters() {
            next.min(self.state_received_s + self.config.plant_stale_s)
        } else {
            next
        }
    }

    /// The next datagram to send.
    pub fn poll_transmit(&mut self) -> Option<Transmit> {
        self.transmits.pop_front()
    }

    /// The next event.
    pub fn poll_event(&mut self) -> Option<Event> {
        self.events.pop_front()
    }

    fn rates(&self) -> Rates {
        self.mission.as_ref().map_or(DEFAULT_RATES, Mission::rates)
    }

    fn cruise_altitude(&self) -> f64 {
        self.mission
            .as_ref()
            .map_or(DEFAULT_CRUISE_ALTITUDE_M, |m| m.params.cruise_altitude_m)
    }

    fn climb_rate(&self) -> f64 {
        self.mission
            .as_ref()
            .map_or(DEFAULT_CLIMB_RATE_MPS, |m| m.params.climb_rate_mps)
    }

    fn avoid_params(&self) -> &avoid::Params {
        self.mission
            .as_ref()
            .map_or(&self.default_avoid, |m| &m.avoid)
    }

    fn position(&self) -> DVec3 {
        self.state
            .as_ref()
            .map_or(DVec3::ZERO, |s| DVec3::from(s.position))
    }

    fn airborne(&self) -> bool {
        self.position().z > self.config.ground_height_m
    }

    /// Whether the wind moves the UAV now, as far as the velocity loop should learn from it:
    /// in flight, but not in the last metres of a landing, where the ground holds it.
    fn wind_acts(&self) -> bool {
        match self.mode {
            UavMode::Launch | UavMode::Mission | UavMode::Recover | UavMode::Hold => true,
            UavMode::Land => self.position().z > LAND_WIND_FLOOR_M,
            UavMode::Ground | UavMode::Landed | UavMode::Failsafe => false,
        }
    }

    /// At the cruise altitude on the mean height of the last samples (all there are, up to
    /// [`ALTITUDE_WINDOW`]): with an exact plant the same as the latest sample within the
    /// tolerance once the climb has ended.
    fn at_altitude(&self) -> bool {
        let n = self.altitude_window.len();
        if n == 0 {
            return false;
        }
        let mean = self.altitude_window.iter().sum::<f64>() / n as f64;
        (mean - self.cruise_altitude()).abs() <= self.config.altitude_tolerance_m
            && (self.position().z - self.cruise_altitude()).abs()
                <= self.config.altitude_tolerance_m + 3.0 * self.noise_allowance_m()
    }

    /// How far a single fix may be off while the mean is at altitude: the spread of the window.
    fn noise_allowance_m(&self) -> f64 {
        let n = self.altitude_window.len() as f64;
        let mean = self.altitude_window.iter().sum::<f64>() / n.max(1.0);
        let var = self
            .altitude_window
            .iter()
            .map(|z| (z - mean).powi(2))
            .sum::<f64>()
            / n.max(1.0);
        var.sqrt()
    }

    /// Landed once the mean height of the last [`LANDING_WINDOW`] samples is on the ground: a
    /// single low sample of a noisy GPS must not end the descent in mid-air.
    fn settled_on_ground(&mut self, z: f64) -> bool {
        self.ground_window.push_back(z);
        if self.ground_window.len() > LANDING_WINDOW {
            self.ground_window.pop_front();
        }
        let mean = self.ground_window.iter().sum::<f64>() / self.ground_window.len() as f64;
        self.ground_window.len() == LANDING_WINDOW && mean <= self.config.ground_height_m
    }

    fn set_mode(&mut self, t_s: f64, to: UavMode) {
        if to == UavMode::Land {
            self.ground_window.clear();
        }
        if to != self.mode {
            self.events.push_back(Event::ModeChanged {
                t_s,
                from: self.mode,
                to,
            });
            self.mode = to;
        }
    }

    /// Enters Hold or Failsafe, remembering the mode to go back to.
    fn suspend(&mut self, t_s: f64, to: UavMode) {
        if !matches!(self.mode, UavMode::Hold | UavMode::Failsafe) {
            self.resume_mode = self.mode;
        }
        self.hold_point = self.position();
        self.set_mode(t_s, to);
    }

    /// Applies a GCS command; false when it was ignored in the current mode.
    fn apply(&mut self, now_s: f64, command: &GcsCommand) -> bool {
        use UavMode as M;
        let ignore = |this: &mut Self, reason| {
            this.events.push_back(Event::CommandIgnored {
                command_seq: command.command_seq,
                reason,
            });
            false
        };
        match &command.command {
            Command::Params(params) => {
                let mission_id = params.mission_id;
                if params.uav_id != self.config.id {
                    return ignore(self, "mission is for another UAV");
                }
                // A GCS that took over from one that died sends the mission again: keep the
                // one flying (and its route progress) rather than start it over.
                if self
                    .mission
                    .as_ref()
                    .is_some_and(|m| m.params.mission_id == mission_id && m.params == *params)
                {
                    return true;
                }
                let mission = match Mission::new(params.clone()) {
                    Ok(mission) => mission,
                    Err(e) => {
                        self.events.push_back(Event::MissionRejected {
                            mission_id,
                            reason: e.to_string(),
                        });
                        return false;
                    }
                };
                let fusion = mesh::FusionConfig {
                    max_age_s: mission.params.heartbeat_max_age_s,
                    interval_s: 1.0 / mission.params.heartbeat_hz,
                };
                if let Err(e) = self.fusion.set_config(fusion) {
                    self.events.push_back(Event::MissionRejected {
                        mission_id,
                        reason: format!("heartbeat fusion: {e}"),
                    });
                    return false;
                }
                self.land_point = mission.launch_point;
                self.mission = Some(mission);
                self.navigator.reset();
                self.make_way.reset();
                self.events.push_back(Event::MissionAccepted { mission_id });
                true
            }
            Command::Launch => match self.mode {
                M::Ground | M::Landed => {
                    self.hold_point = self.position();
                    self.set_mode(now_s, M::Launch);
                    true
                }
                M::Launch | M::Mission | M::Recover | M::Land | M::Hold | M::Failsafe => {
                    ignore(self, "launch: not on the ground")
                }
            },
            Command::StartMission => match (self.mode, self.mission.is_some()) {
                (_, false) => ignore(self, "start mission: no mission received"),
                (M::Launch | M::Hold | M::Mission, true) => {
                    self.set_mode(now_s, M::Mission);
                    true
                }
                (M::Ground | M::Recover | M::Land | M::Landed | M::Failsafe, true) => {
                    ignore(self, "start mission: not airborne")
                }
            },
            Command::Recover => match self.mode {
                M::Launch | M::Mission | M::Hold => {
                    self.set_mode(now_s, M::Recover);
                    true
                }
                M::Ground | M::Recover | M::Land | M::Landed | M::Failsafe => {
                    ignore(self, "recover: not flying")
                }
            },
            Command::Land if self.airborne() && self.mode != M::Failsafe => {
                self.land_point = self.position().truncate();
                self.set_mode(now_s, M::Land);
                true
            }
            Command::Land => ignore(self, "land: on the ground or in failsafe"),
            Command::Hold => match self.mode {
                M::Launch | M::Mission | M::Recover | M::Land => {
                    self.suspend(now_s, M::Hold);
                    true
                }
                M::Ground | M::Landed | M::Hold | M::Failsafe => ignore(self, "hold: not flying"),
            },
            Command::Resume => match self.mode {
                M::Hold => {
                    let back = self.resume_mode;
                    self.set_mode(now_s, back);
                    true
                }
                M::Ground
                | M::Launch
                | M::Mission
                | M::Recover
                | M::Land
                | M::Landed
                | M::Failsafe => ignore(self, "resume: not holding"),
            },
            // Handled in `handle_gcs`: it only says the GCS is alive.
            Command::KeepAlive => true,
        }
    }

    /// Mode transitions that follow from where the UAV is.
    fn progress(&mut self, now_s: f64) {
        let position = self.position();
        let radius = self.config.arrival_radius_m;
        let settled = self.mode == UavMode::Land && self.settled_on_ground(position.z);
        match self.mode {
            UavMode::Mission => {
                let Some(mission) = self.mission.as_mut() else {
                    return;
                };
                if mission.route.update(position.truncate(), radius) {
                    let done = mission.route.cycles_done();
                    self.events
                        .push_back(Event::PatrolCycle { t_s: now_s, done });
                }
            }
            UavMode::Recover => {
                let home = self.land_point;
                if position.truncate().distance(home) <= radius {
                    self.set_mode(now_s, UavMode::Land);
                }
            }
            UavMode::Land if settled => {
                self.set_mode(now_s, UavMode::Landed);
            }
            // Nothing moves these on by where the UAV is (Launch climbs in `tick`).
            UavMode::Land
            | UavMode::Ground
            | UavMode::Launch
            | UavMode::Landed
            | UavMode::Hold
            | UavMode::Failsafe => {}
        }
    }

    /// Whether a plant that fell silent calls for the failsafe: not once taken, and not after
    /// landing (a landed UAV whose flight controller is gone — the bench's plant stopped at the
    /// end of a run — has nothing to make safe, and stays Landed). Before launch it does: a UAV
    /// on the ground with a dead plant link must say so before the GCS launches it.
    fn plant_loss_matters(&self) -> bool {
        self.state.is_some() && !matches!(self.mode, UavMode::Failsafe | UavMode::Landed)
    }

    fn check_plant(&mut self, now_s: f64) {
        let stale = now_s - self.state_received_s > self.config.plant_stale_s;
        if stale && self.plant_loss_matters() {
            self.events.push_back(Event::PlantStale { t_s: now_s });
            self.suspend(now_s, UavMode::Failsafe);
        }
    }

    fn check_gcs(&mut self, now_s: f64) {
        let limit = self
            .mission
            .as_ref()
            .map_or(DEFAULT_GCS_SILENCE_S, |m| m.params.gcs_silence_s);
        let Some(last) = self.last_gcs_s else { return };
        if self.gcs_silent || now_s - last <= limit {
            return;
        }
        self.gcs_silent = true;
        self.events.push_back(Event::GcsSilent { t_s: now_s });
        let flying = matches!(self.mode, UavMode::Launch | UavMode::Mission);
        match self.config.gcs_silence {
            GcsSilencePolicy::Continue => {}
            GcsSilencePolicy::Hold if flying => self.suspend(now_s, UavMode::Hold),
            GcsSilencePolicy::Recover if flying => self.set_mode(now_s, UavMode::Recover),
            GcsSilencePolicy::Hold | GcsSilencePolicy::Recover => {}
        }
    }

    fn tick(&mut self, now_s: f64) {
        let rates = self.rates();
        if now_s >= self.next_command_s {
            self.next_command_s = next_deadline(self.next_command_s, now_s, rates.command_hz);
            let velocity = self.command(now_s);
            self.counters.commands_sent += 1;
            self.transmits
                .push_back(Transmit::VelocityCommand(VelocityCommand {
                    t_s: now_s,
                    velocity: velocity.to_array(),
                }));
        }
        if now_s >= self.next_heartbeat_s {
            self.next_heartbeat_s = next_deadline(self.next_heartbeat_s, now_s, rates.heartbeat_hz);
            self.heartbeat(now_s);
        }
    }

    /// The velocity command: guidance for the phase, the avoidance while airborne, then the
    /// velocity loop's wind correction.
    fn command(&mut self, now_s: f64) -> DVec3 {
        match self.wanted(now_s) {
            Wanted::Ground(v) => self.velocity_loop.command_for(v),
            Wanted::Air(v) => {
                self.velocity_loop.sent_raw(v);
                v
            }
        }
    }

    fn wanted(&mut self, now_s: f64) -> Wanted {
        let Some(state) = self.state.as_ref() else {
            return Wanted::Air(DVec3::ZERO);
        };
        let position = DVec3::from(state.position);
        let velocity = DVec3::from(state.velocity);
        let max_speed = self.avoid_params().max_speed_mps;
        self.lost
            .update(self.fusion.neighbours(now_s).map(|(e, _)| e));
        let (climb, cruise, gains) = (self.climb_rate(), self.cruise_altitude(), self.config.gains);
        self.steer = None;
        let desired = match self.mode {
            UavMode::Ground | UavMode::Failsafe => return Wanted::Air(DVec3::ZERO),
            // A noisy height can say "on the ground" a few centimetres early: pressing on
            // gently (the ground holds it) completes the touchdown instead of hovering there.
            UavMode::Landed => return Wanted::Air(DVec3::new(0.0, 0.0, -LANDED_PRESS_MPS)),
            UavMode::Launch => {
                let hold = self.hold_point.truncate();
                guidance::fly_to(position, hold, cruise, max_speed, climb, gains)
            }
            UavMode::Mission => {
                let target = self.mission_target(now_s, position.truncate());
                self.route_to(now_s, position, target)
                    .extend(guidance::vertical(position.z, cruise, climb, gains))
            }
            UavMode::Recover => {
                let home = self.land_point;
                self.route_to(now_s, position, home)
                    .extend(guidance::vertical(position.z, cruise, climb, gains))
            }
            UavMode::Hold => {
                let h = self.hold_point;
                guidance::fly_to(position, h.truncate(), h.z, max_speed, climb, gains)
            }
            UavMode::Land => {
                // Descend only over the pad: a UAV pushed off it by a dodge holds its height
                // and re-centres first, so it touches down within the arrival radius.
                let over_pad =
                    position.truncate().distance(self.land_point) <= self.config.arrival_radius_m;
                let altitude = if over_pad {
                    TOUCHDOWN_TARGET_Z
                } else {
                    position.z
                };
                guidance::fly_to(position, self.land_point, altitude, max_speed, climb, gains)
            }
        };
        if !self.airborne() {
            // Taking off, the wind acts as soon as the UAV rises; on the ground (a touchdown)
            // it does not, and a wind correction would slide the UAV along the ground.
            return match self.mode {
                UavMode::Launch => Wanted::Ground(desired),
                _ => Wanted::Air(desired),
            };
        }
        // Half the mission's safe distance each: the pair keeps `safe_distance_m` (r_A + r_B).
        let radius_m = self.avoid_params().safe_distance_m / 2.0;
        let own = avoid::Agent {
            id: self.config.id,
            position,
            // The acceleration limit applies to the command: centred on the ground velocity
            // the last command asked for, not on the measurement (see `velocity_loop`).
            velocity: self.velocity_loop.intended_ground(velocity.z),
            priority: self.priority(),
            radius_m,
        };
        let hazards = self.lost_hazards(now_s, radius_m);
        let neighbours: Vec<avoid::Neighbour> = self
            .fusion
            .neighbours(now_s)
            // A UAV on the ground (waiting for launch, or landed on its pad) is no conflict,
            // as for the judge: counting it kept a UAV landing beside a landed one from its
            // own pad for good.
            .filter(|(e, _)| !matches!(e.mode, UavMode::Ground | UavMode::Landed))
            .map(|(e, age_s)| avoid::Neighbour {
                id: e.id,
                position: DVec3::from(e.position),
                velocity: DVec3::from(e.velocity),
                priority: e.priority,
                age_s,
                radius_m,
            })
            .chain(hazards)
            .collect();
        let (obstacles, shapes) = self
            .mission
            .as_ref()
            .map_or((&self.no_obstacles, &[][..]), |m| {
                (&m.obstacles, &m.shapes[..])
            });
        // `avoid_params()` inline: borrowing only these fields leaves `self.avoidance` free.
        let params = self
            .mission
            .as_ref()
            .map_or(&self.default_avoid, |m| &m.avoid);
        let decision =
            self.avoidance
                .for_params(params)
                .decide(params, &own, desired, &neighbours, obstacles);
        let chosen = decision.chosen;
        self.last_decision_mode = Some(decision.mode);
        let inputs = avoid::DecisionInputs {
            params: self.avoid_params().clone(),
            own,
            desired,
            neighbours,
            obstacles: shapes.to_vec(),
        };
        let record = avoid::DecisionRecord {
            decision,
            inputs: Some(inputs),
            route: self.steer.map(|s| avoid::RouteState {
                waypoint: s.waypoint.to_array(),
                remaining_m: s.remaining_m,
                stalled_s: s.stalled_s,
                stuck: s.stuck,
                // Making way is a Mission behaviour; its state outlives the mode.
                making_way_for: self
                    .make_way
                    .for_id()
                    .filter(|_| self.mode == UavMode::Mission),
            }),
        };
        self.events.push_back(Event::Decision {
            t_s: now_s,
            record: Box::new(record),
        });
        Wanted::Ground(chosen)
    }

    /// The neighbours lost in the air and those whose heartbeat is overdue (see `lost`), where
    /// the failsafe would have stopped them, as the avoidance sees them: UAVs that cannot
    /// manoeuvre (the own UAV takes all of the avoidance), their radius widened by how far from
    /// the prediction they may have stopped.
    fn lost_hazards(&mut self, now_s: f64, radius_m: f64) -> Vec<avoid::Neighbour> {
        // The failsafe's braking is the flight controller's, whatever the mission's own limit.
        let fleet = FleetModel::new(
            1.0 / self.rates().heartbeat_hz,
            proto::uav_to_plant::OFFBOARD_LOSS.brake_mps2,
            self.config.ground_height_m,
        );
        self.lost
            .hazards(now_s, &fleet)
            .into_iter()
            .map(|h| avoid::Neighbour {
                id: h.id,
                position: h.position,
                velocity: h.velocity,
                priority: u8::MAX,
                age_s: 0.0,
                radius_m: radius_m + h.spread_m,
            })
            .collect()
    }

    /// Where the mission wants the UAV: its route's waypoint, or, holding at the goal of a
    /// finished `goto`, where it makes way for a neighbour (see `make_way`).
    fn mission_target(&mut self, now_s: f64, here: DVec2) -> DVec2 {
        let Some(mission) = self.mission.as_ref() else {
            return self.hold_point.truncate();
        };
        let goal = mission.route.target();
        if !mission.route.arrived() {
            self.make_way.reset();
            return goal;
        }
        let safe_m = mission.avoid.safe_distance_m;
        let neighbours = self.fusion.neighbours(now_s).map(|(e, _)| e);
        let y = self.make_way.hold(now_s, here, goal, safe_m, neighbours);
        if let Some(for_id) = y.started_for {
            self.events.push_back(Event::MakingWay {
                t_s: now_s,
                for_id,
                hold: y.hold.to_array(),
            });
        }
        y.hold
    }

    /// The route layer's horizontal desired velocity towards `goal`: at the waypoint of the
    /// planned route, full speed until near the goal. Reports new routes and being stuck.
    fn route_to(&mut self, now_s: f64, position: DVec3, goal: DVec2) -> DVec2 {
        let max_speed = self.avoid_params().max_speed_mps;
        let gains = self.config.gains;
        let here = position.truncate();
        let Some(mission) = self.mission.as_mut() else {
            return guidance::towards(here, goal, max_speed, gains);
        };
        let (steer, planned) = self.navigator.steer(
            now_s,
            here,
            goal,
            self.config.arrival_radius_m,
            &mut mission.roadmap,
        );
        if let Some(p) = planned {
            if let Replan::Stuck { stalled_s, times } = p.why {
                self.events.push_back(Event::Stuck {
                    t_s: now_s,
                    at: here.to_array(),
                    goal: goal.to_array(),
                    stalled_s,
                    times,
                });
            }
            self.events.push_back(Event::Route {
                t_s: now_s,
                why: p.why,
                kind: p.path.kind,
                waypoints: p.path.waypoints.iter().map(|w| w.to_array()).collect(),
            });
        }
        self.steer = Some(steer);
        guidance::along(here, steer.waypoint, steer.remaining_m, max_speed, gains)
    }

    fn priority(&self) -> u8 {
        self.mission
            .as_ref()
            .map_or(self.config.priority, |m| m.params.priority)
    }

    fn status_bits(&self) -> u32 {
        let mut bits = 0;
        if self.mode == UavMode::Failsafe {
            bits |= status::PLANT_STALE;
        }
        if self.duplicate_id_seen {
            bits |= status::DUPLICATE_ID;
        }
        if self.gcs_silent {
            bits |= status::GCS_SILENT;
        }
        let arrived = self.mission.as_ref().is_some_and(|m| m.route.arrived());
        if self.mode == UavMode::Mission && arrived {
            bits |= status::ARRIVED;
        }
        if self.mode == UavMode::Mission && !arrived && self.steer.is_some_and(|s| s.stuck) {
            bits |= status::STUCK;
        }
        match self.last_decision_mode {
            Some(avoid::DecisionMode::NoAdmissibleVelocity) => {
                bits |= status::NO_ADMISSIBLE_VELOCITY
            }
            Some(avoid::DecisionMode::Separating) => bits |= status::SEPARATING,
            _ => {}
        }
        bits
    }

    fn heartbeat(&mut self, now_s: f64) {
        let Some(state) = self.state else {
            return; // nothing to say about ourselves before the first state sample
        };
        let (target_id, cost) = match &self.mission {
            Some(m) => {
                let target = m.route.target();
                let distance = DVec3::from(state.position).truncate().distance(target);
                (m.route.index() as u32 + 1, distance as f32)
            }
            None => (0, 0.0),
        };
        self.fusion.update_own(Entry {
            id: self.config.id,
            valency: 0,
            total_known: 0,
            position: state.position,
            velocity: state.velocity,
            gps_time_s: state.t_s,
            mode: self.mode,
            replacement_id: 0,
            target_id,
            want_target_id: target_id,
            cost,
            status: self.status_bits(),
            priority: self.priority(),
        });
        self.fusion.end_interval(now_s);
        let entries = self.fusion.heartbeat(self.config.heartbeat_max_entries);
        self.counters.heartbeats_sent += 1;
        self.transmits
            .push_back(Transmit::Heartbeat(Heartbeat { entries }));
        self.transmits.push_back(Transmit::Status(self.status()));
    }

    /// The status report for the GCS.
    pub fn status(&self) -> UavStatus {
        let (mission_id, cycles) = self
            .mission
            .as_ref()
            .map_or((0, 0), |m| (m.params.mission_id, m.route.cycles_done()));
        UavStatus {
            mode: self.mode,
            mission_id,
            last_command_seq: self.last_command_seq.unwrap_or(0),
            patrol_cycles_done: cycles,
            at_altitude: self.at_altitude(),
            counters: self.counters,
        }
    }
}

/// The next deadline of a periodic loop: one period on, or one period from now if it fell behind.
fn next_deadline(previous: f64, now_s: f64, hz: f64) -> f64 {
    let period = 1.0 / hz;
    let next = previous + period;
    if next <= now_s { now_s + period } else { next }
}
