//! Why a UAV came closer to an obstacle than the required clearance: what its avoidance knew of
//! the obstacle, whether it chose a velocity that broke the obstacle's constraint, and how far
//! its true motion was from its commands (wind, a lagging plant). Pure: from the timeline.

use std::collections::BTreeMap;
use std::fmt::Write;

use avoid::{Constraint, Decision, DecisionMode, Source};
use serde::Serialize;

use super::evidence::{self, Evidence, fallback_name};
use super::print::{cause_text, counts};
use super::timeline::Timeline;

/// One obstacle violation of the judge, with its causes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObstacleViolation {
    /// The judge's interval: UAV, obstacle, times, least clearance.
    #[serde(flatten)]
    pub encounter: judge::ObstacleEncounter,
    /// Still too close when the recording ends.
    pub open_at_end: bool,
    /// What the recording shows; `unexplained` if nothing.
    pub causes: Vec<ObstacleCause>,
}

/// One cause of an obstacle violation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObstacleCause {
    /// One sentence for a person, with the numbers.
    pub text: String,
    /// The evidence, by kind of cause.
    #[serde(flatten)]
    pub evidence: ObstacleEvidence,
}

/// The evidence for one kind of cause of an obstacle violation.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "cause")]
pub enum ObstacleEvidence {
    /// None of the UAV's decisions in the window had a constraint from the obstacle.
    NotConsidered {
        /// Decisions looked at.
        decisions: usize,
        /// First decision looked at (s).
        from_s: f64,
        /// Last one (s).
        to_s: f64,
        /// The most obstacles any of them had in range.
        max_obstacles_in_range: u32,
        /// The UAV's true clearance from the obstacle at `from_s` (m).
        clearance_m: Option<f64>,
        /// The scenario's `obstacle_range_m`.
        obstacle_range_m: f64,
    },
    /// The first decision constrained by the obstacle came when the UAV was already closer
    /// than the required clearance plus its braking distance.
    SeenLate {
        /// That decision (s).
        first_s: f64,
        /// The UAV's true clearance then (m).
        clearance_m: f64,
        /// The required clearance plus the braking distance from full speed, `V_M²/2a` (m).
        needed_m: f64,
        /// The scenario's `obstacle_range_m`.
        obstacle_range_m: f64,
        /// The scenario's `obstacle_tau_s`.
        obstacle_tau_s: f64,
    },
    /// The UAV found no admissible velocity and used a fallback.
    NoAdmissibleVelocity {
        /// Such decisions in the window.
        count: usize,
        /// Decisions in the window.
        of: usize,
        /// The first of them (s).
        since_s: f64,
        /// Fallbacks used, by kind.
        fallbacks: BTreeMap<String, u64>,
    },
    /// Decisions chose a velocity that broke the obstacle's constraint (a fallback).
    ConstraintBroken {
        /// Decisions with a constraint from the obstacle.
        constrained: usize,
        /// Of which the chosen velocity broke it.
        broken: usize,
        /// The first of those (s).
        first_s: f64,
        /// Their decision modes and fallbacks, by name.
        fallbacks: BTreeMap<String, u64>,
    },
    /// The UAV's true ground velocity was far from what it commanded.
    OffCommand {
        /// Window start (s).
        from_s: f64,
        /// Window end (s).
        to_s: f64,
        /// Mean over the window of the true velocity at each next decision minus the command,
        /// horizontal (m/s).
        mean_offset_mps: [f64; 2],
        /// Largest such difference (m/s).
        max_offset_mps: f64,
        /// The scenario's `[plant]` settings that move a UAV off its command.
        plant: String,
    },
    /// No decision of the UAV was recorded in the window: its payload was silent or dead, or
    /// the recording has no decisions.
    NoDecisions {
        /// Window start (s).
        from_s: f64,
        /// Window end (s).
        to_s: f64,
    },
    /// Nothing recorded explains it.
    Unexplained,
}

/// A mean offset of the motion from the commands below this (m/s) is the plant following
/// them: its lag and the position filter leave some difference in any run.
const OFF_COMMAND_MPS: f64 = 0.5;

/// Diagnoses every obstacle violation of the `judgement` from the `timeline`.
pub fn diagnose(
    timeline: &Timeline,
    scenario: &scenario::Scenario,
    judgement: &judge::Judgement,
    window_s: f64,
    end_s: f64,
) -> Vec<ObstacleViolation> {
    judgement
        .obstacle_violations
        .iter()
        .map(|e| {
            let w = Window {
                timeline,
                scenario,
                required_m: judgement.required_obstacle_clearance_m,
                encounter: e,
                decisions: timeline.decisions_in(e.uav, e.t_start_s - window_s, e.t_end_s),
            };
            let mut found: Vec<ObstacleEvidence> = [
                w.not_considered(),
                w.seen_late(),
                w.no_admissible(),
                w.constraint_broken(),
                w.off_command(),
            ]
            .into_iter()
            .flatten()
            .collect();
            if w.decisions.is_empty() {
                found.push(ObstacleEvidence::NoDecisions {
                    from_s: e.t_start_s - window_s,
                    to_s: e.t_end_s,
                });
            } else if found.is_empty() {
                found.push(ObstacleEvidence::Unexplained);
            }
            ObstacleViolation {
                encounter: e.clone(),
                open_at_end: e.t_end_s >= end_s - 0.5,
                causes: found
                    .into_iter()
                    .map(|evidence| ObstacleCause {
                        text: text(e.uav, e.obstacle, &evidence),
                        evidence,
                    })
                    .collect(),
            }
        })
        .collect()
}

