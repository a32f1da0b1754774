//! Why missions did not finish. The GCS recovers the swarm only once every UAV has flown its
//! mission, so one UAV stuck for minutes leaves the others still landing when the time runs
//! out: the UAVs that did not finish are often not the one that held them up. From the route
//! layer's state recorded with each decision: every spell of being stuck (no progress to the
//! goal), where, and what held the UAV there (the neighbours and obstacles whose constraints
//! bound its decisions meanwhile, and whether those neighbours were holding at their goals).

use std::collections::BTreeMap;
use std::fmt::Write;

use avoid::Source;
use proto::uav_to_uav::status;
use serde::Serialize;

use super::timeline::Timeline;

/// The stuck spells listed (the longest).
const SPELLS_LISTED: usize = 5;
/// What held a UAV: the sources listed per spell (the most binding).
const HOLDERS_LISTED: usize = 3;
/// The unfinished UAVs listed one per line in the text (the JSON has all).
const UAVS_LISTED: usize = 8;

/// Why UAVs did not finish their missions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Unfinished {
    /// The UAVs that did not finish, with the judge's reason.
    pub uavs: Vec<(u32, String)>,
    /// When the GCS first sent Recover (s); `None`: never (the missions never all ended).
    pub recover_at_s: Option<f64>,
    /// Spells of being stuck of any UAV, longest first (at most five).
    pub stuck: Vec<StuckSpell>,
    /// The recording has the route layer's state (older ones do not: nothing can be said
    /// about being stuck).
    pub routes_recorded: bool,
}

/// A UAV that made no progress to its goal for a while.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StuckSpell {
    /// The UAV.
    pub uav: u32,
    /// First decision that said stuck (s): about 20 s after its last progress.
    pub from_s: f64,
    /// The first decision that no longer said so, or the last recorded one (s).
    pub to_s: f64,
    /// Still stuck when its decisions end.
    pub open_at_end: bool,
    /// Where it was when the spell began, on ground truth `[x, y]`.
    pub at: Option<[f64; 2]>,
    /// What bound its decisions meanwhile, most often first (at most three).
    pub held_by: Vec<Holder>,
}

/// A neighbour or an obstacle whose constraint bound a stuck UAV's decisions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Holder {
    /// What it was.
    pub by: HeldBy,
    /// Decisions of the spell it bound.
    pub decisions: usize,
}

/// The source of a binding constraint, as the unfinished section tells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HeldBy {
    /// A neighbour.
    Neighbour {
        /// Its id.
        id: u32,
        /// It was holding at the goal of its finished `goto` (its heartbeat said arrived) in
        /// the middle of the spell.
        holding: bool,
    },
    /// An obstacle.
    Obstacle {
        /// Its index in the scenario.
        index: u32,
    },
}

/// `None` when every UAV finished (or did not only because its payload crashed as scripted).
pub fn unfinished(t: &Timeline, judgement: &judge::Judgement) -> Option<Unfinished> {
    let uavs: Vec<(u32, String)> = judgement
        .uavs
        .iter()
        .filter(|u| u.fails_the_run())
        .map(|u| (u.id, u.reason.clone().unwrap_or_default()))
        .collect();
    if uavs.is_empty() {
        return None;
    }
    let mut stuck: Vec<StuckSpell> = t.routes.keys().flat_map(|&id| spells(t, id)).collect();
    stuck.sort_by(|a, b| (b.to_s - b.from_s).total_cmp(&(a.to_s - a.from_s)));
    stuck.truncate(SPELLS_LISTED);
    Some(Unfinished {
        uavs,
        recover_at_s: t.recover_at_s,
        stuck,
        routes_recorded: !t.routes.is_empty(),
    })
}

/// The first Recover on `/gcs/command`.
fn spells(t: &Timeline, id: u32) -> Vec<StuckSpell> {
    let routes = &t.routes[&id];
    let mut out = Vec::new();
    let mut from: Option<f64> = None;
    for (at, r) in routes {
        match (from, r.stuck) {
            (None, true) => from = Some(*at),
            (Some(f), false) => {
                out.push(spell(t, id, f, *at, false));
                from = None;
            }
            _ => {}
        }
    }
    if let (Some(f), Some((last, _))) = (from, routes.last()) {
        out.push(spell(t, id, f, *last, true));
    }
    out
}

