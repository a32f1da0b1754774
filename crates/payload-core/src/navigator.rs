//! Following a planned route: which waypoint the desired velocity points at, when to plan
//! again, and what to do when stuck.

use glam::DVec2;

use crate::progress::{PROGRESS_STEP_M, Progress};
use crate::roadmap::{Path, PathKind, Roadmap, path_length};

/// How far a side-step goes when a UAV is stuck on a straight leg (m): about two safe
/// distances, enough to leave a neighbour's cone.
const SIDE_STEP_M: f64 = 30.0;
/// Angle of the side-step off the line to the goal (rad): forward and to one side.
const SIDE_STEP_ANGLE_RAD: f64 = std::f64::consts::FRAC_PI_3;
/// Least time between two plans for lost sight (sim s).
const LOST_SIGHT_REPLAN_S: f64 = 2.0;

/// Why a route was (re)planned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Replan {
    /// A new goal (a new waypoint of the mission, or the launch point to recover to).
    NewGoal,
    /// No waypoint of the route is in sight any more (the avoidance took the UAV round a
    /// corner): planned again from where it is.
    LostSight,
    /// No progress for `stalled_s`: planned again without the corner it was heading for (the
    /// other way round), or with a side-step off a straight leg.
    Stuck {
        /// Seconds without progress.
        stalled_s: f64,
        /// Times stuck on this goal so far.
        times: u32,
    },
}

/// The route layer's word on one command: where to head and how far it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steer {
    /// The waypoint the desired velocity points at.
    pub waypoint: DVec2,
    /// Route length left to the goal (m).
    pub remaining_m: f64,
    /// Seconds since the remaining length last shrank.
    pub stalled_s: f64,
    /// Stuck (no progress for [`crate::progress::STUCK_AFTER_S`]) and no progress since: the
    /// heartbeat says so, and arrived UAVs near it make way (see `make_way`).
    pub stuck: bool,
}

/// A new route, for the events.
#[derive(Clone, Debug, PartialEq)]
pub struct Planned {
    /// Why.
    pub why: Replan,
    /// The route.
    pub path: Path,
}

/// The route follower state of one payload.
#[derive(Clone, Debug, Default)]
pub struct Navigator {
    goal: Option<DVec2>,
    waypoints: Vec<DVec2>,
    /// A side-step waypoint flown before the route (not skipped by line-of-sight pulling).
    side_step: Option<DVec2>,
    progress: Option<Progress>,
    banned: Vec<DVec2>,
    times_stuck: u32,
    /// Stuck, at this straight-line distance from the goal, and not closer by
    /// [`PROGRESS_STEP_M`] since (kept apart from the route's progress watch, which a new route
    /// or a side-step starts afresh: flying a side-step is progress on its route, not towards
    /// the goal).
    stuck_at_m: Option<f64>,
    last_plan_s: f64,
}

impl Navigator {
    /// Forgets the route (a new mission).
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// Where to head now from `position` for `goal`; `arrival_m` is the arrival radius (no
    /// progress is expected once there). Returns the new route when one was planned.
    pub fn steer(
        &mut self,
        now_s: f64,
        position: DVec2,
        goal: DVec2,
        arrival_m: f64,
        roadmap: &mut Roadmap,
    ) -> (Steer, Option<Planned>) {
        let mut planned = None;
        if self.goal != Some(goal) {
            self.goal = Some(goal);
            self.banned.clear();
            self.times_stuck = 0;
            self.stuck_at_m = None;
            self.side_step = None;
            self.progress = None;
            planned = Some(self.replan(Replan::NewGoal, position, goal, roadmap));
        }
        if planned.is_some() {
            self.last_plan_s = now_s;
        }
        if let Some(s) = self.side_step
            && (s.distance(position) <= arrival_m || !roadmap.visible(position, s))
        {
            self.side_step = None;
        }
        // Out of sight of every waypoint: plan again, but not at every command while a new
        // route is not in sight either (e.g. deep in an expanded obstacle after a dodge).
        let lost_sight = self.side_step.is_none()
            && !self.pull(position, roadmap)
            && now_s - self.last_plan_s >= LOST_SIGHT_REPLAN_S;
        if lost_sight {
            planned = Some(self.replan(Replan::LostSight, position, goal, roadmap));
            self.last_plan_s = now_s;
        }
        let remaining = self.remaining(position);
        let progress = self
            .progress
            .get_or_insert_with(|| Progress::new(now_s, remaining));
        if lost_sight {
            // The new route's length is not comparable with the old one's, but the time
            // without progress goes on: flip-flopping between two routes in sight of neither
            // is being stuck (and the heartbeat must say so, for holders to make way).
            progress.rebase(remaining);
        }
        let to_goal_m = position.distance(goal);
        if to_goal_m <= arrival_m
            || self
                .stuck_at_m
                .is_some_and(|m| to_goal_m <= m - PROGRESS_STEP_M)
        {
            self.stuck_at_m = None;
        }
        if to_goal_m <= arrival_m {
            progress.restart(now_s, remaining);
        } else if progress.update(now_s, remaining) {
            self.times_stuck += 1;
            self.stuck_at_m.get_or_insert(to_goal_m);
            let why = Replan::Stuck {
                stalled_s: crate::progress::STUCK_AFTER_S,
                times: self.times_stuck,
            };
            planned = Some(self.unstick(why, position, goal, roadmap));
            self.last_plan_s = now_s;
        }
        let stalled_s = self
            .progress
            .as_ref()
            .map_or(0.0, |p| p.stalled_for_s(now_s));
        let waypoint = self
            .side_step
            .or(self.waypoints.first().copied())
            .unwrap_or(goal);
        let steer = Steer {
            waypoint,
            remaining_m: self.remaining(position),
            stalled_s,
            stuck: self.stuck_at_m.is_some(),
        };
        (steer, planned)
    }

