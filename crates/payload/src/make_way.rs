//! Making way: a UAV that has finished its `goto` and holds at its goal moves aside for a
//! neighbour that still needs to get there.
//!
//! Missions put waypoints near other UAVs' goals (a patrol's turning point is where another
//! UAV's flight ends; crossing groups park next to each other's routes). A UAV holding at its
//! goal within the safe distance of a neighbour's waypoint makes that waypoint unreachable:
//! the VO keeps the neighbour out, and the holder, pulled back to its goal, never yields. The
//! neighbour's heartbeat says how far it is from its waypoint (`cost`) and whether it has
//! arrived (`status::ARRIVED`), not where the waypoint is, so the holder yields whenever it
//! could be in the way: the neighbour is still in its mission, not arrived, within
//! [`NEAR_WAYPOINT_FACTOR`] × the safe distance of its waypoint, and that waypoint may lie
//! within the safe distance of the holder. The holder then holds on the far side of the
//! neighbour, [`STEP_ASIDE_FACTOR`] × the safe distance beyond the neighbour's distance to its
//! waypoint (so clear of that waypoint wherever it is), moving the hold while it is still in
//! the way, and goes back once it has not been in the way for [`YIELD_S`]. Two arrived UAVs
//! never yield to each other, so nothing oscillates.

use glam::DVec2;
use proto::uav_to_uav::{Entry, UavMode, status};

/// A neighbour this close to its waypoint (× safe distance) is about to need it.
pub const NEAR_WAYPOINT_FACTOR: f64 = 2.0;
/// How far the holder steps aside (× safe distance).
pub const STEP_ASIDE_FACTOR: f64 = 2.0;
/// Seconds the holder stays aside after it was last in the way.
pub const YIELD_S: f64 = 20.0;

/// Whether and where a holder has stepped aside.
#[derive(Clone, Debug, Default)]
pub struct MakeWay {
    aside: Option<Aside>,
}

#[derive(Clone, Copy, Debug)]
struct Aside {
    for_id: u32,
    hold: DVec2,
    until_s: f64,
}

/// The holder's decision for this command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Yield {
    /// Where to hold.
    pub hold: DVec2,
    /// The neighbour it makes way for, when it has just started to.
    pub started_for: Option<u32>,
}

impl MakeWay {
    /// Forgets any step aside (a new mission, or the UAV is no longer holding).
    pub fn reset(&mut self) {
        self.aside = None;
    }

    /// Where a holder at `own` with goal `goal` should hold now, given its neighbours.
    pub fn hold<'a>(
        &mut self,
        now_s: f64,
        own: DVec2,
        goal: DVec2,
        safe_m: f64,
        neighbours: impl Iterator<Item = &'a Entry>,
    ) -> Yield {
        let blocked = neighbours
            .filter(|n| in_the_way(n, own, safe_m))
            .min_by(|a, b| a.cost.total_cmp(&b.cost));
        let mut started_for = None;
        if let Some(n) = blocked {
            let from = DVec2::new(n.position[0], n.position[1]);
            let away = (own - from).try_normalize().unwrap_or(DVec2::X);
            // The neighbour's waypoint is somewhere within `cost` of it: a hold that far plus
            // the step from the neighbour is clear of it wherever it is. (A step from the own
            // goal could land on that waypoint: the two then stood off for good.)
            let hold = from + away * (f64::from(n.cost) + STEP_ASIDE_FACTOR * safe_m);
            if self.aside.is_none() {
                started_for = Some(n.id);
            }
            self.aside = Some(Aside {
                for_id: n.id,
                hold,
                until_s: now_s + YIELD_S,
            });
        }
        if self.aside.is_some_and(|a| now_s > a.until_s) {
            self.aside = None;
        }
        Yield {
            hold: self.aside.map_or(goal, |a| a.hold),
            started_for,
        }
    }

    /// The neighbour it is making way for, if any.
    pub fn for_id(&self) -> Option<u32> {
        self.aside.map(|a| a.for_id)
    }
}