fn spell(t: &Timeline, id: u32, from_s: f64, to_s: f64, open_at_end: bool) -> StuckSpell {
    let mid_s = 0.5 * (from_s + to_s);
    let mut bound: BTreeMap<HeldBy, usize> = BTreeMap::new();
    // Once per neighbour, not per constraint.
    let mut holding_at_mid: BTreeMap<u32, bool> = BTreeMap::new();
    for (_, d) in t.decisions_in(id, from_s, to_s) {
        for c in d.constraints.iter().filter(|c| c.binding) {
            let by = match c.source {
                Source::Neighbour { id, .. } => HeldBy::Neighbour {
                    id,
                    holding: *holding_at_mid
                        .entry(id)
                        .or_insert_with(|| holding(t, id, mid_s)),
                },
                Source::Obstacle { index, .. } => HeldBy::Obstacle { index },
            };
            *bound.entry(by).or_default() += 1;
        }
    }
    let mut held_by: Vec<Holder> = bound
        .into_iter()
        .map(|(by, decisions)| Holder { by, decisions })
        .collect();
    held_by.sort_by_key(|h| std::cmp::Reverse(h.decisions));
    held_by.truncate(HOLDERS_LISTED);
    StuckSpell {
        uav: id,
        from_s,
        to_s,
        open_at_end,
        at: t
            .state_at(id, from_s)
            .map(|s| [s.position[0], s.position[1]]),
        held_by,
    }
}

/// Whether `id`'s last heartbeat by `t_s` said it holds at its goal.
fn holding(t: &Timeline, id: u32, t_s: f64) -> bool {
    t.heartbeat_at(id, t_s).is_some_and(|(_, h)| {
        h.entries
            .iter()
            .find(|e| e.id == id)
            .is_some_and(|e| e.status & status::ARRIVED != 0)
    })
}

impl Unfinished {
    /// The text: which UAVs, when the recovery began, and the stuck spells that held it up.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let ids: Vec<String> = self.uavs.iter().map(|(id, _)| id.to_string()).collect();
        let _ = writeln!(
            s,
            "\nUNFINISHED: {} UAV(s) did not finish their mission ({})",
            self.uavs.len(),
            ids.join(", ")
        );
        for (id, reason) in self.uavs.iter().take(UAVS_LISTED) {
            let _ = writeln!(s, "  - {id}: {reason}");
        }
        if self.uavs.len() > UAVS_LISTED {
            let _ = writeln!(s, "  - … and {} more", self.uavs.len() - UAVS_LISTED);
        }
        match self.recover_at_s {
            Some(t) => {
                let _ = writeln!(
                    s,
                    "  recovery: the GCS sent Recover at {t:.1} s, once every mission had ended"
                );
            }
            None => s += "  recovery: the GCS never sent Recover (a mission never ended)\n",
        }
        if !self.routes_recorded {
            s += "  (no route-layer state in this recording: who was stuck cannot be told)\n";
        } else if self.stuck.is_empty() {
            s += "  no UAV was stuck (no progress to its goal) on its route\n";
        }
        for p in &self.stuck {
            let at =
                p.at.map(|[x, y]| format!(" at ({x:.0}, {y:.0})"))
                    .unwrap_or_default();
            let until = match p.open_at_end {
                true => "until its decisions end".to_string(),
                false => format!("until {:.1} s", p.to_s),
            };
            let held: Vec<String> = p.held_by.iter().map(Holder::text).collect();
            let _ = writeln!(
                s,
                "  stuck: {} made no progress to its goal from {:.1} s {until} ({:.0} s){at}; held by {}",
                p.uav,
                p.from_s,
                p.to_s - p.from_s,
                if held.is_empty() {
                    "nothing in its decisions".to_string()
                } else {
                    held.join(", ")
                }
            );
        }
        s
    }
}

impl Holder {
    fn text(&self) -> String {
        let what = match self.by {
            HeldBy::Neighbour { id, holding: true } => format!("UAV {id} (holding at its goal)"),
            HeldBy::Neighbour { id, holding: false } => format!("UAV {id}"),
            HeldBy::Obstacle { index } => format!("obstacle {index}"),
        };
        format!("{what} in {} decisions", self.decisions)
    }
}
