//! Route following: which waypoint a UAV heads for in `goto` and `patrol` missions.

use glam::DVec2;
use proto::gcs_to_uav::RouteMode;

/// Walks a route: `goto` flies through the points and holds at the last one; `patrol` flies
/// `route[0] → … → route[n-1] → … → route[0]` again and again, one cycle per return to `route[0]`.
#[derive(Clone, Debug, PartialEq)]
pub struct RouteFollower {
    route: Vec<DVec2>,
    mode: RouteMode,
    index: usize,
    forward: bool,
    left_start: bool,
    cycles_done: u32,
    arrived: bool,
}

impl RouteFollower {
    /// A follower at the start of `route` (which must not be empty; the GCS and scenario
    /// validation guarantee that, and an empty route holds at `fallback`).
    pub fn new(route: &[[f64; 2]], mode: RouteMode, fallback: DVec2) -> Self {
        let mut points: Vec<DVec2> = route.iter().map(|p| DVec2::new(p[0], p[1])).collect();
        if points.is_empty() {
            points.push(fallback);
        }
        // A one-point patrol has nowhere to go back and forth: it is a goto.
        let mode = if points.len() < 2 {
            RouteMode::Goto
        } else {
            mode
        };
        Self {
            route: points,
            mode,
            index: 0,
            forward: true,
            left_start: false,
            cycles_done: 0,
            arrived: false,
        }
    }

    /// The waypoint to head for now.
    pub fn target(&self) -> DVec2 {
        self.route[self.index]
    }

    /// Index of the current waypoint in the route (reported as the heartbeat's target id).
    pub fn index(&self) -> usize {
        self.index
    }

    /// Completed mission cycles: patrol cycles, or for `goto` 1 once the last point is reached
    /// (so the GCS can wait for "every UAV done" in one way for both kinds of mission).
    pub fn cycles_done(&self) -> u32 {
        match self.mode {
            RouteMode::Goto => u32::from(self.arrived),
            RouteMode::Patrol => self.cycles_done,
        }
    }

    /// `goto` only: the last point has been reached and the UAV holds there.
    pub fn arrived(&self) -> bool {
        self.arrived
    }

    /// Moves on to the next waypoint when `position` is within `radius` of the current one.
    /// Returns true when a patrol cycle was completed by this call.
    pub fn update(&mut self, position: DVec2, radius: f64) -> bool {
        if self.arrived || position.distance(self.target()) > radius {
            return false;
        }
        let last = self.route.len() - 1;
        match self.mode {
            RouteMode::Goto => {
                if self.index == last {
                    self.arrived = true;
                } else {
                    self.index += 1;
                }
                false
            }
            RouteMode::Patrol => {
                let mut cycle = false;
                if self.index == 0 && self.left_start {
                    self.cycles_done += 1;
                    cycle = true;
                }
                if self.forward && self.index == last {
                    self.forward = false;
                } else if !self.forward && self.index == 0 {
                    self.forward = true;
                }
                self.index = if self.forward {
                    self.index + 1
                } else {
                    self.index - 1
                };
                self.left_start = true;
                cycle
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fly(f: &mut RouteFollower) -> bool {
        let t = f.target();
        f.update(t, 1.0)
    }

    #[test]
    fn patrol_counts_a_cycle_per_return_to_the_first_point() {
        let mut f = RouteFollower::new(&[[0.0, 0.0], [10.0, 0.0]], RouteMode::Patrol, DVec2::ZERO);
        assert!(!fly(&mut f)); // reach route[0] from the launch point: no cycle
        assert_eq!(f.target(), DVec2::new(10.0, 0.0));
        assert!(!fly(&mut f));
        assert_eq!(f.target(), DVec2::new(0.0, 0.0));
        assert!(fly(&mut f));
        assert_eq!(f.cycles_done(), 1);
        assert!(!fly(&mut f));
        assert!(fly(&mut f));
        assert_eq!(f.cycles_done(), 2);
    }

    #[test]
    fn patrol_of_three_points_goes_back_the_same_way() {
        let route = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        let mut f = RouteFollower::new(&route, RouteMode::Patrol, DVec2::ZERO);
        let mut seen = vec![];
        for _ in 0..5 {
            fly(&mut f);
            seen.push(f.index());
        }
        assert_eq!(seen, vec![1, 2, 1, 0, 1]);
        assert_eq!(f.cycles_done(), 1);
    }

    #[test]
    fn goto_holds_at_the_last_point() {
        let mut f = RouteFollower::new(&[[0.0, 0.0], [5.0, 5.0]], RouteMode::Goto, DVec2::ZERO);
        fly(&mut f);
        fly(&mut f);
        assert!(f.arrived());
        assert_eq!(f.cycles_done(), 1);
        assert_eq!(f.target(), DVec2::new(5.0, 5.0));
        assert!(!fly(&mut f));
    }

    #[test]
    fn far_from_the_waypoint_nothing_changes() {
        let mut f = RouteFollower::new(&[[0.0, 0.0], [5.0, 5.0]], RouteMode::Patrol, DVec2::ZERO);
        assert!(!f.update(DVec2::new(100.0, 0.0), 5.0));
        assert_eq!(f.index(), 0);
    }

    #[test]
    fn empty_route_holds_at_the_fallback() {
        let f = RouteFollower::new(&[], RouteMode::Patrol, DVec2::new(3.0, 4.0));
        assert_eq!(f.target(), DVec2::new(3.0, 4.0));
    }
}
