//! Neighbours that fell silent in the air.
//!
//! A UAV whose payload died is still there: its flight controller's offboard-loss failsafe
//! ([`OFFBOARD_LOSS`]) brakes it to a hold and, a little later, lands it where it is. Fusion
//! flies a silent neighbour on at its last velocity until the heartbeat max age, then forgets
//! it, and the UAV would be invisible to the avoidance while it hovers in the swarm's way. So:
//! - a neighbour fusion still knows whose heartbeat is [`overdue`] also gets a hazard where the
//!   failsafe would have stopped it (the avoidance keeps clear of both meanings of the silence);
//! - an airborne neighbour that drops out of fusion is kept as a *lost* neighbour, however far it
//!   was (one 75.0 m away when fusion dropped it, just outside the avoidance's range, was flown
//!   into 12 s later when only those within range were kept).
//!
//! From its last report and the failsafe, the avoidance gets where it must have stopped (a
//! hazard that no longer moves, widened by what the report cannot tell), and how high it still
//! is while it lands. A lost neighbour is dropped when it is heard again or when the failsafe
//! must have put it on the ground.
//!
//! A UAV that is only out of radio contact (its payload alive, still flying) looks the same
//! from outside; the hazard is then a place the others keep clear of for a while: a detour, and
//! one more UAV the own one avoids alone, which is why a heartbeat is overdue only once even a
//! relayed copy must have come (see [`OVERDUE_PERIODS`]).

use std::collections::BTreeMap;

use glam::{DVec2, DVec3};
use proto::uav_to_plant::{OFFBOARD_LOSS, OffboardLoss};
use proto::uav_to_uav::{Entry, UavMode};

/// What the prediction needs to know of the fleet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FleetModel {
    /// The neighbours' heartbeat period (s): the payload may have commanded up to one period
    /// after the GPS time of its last report.
    pub heartbeat_period_s: f64,
    /// The acceleration the UAVs brake with (m/s²); infinite: they stop at once.
    pub accel_mps2: f64,
    /// Below this height a UAV is on the ground (m).
    pub ground_height_m: f64,
    /// The flight controllers' failsafe.
    pub loss: OffboardLoss,
}

impl FleetModel {
    /// The fleet with the standard failsafe.
    pub fn new(heartbeat_period_s: f64, accel_mps2: f64, ground_height_m: f64) -> Self {
        Self {
            heartbeat_period_s,
            accel_mps2,
            ground_height_m,
            loss: OFFBOARD_LOSS,
        }
    }
}

/// Where a lost neighbour is, as far as its last report and the failsafe tell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hazard {
    /// Its id.
    pub id: u32,
    /// The centre of where it stopped, at the highest it can still be (m).
    pub position: DVec3,
    /// Its velocity: zero while it holds, the descent while it lands.
    pub velocity: DVec3,
    /// How far from `position` it may have stopped (m), to add to its radius.
    pub spread_m: f64,
}

/// The last report of every neighbour heard, and the ones lost in the air.
#[derive(Clone, Debug, Default)]
pub struct LostNeighbours {
    heard: BTreeMap<u32, Entry>,
    lost: BTreeMap<u32, Entry>,
}

impl LostNeighbours {
    /// Takes note of the neighbours fusion knows `now` (every mode: a UAV that landed on its pad
    /// is not lost). One heard before and missing now is lost if its last report was airborne;
    /// one heard again is no longer lost.
    pub fn update<'a>(&mut self, known: impl Iterator<Item = &'a Entry>) {
        let mut now: BTreeMap<u32, Entry> = known.map(|e| (e.id, *e)).collect();
        for (id, last) in std::mem::take(&mut self.heard) {
            if now.contains_key(&id) {
                continue;
            }
            if airborne(&last) {
                self.lost.insert(id, last);
            }
        }
        for id in now.keys() {
            self.lost.remove(id);
        }
        self.heard = std::mem::take(&mut now);
    }

    /// The lost neighbours still in the air at `now_s`, where the failsafe put them (those
    /// that must be on the ground by now are forgotten), then the heard ones whose heartbeat is
    /// [`overdue`], where it would have put them; call after [`LostNeighbours::update`] of the
    /// same instant.
    pub fn hazards(&mut self, now_s: f64, fleet: &FleetModel) -> Vec<Hazard> {
        let mut out = Vec::new();
        self.lost
            .retain(|_, last| match predict(last, now_s, fleet) {
                Some(h) => {
                    out.push(h);
                    true
                }
                None => false,
            });
        out.extend(self.heard.values().filter_map(|e| overdue(e, now_s, fleet)));
        out
    }

    /// How many neighbours are lost now.
    pub fn len(&self) -> usize {
        self.lost.len()
    }

    /// True when no neighbour is lost.
    pub fn is_empty(&self) -> bool {
        self.lost.is_empty()
    }
}

