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
//!
//! Holders also make way for a neighbour that says it is stuck (`status::STUCK`: no progress
//! to its goal for a while) within [`STUCK_NEAR_FACTOR`] × the safe distance: goals side by
//! side make a line of holders closer together than two planning radii, a wall that a UAV
//! still flying its mission cannot pass, and none of them is near its waypoint. Each steps
//! [`STEP_ASIDE_FACTOR`] × the safe distance further from it, which opens the line.

use glam::DVec2;
use proto::uav_to_uav::{Entry, UavMode, status};

/// A neighbour this close to its waypoint (× safe distance) is about to need it.
pub const NEAR_WAYPOINT_FACTOR: f64 = 2.0;
/// How far the holder steps aside (× safe distance).
pub const STEP_ASIDE_FACTOR: f64 = 2.0;
/// A holder this close to a stuck neighbour (× safe distance) makes way for it: holders
/// standing 20–35 m apart (goals on a line) are a wall a neighbour cannot pass, each of them
/// within about two safe distances of it while it waits.
pub const STUCK_NEAR_FACTOR: f64 = 3.0;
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
        let mut near_waypoint: Option<&Entry> = None;
        let mut stuck: Option<(&Entry, f64)> = None;
        let aside_for = self.aside.map(|a| a.for_id);
        for n in neighbours {
            if in_the_way(n, own, safe_m) {
                if near_waypoint.is_none_or(|b| n.cost < b.cost) {
                    near_waypoint = Some(n);
                }
            } else if let Some(d) = stuck_beside(n, own, safe_m, aside_for == Some(n.id))
                && stuck.is_none_or(|(_, best)| d < best)
            {
                stuck = Some((n, d));
            }
        }
        // The neighbour's waypoint is somewhere within `cost` of it: a hold that far plus the
        // step beyond the neighbour is clear of it wherever it is. (A step from the own goal
        // could land on that waypoint: the two then stood off for good.) A stuck neighbour's
        // waypoint is far off: the hold is a step further from it than the holder is, set once
        // (a hold that followed the holder outwards would never settle).
        let chosen = near_waypoint
            .map(|n| (n, f64::from(n.cost), false))
            .or(stuck.map(|(n, d)| (n, d, true)));
        let mut started_for = None;
        if let Some((n, beyond_m, set_once)) = chosen {
            let from = DVec2::new(n.position[0], n.position[1]);
            let hold = match self.aside {
                Some(a) if set_once && a.for_id == n.id => a.hold,
                _ => {
                    let away = (own - from).try_normalize().unwrap_or(DVec2::X);
                    from + away * (beyond_m + STEP_ASIDE_FACTOR * safe_m)
                }
            };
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

/// The distance to neighbour `n` when it is stuck in its mission within
/// [`STUCK_NEAR_FACTOR`] × the safe distance of the holder at `own`, or, once the holder has
/// stepped aside for it, within that plus the step (so the holder stays aside while the
/// neighbour is stuck, instead of coming back into the way and stepping again).
fn stuck_beside(n: &Entry, own: DVec2, safe_m: f64, aside_for_it: bool) -> Option<f64> {
    let d = own.distance(DVec2::new(n.position[0], n.position[1]));
    let reach = match aside_for_it {
        true => STUCK_NEAR_FACTOR + STEP_ASIDE_FACTOR,
        false => STUCK_NEAR_FACTOR,
    };
    (n.mode == UavMode::Mission
        && n.status & status::ARRIVED == 0
        && n.status & status::STUCK != 0
        && d <= reach * safe_m)
        .then_some(d)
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

    #[test]
    fn holders_beside_a_stuck_neighbour_open_the_way_once_and_come_back() {
        let mut mw = MakeWay::default();
        let goal = DVec2::ZERO;
        // 25 m off, far from its waypoint, stuck: the holder steps 30 m further from it.
        let stuck = nb(7, [-25.0, 0.0], 300.0, status::STUCK);
        let y = mw.hold(0.0, goal, goal, 15.0, [stuck].iter());
        assert_eq!((y.hold, y.started_for), (DVec2::new(30.0, 0.0), Some(7)));
        // On its way out it is still beside the neighbour: the hold stays where it was set.
        let y = mw.hold(5.0, DVec2::new(15.0, 0.0), goal, 15.0, [stuck].iter());
        assert_eq!((y.hold, y.started_for), (DVec2::new(30.0, 0.0), None));
        // Aside (55 m off, beyond the 45 m that start a step) it stays while the neighbour is
        // stuck, and goes back YIELD_S after it no longer is.
        let y = mw.hold(6.0, DVec2::new(30.0, 0.0), goal, 15.0, [stuck].iter());
        assert_eq!(y.hold.x, 30.0);
        let moving = nb(7, [-25.0, 0.0], 300.0, 0);
        let y = mw.hold(
            6.0 + YIELD_S - 0.5,
            DVec2::new(30.0, 0.0),
            goal,
            15.0,
            [moving].iter(),
        );
        assert_eq!(y.hold.x, 30.0);
        assert_eq!(
            mw.hold(6.0 + YIELD_S + 0.5, goal, goal, 15.0, [moving].iter())
                .hold,
            goal
        );
    }

    #[test]
    fn nobody_yields_to_a_stuck_uav_far_off_or_arrived_or_out_of_its_mission() {
        let mut mw = MakeWay::default();
        let goal = DVec2::ZERO;
        let far = nb(7, [-46.0, 0.0], 300.0, status::STUCK);
        let arrived = nb(8, [-20.0, 0.0], 300.0, status::STUCK | status::ARRIVED);
        let mut landing = nb(9, [-20.0, 0.0], 300.0, status::STUCK);
        landing.mode = UavMode::Land;
        let y = mw.hold(0.0, goal, goal, 15.0, [far, arrived, landing].iter());
        assert_eq!((y.hold, y.started_for), (goal, None));
    }

    #[test]
    fn a_neighbour_near_its_waypoint_comes_before_a_stuck_one() {
        let mut mw = MakeWay::default();
        let goal = DVec2::ZERO;
        let stuck = nb(7, [0.0, -20.0], 300.0, status::STUCK);
        let needs_the_spot = nb(8, [-20.0, 0.0], 22.0, 0);
        let y = mw.hold(0.0, goal, goal, 15.0, [stuck, needs_the_spot].iter());
        assert_eq!((y.hold, y.started_for), (DVec2::new(32.0, 0.0), Some(8)));
    }
}