/// One obstacle violation and the UAV's decisions from a window before it to its end.
struct Window<'a> {
    timeline: &'a Timeline,
    scenario: &'a scenario::Scenario,
    /// The clearance the judge requires (m).
    required_m: f64,
    encounter: &'a judge::ObstacleEncounter,
    decisions: &'a [(f64, Decision)],
}

impl Window<'_> {
    /// The decision's constraints from this obstacle.
    fn its_constraints<'d>(&self, d: &'d Decision) -> impl Iterator<Item = &'d Constraint> {
        let obstacle = self.encounter.obstacle;
        d.constraints.iter().filter(
            move |c| matches!(c.source, Source::Obstacle { index, .. } if index as usize == obstacle),
        )
    }

    /// The decision had a constraint from this obstacle.
    fn constrained(&self, d: &Decision) -> bool {
        self.its_constraints(d).next().is_some()
    }

    /// The UAV's true clearance from the obstacle at `t_s`.
    fn clearance_at(&self, t_s: f64) -> Option<f64> {
        let s = self.timeline.state_at(self.encounter.uav, t_s)?;
        let o = self.scenario.obstacles.get(self.encounter.obstacle)?;
        Some(judge::signed_distance(o, [s.position[0], s.position[1]]))
    }

    fn not_considered(&self) -> Option<ObstacleEvidence> {
        let ds = self.decisions;
        let (first, last) = (ds.first()?, ds.last()?);
        let seen = ds.iter().any(|(_, d)| self.constrained(d));
        (!seen).then(|| ObstacleEvidence::NotConsidered {
            decisions: ds.len(),
            from_s: first.0,
            to_s: last.0,
            max_obstacles_in_range: ds
                .iter()
                .map(|(_, d)| d.obstacles_in_range)
                .max()
                .unwrap_or(0),
            clearance_m: self.clearance_at(first.0),
            obstacle_range_m: self.scenario.params.obstacle_range_m,
        })
    }

    fn seen_late(&self) -> Option<ObstacleEvidence> {
        let k = self
            .decisions
            .iter()
            .position(|(_, d)| self.constrained(d))?;
        // Constrained from the window's start: not late, as far as the window tells.
        if k == 0 {
            return None;
        }
        let first_s = self.decisions[k].0;
        let p = &self.scenario.params;
        let needed_m =
            self.required_m + p.max_speed_mps * p.max_speed_mps / (2.0 * p.max_accel_mps2);
        let clearance_m = self.clearance_at(first_s)?;
        (clearance_m < needed_m).then_some(ObstacleEvidence::SeenLate {
            first_s,
            clearance_m,
            needed_m,
            obstacle_range_m: p.obstacle_range_m,
            obstacle_tau_s: p.obstacle_tau_s,
        })
    }

    fn no_admissible(&self) -> Option<ObstacleEvidence> {
        let e = self.encounter;
        let (from_s, to_s) = (self.decisions.first()?.0, e.t_end_s);
        match evidence::no_admissible_between(self.timeline, e.uav, from_s, to_s)? {
            Evidence::NoAdmissibleVelocity {
                count,
                of,
                since_s,
                fallbacks,
            } => Some(ObstacleEvidence::NoAdmissibleVelocity {
                count,
                of,
                since_s,
                fallbacks,
            }),
            _ => None,
        }
    }

    fn constraint_broken(&self) -> Option<ObstacleEvidence> {
        let mut constrained = 0;
        let mut broken = 0;
        let mut first_s = None;
        let mut fallbacks: BTreeMap<String, u64> = BTreeMap::new();
        for (ts, d) in self.decisions {
            let (mut any, mut violated) = (false, false);
            for c in self.its_constraints(d) {
                any = true;
                violated |= c.violated;
            }
            constrained += usize::from(any);
            if violated {
                broken += 1;
                first_s.get_or_insert(*ts);
                let name = match (&d.mode, &d.fallback) {
                    (_, Some(f)) => fallback_name(f),
                    (DecisionMode::NoAdmissibleVelocity, None) => {
                        "no admissible velocity, no fallback"
                    }
                    _ => "no fallback",
                };
                *fallbacks.entry(name.into()).or_default() += 1;
            }
        }
        first_s.map(|first_s| ObstacleEvidence::ConstraintBroken {
            constrained,
            broken,
            first_s,
            fallbacks,
        })
    }

    /// Each command against the motion it was given for: the true velocity at the next
    /// decision (the sample at its own instant precedes it). A manoeuvre's transient averages
    /// out over the window; wind, gusts or a plant that cannot follow do not.
    fn off_command(&self) -> Option<ObstacleEvidence> {
        let ds = self.decisions;
        let (mut sum, mut n, mut max) = ([0.0, 0.0], 0.0, 0.0_f64);
        for pair in ds.windows(2) {
            let ((_, d), (next_s, _)) = (&pair[0], &pair[1]);
            let Some(s) = self.timeline.state_at(self.encounter.uav, *next_s) else {
                continue;
            };
            let off = [s.velocity[0] - d.chosen.x, s.velocity[1] - d.chosen.y];
            sum = [sum[0] + off[0], sum[1] + off[1]];
            n += 1.0;
            max = max.max(off[0].hypot(off[1]));
        }
        let mean = [sum[0] / n, sum[1] / n];
        (n > 0.0 && mean[0].hypot(mean[1]) > OFF_COMMAND_MPS).then(|| {
            ObstacleEvidence::OffCommand {
                from_s: ds[0].0,
                to_s: ds[ds.len() - 1].0,
                mean_offset_mps: mean,
                max_offset_mps: max,
                plant: plant_settings(&self.scenario.plant),
            }
        })
    }
}