    fn remaining(&self, position: DVec2) -> f64 {
        match self.side_step {
            Some(s) => position.distance(s) + path_length(s, &self.waypoints),
            None => path_length(position, &self.waypoints),
        }
    }

    /// Drops the waypoints behind the farthest one in sight; false when none is in sight.
    fn pull(&mut self, position: DVec2, roadmap: &Roadmap) -> bool {
        let Some(k) = (0..self.waypoints.len())
            .rev()
            .find(|&k| roadmap.visible(position, self.waypoints[k]))
        else {
            return self.waypoints.is_empty();
        };
        self.waypoints.drain(..k);
        true
    }

    fn replan(
        &mut self,
        why: Replan,
        position: DVec2,
        goal: DVec2,
        roadmap: &mut Roadmap,
    ) -> Planned {
        let path = roadmap.plan(position, goal, &self.banned);
        self.waypoints = path.waypoints.clone();
        Planned { why, path }
    }

    /// Stuck: round the other way (the corner headed for is banned), or, on a straight leg,
    /// a side-step, alternately to the right (first, as the pass-on-the-right rule turns) and
    /// to the left.
    fn unstick(
        &mut self,
        why: Replan,
        position: DVec2,
        goal: DVec2,
        roadmap: &mut Roadmap,
    ) -> Planned {
        // Told stuck: the progress clock restarts with the new route or side-step.
        self.progress = None;
        self.side_step = None;
        if self.waypoints.len() > 1 {
            self.banned.push(self.waypoints[0]);
            let planned = self.replan(why, position, goal, roadmap);
            if planned.path.kind != PathKind::Unreachable {
                return planned;
            }
            // Nothing without that corner: forget the bans and take the best route again.
            self.banned.clear();
            return self.replan(why, position, goal, roadmap);
        }
        let towards =
            (self.waypoints.first().copied().unwrap_or(goal) - position).normalize_or(DVec2::X);
        let sign = if self.times_stuck % 2 == 1 { -1.0 } else { 1.0 };
        let step = towards.rotate(DVec2::from_angle(sign * SIDE_STEP_ANGLE_RAD)) * SIDE_STEP_M;
        let candidates = [position + step, position + step.reflect_about(towards)];
        self.side_step = candidates
            .into_iter()
            .find(|&s| !roadmap.inside(s) && roadmap.visible(position, s));
        let mut waypoints: Vec<DVec2> = self.side_step.into_iter().collect();
        waypoints.extend(&self.waypoints);
        Planned {
            why,
            path: Path {
                waypoints,
                kind: if self.side_step.is_some() {
                    PathKind::SideStep
                } else {
                    PathKind::Direct
                },
            },
        }
    }
}

/// `v` mirrored across the line along unit `axis`.
trait Reflect {
    fn reflect_about(self, axis: DVec2) -> DVec2;
}

impl Reflect for DVec2 {
    fn reflect_about(self, axis: DVec2) -> DVec2 {
        2.0 * self.dot(axis) * axis - self
    }
}
