//! Did each UAV finish its mission, and if not, why: lost, in failsafe, stalled somewhere,
//! landed off its pad, or still flying when the run ended.

use proto::uav_to_gcs::UavStatus;
use proto::uav_to_uav::UavMode;
use serde::{Deserialize, Serialize};

use crate::config::{JudgeConfig, UavPlan};

/// A UAV this many times farther from its launch point than its route reaches (plus
/// [`FLOWN_AWAY_SLACK_M`]) has flown away (a runaway, e.g. in wind).
pub const FLOWN_AWAY_FACTOR: f64 = 2.0;
/// See [`FLOWN_AWAY_FACTOR`] (m).
pub const FLOWN_AWAY_SLACK_M: f64 = 100.0;

/// The outcome of one UAV.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct UavVerdict {
    /// UAV id.
    pub id: u32,
    /// Flight mode at the end of the run (its last status), or "never heard".
    pub final_mode: String,
    /// Landed (mode Landed, on the ground) within the landing tolerance of its launch point.
    pub landed: bool,
    /// Mission cycles done (patrol cycles; 1 for a goto that arrived).
    pub cycles_done: u32,
    /// Finished its mission (landed at its launch point when the mission recovers; one cycle
    /// otherwise).
    pub completed: bool,
    /// When it finished (sim s): landed, or its first mission cycle done.
    pub finished_at_s: Option<f64>,
    /// Horizontal distance flown, on ground truth (m).
    pub path_length_m: f64,
    /// Of that, what it flew until it finished (m): what two runs of one scenario compare.
    pub path_to_finish_m: Option<f64>,
    /// Horizontal distance of its final true position from its launch point (m).
    pub distance_from_launch_m: f64,
    /// Never heard, went silent for good, or its payload died.
    pub lost: bool,
    /// Why it did not finish (`None` when it did).
    pub reason: Option<String>,
    /// The reason's class, for counting: `never_heard`, `lost`, `failsafe`, `landed_in_the_air`,
    /// `landed_off_pad`, `flew_away`, `stalled`, `still_flying` or [`PAYLOAD_CRASHED`].
    pub reason_class: Option<String>,
}

/// The reason class of a UAV whose payload crashed as the scenario scripted: the one reason
/// for not finishing that does not fail the run.
pub const PAYLOAD_CRASHED: &str = "payload_crashed";

impl UavVerdict {
    /// Excuses a UAV whose payload crashed at `at_s` on purpose, if it did not finish.
    pub fn excuse_crash(&mut self, at_s: f64) {
        if self.completed {
            return;
        }
        self.reason = Some(format!(
            "its payload crashed at t = {at_s:.1} s, as the scenario scripted"
        ));
        self.reason_class = Some(PAYLOAD_CRASHED.to_string());
    }

    /// True when it did not finish for a reason that fails the run.
    pub fn fails_the_run(&self) -> bool {
        !self.completed && self.reason_class.as_deref() != Some(PAYLOAD_CRASHED)
    }
}

/// One UAV followed through the run.
#[derive(Clone, Debug)]
pub struct UavProgress {
    plan: UavPlan,
    position: Option<[f64; 3]>,
    path_length_m: f64,
    /// Where it has hovered around since when: the stall detector's anchor.
    anchor: Option<([f64; 2], f64)>,
    last_status: Option<UavStatus>,
    failsafe_since: Option<f64>,
    finished_at_s: Option<f64>,
    path_to_finish_m: Option<f64>,
}

impl UavProgress {
    /// A UAV on its launch point.
    pub fn new(plan: UavPlan) -> Self {
        Self {
            plan,
            position: None,
            path_length_m: 0.0,
            anchor: None,
            last_status: None,
            failsafe_since: None,
            finished_at_s: None,
            path_to_finish_m: None,
        }
    }

    /// Its true position at `t_s`.
    pub fn truth(&mut self, t_s: f64, p: [f64; 3], config: &JudgeConfig) {
        if let Some(last) = self.position {
            self.path_length_m += (p[0] - last[0]).hypot(p[1] - last[1]);
        }
        self.position = Some(p);
        let here = [p[0], p[1]];
        let airborne = p[2] > config.ground_height_m;
        match self.anchor {
            Some((a, _))
                if airborne && (a[0] - here[0]).hypot(a[1] - here[1]) <= config.stall_radius_m => {}
            _ if airborne => self.anchor = Some((here, t_s)),
            _ => self.anchor = None,
        }
    }