/// A heartbeat is overdue this many periods after the last one: the next is due one period
/// later, and when its direct copy is lost a neighbour relays it up to one interval after that.
/// From then on the neighbour may be dead. (1.25 periods, which ignored the relays, put the
/// hazard beside half the live neighbours of a lossy mesh: separation violations of the
/// random-encounters campaign rose from 4 runs to 7.)
pub const OVERDUE_PERIODS: f64 = 2.0;

/// Where a neighbour that fusion still knows, but whose heartbeat is overdue, would be had its
/// payload died: `None` while it is on the ground, while its failsafe cannot have engaged yet
/// (it certainly flies on as reported), or once it would be on the ground.
///
/// Fusion extrapolates every neighbour as if it flew on, for up to the heartbeat max age; a
/// dead one has braked long before that. The avoidance keeps clear of both: this hazard is the
/// other half of what the silence may mean.
pub fn overdue(entry: &Entry, now_s: f64, fleet: &FleetModel) -> Option<Hazard> {
    let age_s = now_s - entry.gps_time_s;
    let due_s = fleet.heartbeat_period_s * OVERDUE_PERIODS;
    (airborne(entry) && age_s > due_s && age_s > fleet.loss.after_s)
        .then(|| predict(entry, now_s, fleet))
        .flatten()
}

fn airborne(e: &Entry) -> bool {
    !matches!(e.mode, UavMode::Ground | UavMode::Landed)
}