/// The `[plant]` settings that move a UAV off its command, quoted; "none" for the ideal plant.
fn plant_settings(p: &scenario::PlantOptions) -> String {
    let mut parts = Vec::new();
    let wind = p.wind_mps[0].hypot(p.wind_mps[1]);
    if wind > 0.0 {
        parts.push(format!(
            "wind_mps = [{:.2}, {:.2}, {:.2}] ({wind:.2} m/s)",
            p.wind_mps[0], p.wind_mps[1], p.wind_mps[2]
        ));
    }
    if p.gust_mps > 0.0 {
        parts.push(format!("gust_mps = {:.2}", p.gust_mps));
    }
    if let Some(lag) = p.lag_s {
        parts.push(format!("lag_s = {lag:.2}"));
    }
    if let Some(a) = p.accel_limit_mps2 {
        parts.push(format!("accel_limit_mps2 = {a:.2}"));
    }
    if p.gps_noise_m > 0.0 {
        parts.push(format!("gps_noise_m = {:.2}", p.gps_noise_m));
    }
    if parts.is_empty() {
        "none (ideal plant)".into()
    } else {
        parts.join(", ")
    }
}

fn text(uav: u32, obstacle: usize, e: &ObstacleEvidence) -> String {
    match e {
        ObstacleEvidence::NotConsidered {
            decisions,
            from_s,
            to_s,
            max_obstacles_in_range,
            clearance_m,
            obstacle_range_m,
        } => {
            let mut s = format!(
                "not considered: none of {uav}'s {decisions} decisions in {from_s:.1}–{to_s:.1} s had a \
                 constraint from obstacle {obstacle} (at most {max_obstacles_in_range} obstacles in range)"
            );
            if let Some(c) = clearance_m {
                let _ = write!(
                    s,
                    "; it was {c:.1} m from it at {from_s:.1} s (obstacle_range_m = {obstacle_range_m:.0})"
                );
            }
            s
        }
        ObstacleEvidence::SeenLate {
            first_s,
            clearance_m,
            needed_m,
            obstacle_range_m,
            obstacle_tau_s,
        } => format!(
            "seen late: {uav}'s first decision constrained by obstacle {obstacle} came at {first_s:.1} s, \
             {clearance_m:.1} m from it, when keeping clear needed {needed_m:.1} m (the clearance plus \
             braking from full speed); obstacle_range_m = {obstacle_range_m:.0}, obstacle_tau_s = \
             {obstacle_tau_s:.1}"
        ),
        ObstacleEvidence::NoAdmissibleVelocity {
            count,
            of,
            since_s,
            fallbacks,
        } => cause_text(
            uav,
            uav,
            &Evidence::NoAdmissibleVelocity {
                count: *count,
                of: *of,
                since_s: *since_s,
                fallbacks: fallbacks.clone(),
            },
        ),
        ObstacleEvidence::ConstraintBroken {
            constrained,
            broken,
            first_s,
            fallbacks,
        } => format!(
            "constraint broken: {broken} of {uav}'s {constrained} decisions constrained by obstacle \
             {obstacle} chose a velocity inside its cone, from {first_s:.1} s ({})",
            counts(fallbacks)
        ),
        ObstacleEvidence::OffCommand {
            from_s,
            to_s,
            mean_offset_mps,
            max_offset_mps,
            plant,
        } => format!(
            "off its commands: in {from_s:.1}–{to_s:.1} s {uav} flew on average ({:.2}, {:.2}) m/s \
             off the velocity it commanded, up to {max_offset_mps:.2} m/s; [plant]: {plant}",
            mean_offset_mps[0], mean_offset_mps[1]
        ),
        ObstacleEvidence::NoDecisions { from_s, to_s } => format!(
            "no decisions: none of {uav}'s decisions in {from_s:.1}–{to_s:.1} s is in the recording \
             (its payload silent or dead, or a recording without decisions)"
        ),
        ObstacleEvidence::Unexplained => format!(
            "nothing in the recording explains it: {uav} had obstacle {obstacle} among its \
             constraints, never chose a velocity inside its cone and flew as it commanded"
        ),
    }
}