    /// A status report at `t_s`.
    pub fn status(&mut self, t_s: f64, s: &UavStatus, config: &JudgeConfig) {
        match (s.mode == UavMode::Failsafe, self.failsafe_since) {
            (true, None) => self.failsafe_since = Some(t_s),
            (false, Some(_)) => self.failsafe_since = None,
            _ => {}
        }
        let done = if config.recovers {
            s.mode == UavMode::Landed
        } else {
            s.patrol_cycles_done >= 1
        };
        if done && self.finished_at_s.is_none() {
            self.finished_at_s = Some(t_s);
            self.path_to_finish_m = Some(self.path_length_m);
        }
        self.last_status = Some(*s);
    }

    /// The verdict at `end_s`; `silent_since` when the UAV went silent for good.
    pub fn verdict(
        &self,
        end_s: f64,
        silent_since: Option<f64>,
        config: &JudgeConfig,
    ) -> UavVerdict {
        let launch = self.plan.launch;
        let p = self.position.unwrap_or([launch[0], launch[1], 0.0]);
        let from_launch = (p[0] - launch[0]).hypot(p[1] - launch[1]);
        let mode = self.last_status.map(|s| s.mode);
        let on_ground = p[2] <= config.ground_height_m;
        let landed =
            mode == Some(UavMode::Landed) && on_ground && from_launch <= config.landing_tolerance_m;
        let cycles_done = self.last_status.map_or(0, |s| s.patrol_cycles_done);
        let completed = if config.recovers {
            landed
        } else {
            cycles_done >= 1
        };
        let lost = mode.is_none() || silent_since.is_some();
        let (reason_class, reason) = if completed {
            (None, None)
        } else {
            let (class, text) = self.why_not(end_s, mode, p, from_launch, silent_since, config);
            (Some(class.to_string()), Some(text))
        };
        UavVerdict {
            id: self.plan.id,
            final_mode: mode.map_or("never heard".into(), |m| format!("{m:?}")),
            landed,
            cycles_done,
            completed,
            finished_at_s: self.finished_at_s.filter(|_| completed),
            path_length_m: self.path_length_m,
            path_to_finish_m: self.path_to_finish_m.filter(|_| completed),
            distance_from_launch_m: from_launch,
            lost,
            reason,
            reason_class,
        }
    }

    /// Why a UAV did not finish: the reason's class and a sentence.
    fn why_not(
        &self,
        end_s: f64,
        mode: Option<UavMode>,
        p: [f64; 3],
        from_launch: f64,
        silent_since: Option<f64>,
        config: &JudgeConfig,
    ) -> (&'static str, String) {
        let mode_name = mode.map_or("no mode".into(), |m| format!("{m:?}"));
        if mode.is_none() {
            ("never_heard", "never heard from (no status)".to_string())
        } else if let Some(t) = silent_since {
            (
                "lost",
                format!("lost: nothing heard from it after t = {t:.1} s"),
            )
        } else if let Some(t) = self.failsafe_since {
            ("failsafe", format!("in failsafe since t = {t:.1} s"))
        } else if mode == Some(UavMode::Landed) && from_launch <= config.landing_tolerance_m {
            let text = format!(
                "said Landed, but was still {:.2} m above the ground at the end (on the ground: at most {:.2} m)",
                p[2], config.ground_height_m
            );
            ("landed_in_the_air", text)
        } else if mode == Some(UavMode::Landed) {
            let text = format!(
                "landed {from_launch:.1} m from its launch point (tolerance {:.1} m)",
                config.landing_tolerance_m
            );
            ("landed_off_pad", text)
        } else if from_launch > FLOWN_AWAY_FACTOR * self.plan.reach_m + FLOWN_AWAY_SLACK_M {
            let text = format!(
                "flew away: {from_launch:.0} m from its launch point in {mode_name}, its route reaches only {:.0} m",
                self.plan.reach_m
            );
            ("flew_away", text)
        } else if let Some((a, since)) = self.anchor
            && end_s - since >= config.stall_after_s
        {
            let text = format!(
                "stalled at ({:.0}, {:.0}) since t = {since:.1} s in {mode_name}",
                a[0], a[1]
            );
            ("stalled", text)
        } else {
            let text = format!(
                "still flying in {mode_name} at ({:.0}, {:.0}, {:.0}), {from_launch:.0} m from its launch point, when the run ended",
                p[0], p[1], p[2]
            );
            ("still_flying", text)
        }
    }
}