/// The failsafe's stop of a UAV last reported as `last`, seen at `now_s`; `None` once it must
/// be on the ground.
///
/// Its last command was sent between the report's GPS time and one heartbeat period later;
/// the plant flies it for `after_s` more, then brakes. So it stopped between
/// `p + v·after_s` (the earliest, braking at once) and `p + v·(period + after_s)` plus the
/// braking distance `|v|²/2a`, and never beyond `p + v·age`, where it would be had it flown on
/// (it only slows down): the hazard is the middle of that segment, its spread half the length.
/// It lands `hold_s` after it began to brake, `after_s` after its last command: the latest
/// start is taken (its last command a period after the report, braking as long as it can
/// take), so the height is the highest it can be.
fn predict(last: &Entry, now_s: f64, fleet: &FleetModel) -> Option<Hazard> {
    let loss = fleet.loss;
    let p = DVec3::from(last.position);
    let v = DVec2::new(last.velocity[0], last.velocity[1]);
    let speed = v.length();
    let (brake_m, brake_s) = if fleet.accel_mps2.is_finite() && fleet.accel_mps2 > 0.0 {
        (
            speed * speed / (2.0 * fleet.accel_mps2),
            speed / fleet.accel_mps2,
        )
    } else {
        (0.0, 0.0)
    };
    let heading = v.normalize_or_zero();
    let period = fleet.heartbeat_period_s.max(0.0);
    let age_s = (now_s - last.gps_time_s).max(0.0);
    let farthest_m = (speed * (period + loss.after_s) + brake_m).min(speed * age_s);
    let nearest_m = (speed * loss.after_s).min(farthest_m);
    let (nearest, farthest) = (heading * nearest_m, heading * farthest_m);
    let centre = p.truncate() + (nearest + farthest) / 2.0;
    let spread_m = (farthest - nearest).length() / 2.0;
    let land_from_s = last.gps_time_s + period + loss.after_s + brake_s.max(0.0) + loss.hold_s;
    let descended = (now_s - land_from_s).max(0.0) * loss.descent_mps;
    let z = p.z - descended;
    if z <= fleet.ground_height_m || !z.is_finite() || !centre.is_finite() {
        return None;
    }
    let velocity = if descended > 0.0 {
        DVec3::new(0.0, 0.0, -loss.descent_mps)
    } else {
        DVec3::ZERO
    };
    Some(Hazard {
        id: last.id,
        position: centre.extend(z),
        velocity,
        spread_m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(id: u32, position: [f64; 3], velocity: [f64; 3], gps_time_s: f64) -> Entry {
        Entry {
            id,
            position,
            velocity,
            gps_time_s,
            mode: UavMode::Mission,
            valency: 1,
            total_known: 2,
            replacement_id: 0,
            target_id: 0,
            want_target_id: 0,
            cost: 0.0,
            status: 0,
            priority: 2,
        }
    }

    fn fleet() -> FleetModel {
        FleetModel::new(1.0, 2.0, 0.2)
    }

    #[test]
    fn a_neighbour_missing_from_fusion_in_the_air_is_lost_until_heard_again() {
        let mut lost = LostNeighbours::default();
        let a = entry(7, [20.0, 0.0, 30.0], [5.0, 0.0, 0.0], 10.0);
        lost.update([a].iter());
        assert!(lost.is_empty());
        lost.update([].iter());
        assert_eq!(lost.len(), 1);
        lost.update([a].iter());
        assert!(lost.is_empty(), "heard again");
    }

    #[test]
    fn a_neighbour_that_landed_is_not_lost_and_a_far_one_is() {
        let mut lost = LostNeighbours::default();
        let mut landed = entry(7, [20.0, 0.0, 0.0], [0.0; 3], 10.0);
        landed.mode = UavMode::Landed;
        // Far now, but it hovers where the own UAV may fly in the next half minute.
        let far = entry(8, [500.0, 0.0, 30.0], [5.0, 0.0, 0.0], 10.0);
        lost.update([landed, far].iter());
        lost.update([].iter());
        assert_eq!(lost.len(), 1);
        assert_eq!(lost.hazards(14.0, &fleet())[0].id, 8);
    }

    #[test]
    fn an_overdue_neighbour_may_have_stopped_anywhere_between_its_failsafe_and_flying_on() {
        let f = fleet();
        let e = entry(7, [20.0, 0.0, 30.0], [5.0, 0.0, 0.0], 10.0);
        // Due again at 11 s, or relayed by 12 s: no news before.
        assert_eq!(overdue(&e, 11.9, &f), None);
        // At 12.5 s: flown on, it is at 32.5 m; braked after 1 s, at 25 m: between the two.
        let h = overdue(&e, 12.5, &f).expect("overdue");
        assert!((h.position.x - 28.75).abs() < 1e-9, "{h:?}");
        assert!((h.spread_m - 3.75).abs() < 1e-9, "{h:?}");
        // Later the segment is the failsafe's: 25 m to 36.25 m, never beyond.
        let h = overdue(&e, 20.0, &f).expect("overdue");
        assert!((h.position.x - 30.625).abs() < 1e-9, "{h:?}");
        let mut landed = e;
        landed.mode = UavMode::Landed;
        assert_eq!(overdue(&landed, 12.5, &f), None);
    }

    #[test]
    fn with_fast_heartbeats_a_missed_one_is_no_news_before_the_failsafe_can_engage() {
        let f = FleetModel::new(0.2, 2.0, 0.2);
        let e = entry(7, [20.0, 0.0, 30.0], [5.0, 0.0, 0.0], 10.0);
        assert_eq!(overdue(&e, 10.9, &f), None);
        assert!(overdue(&e, 11.1, &f).is_some());
    }

    #[test]
    fn the_hazard_is_where_the_failsafe_stopped_it_and_ends_on_the_ground() {
        let mut lost = LostNeighbours::default();
        lost.update([entry(7, [20.0, 0.0, 30.0], [5.0, 0.0, 0.0], 10.0)].iter());
        lost.update([].iter());
        let f = fleet();
        // Stopped between 20 + 5·1 = 25 and 20 + 5·2 + 25/4 = 36.25 m.
        let h = lost.hazards(14.0, &f);
        assert_eq!(h.len(), 1);
        assert!((h[0].position.x - 30.625).abs() < 1e-9, "{h:?}");
        assert!((h[0].spread_m - 5.625).abs() < 1e-9, "{h:?}");
        assert_eq!(h[0].position.z, 30.0);
        assert_eq!(h[0].velocity, DVec3::ZERO);
        // Landing from 10 + 1 + 1 + 2.5 + 5 = 19.5 s at 1 m/s: 10 m lower at 29.5 s.
        let h = lost.hazards(29.5, &f);
        assert!((h[0].position.z - 20.0).abs() < 1e-9, "{h:?}");
        assert_eq!(h[0].velocity, DVec3::new(0.0, 0.0, -1.0));
        // On the ground after 29.8 s of descent: forgotten.
        assert!(lost.hazards(49.4, &f).is_empty());
        assert!(lost.is_empty());
    }
}