/// Whether the holder at `own` may be on the waypoint of neighbour `n`.
fn in_the_way(n: &Entry, own: DVec2, safe_m: f64) -> bool {
    let cost = f64::from(n.cost);
    let from = DVec2::new(n.position[0], n.position[1]);
    n.mode == UavMode::Mission
        && n.status & status::ARRIVED == 0
        && cost.is_finite()
        && cost <= NEAR_WAYPOINT_FACTOR * safe_m
        && own.distance(from) <= cost + safe_m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nb(id: u32, at: [f64; 2], cost: f32, status: u32) -> Entry {
        Entry {
            id,
            valency: 0,
            total_known: 0,
            position: [at[0], at[1], 60.0],
            velocity: [0.0; 3],
            gps_time_s: 0.0,
            mode: UavMode::Mission,
            replacement_id: 0,
            target_id: 1,
            want_target_id: 1,
            cost,
            status,
            priority: 1,
        }
    }

    #[test]
    fn a_holder_on_a_neighbours_waypoint_steps_aside_and_comes_back() {
        let mut mw = MakeWay::default();
        let goal = DVec2::ZERO;
        let n = nb(7, [-20.0, 0.0], 22.0, 0);
        let y = mw.hold(10.0, goal, goal, 15.0, [n].iter());
        assert_eq!(y.started_for, Some(7));
        // 22 m (its distance to its waypoint) + 30 m beyond the neighbour.
        assert_eq!(y.hold, DVec2::new(32.0, 0.0));
        // Still in the way, the neighbour closer to its waypoint: the hold follows, not
        // started again.
        let closer = nb(7, [-10.0, 0.0], 12.0, 0);
        let y = mw.hold(11.0, DVec2::new(5.0, 0.0), goal, 15.0, [closer].iter());
        assert_eq!((y.hold, y.started_for), (DVec2::new(32.0, 0.0), None));
        // The neighbour got there and moved on: back after YIELD_S.
        let gone = nb(7, [0.0, 0.0], 0.5, status::ARRIVED);
        assert_eq!(mw.hold(30.0, goal, goal, 15.0, [gone].iter()).hold.x, 32.0);
        assert_eq!(mw.hold(31.5, goal, goal, 15.0, [gone].iter()).hold, goal);
        assert_eq!(mw.for_id(), None);
    }

    #[test]
    fn the_hold_is_clear_of_the_neighbours_waypoint_wherever_it_is() {
        // The holder's goal lies between the neighbour and the neighbour's waypoint; the old
        // step from the own goal could end on that waypoint.
        let goal = DVec2::ZERO;
        for k in 0..16 {
            let a = f64::from(k) * std::f64::consts::TAU / 16.0;
            let at = DVec2::from_angle(a) * 12.0;
            let cost = 25.0_f32;
            let n = nb(7, [at.x, at.y], cost, 0);
            let mut mw = MakeWay::default();
            let hold = mw.hold(0.0, goal, goal, 15.0, [n].iter()).hold;
            for j in 0..32 {
                let waypoint = at + DVec2::from_angle(f64::from(j) * 0.2) * f64::from(cost);
                assert!(hold.distance(waypoint) >= 30.0 - 1e-9, "{k} {j}: {hold:?}");
            }
        }
    }

    #[test]
    fn nobody_yields_to_an_arrived_uav_or_one_far_from_its_waypoint() {
        let mut mw = MakeWay::default();
        let goal = DVec2::ZERO;
        let arrived = nb(7, [-10.0, 0.0], 8.0, status::ARRIVED);
        let far_from_its_waypoint = nb(8, [-10.0, 0.0], 200.0, 0);
        let far_from_me = nb(9, [-80.0, 0.0], 20.0, 0);
        let mut recovering = nb(10, [-10.0, 0.0], 8.0, 0);
        recovering.mode = UavMode::Recover;
        let all = [arrived, far_from_its_waypoint, far_from_me, recovering];
        let y = mw.hold(0.0, goal, goal, 15.0, all.iter());
        assert_eq!((y.hold, y.started_for), (goal, None));
    }
}
