//! The diagnosis for a person: a few lines per encounter, each cause with its numbers.

use std::collections::BTreeMap;
use std::fmt::Write;

use super::diagnose::{Diagnosis, EncounterKind};
use super::evidence::{Evidence, Knowledge, Unconsidered};

/// One sentence for a cause, seen from `uav` towards `other`.
pub fn cause_text(uav: u32, other: u32, e: &Evidence) -> String {
    match e {
        Evidence::StaleHeartbeat {
            at_s,
            age_s,
            expired,
            max_age_s,
            knowledge,
            extrapolated,
            actual,
            error_m,
        } => {
            let via = match knowledge {
                Knowledge::Direct { arrived_s, seq } => {
                    format!("from {other}'s heartbeat seq {seq} delivered at {arrived_s:.1} s")
                }
                Knowledge::Relayed { heartbeat_s } => {
                    format!("from {uav}'s own heartbeat sent at {heartbeat_s:.1} s")
                }
            };
            let mut s = format!(
                "stale heartbeat: at {at_s:.1} s what {uav} knew of {other} was {age_s:.1} s old ({via}); \
                 extrapolated to ({:.1}, {:.1}), {other} was really at ({:.1}, {:.1}), {error_m:.1} m away",
                extrapolated[0], extrapolated[1], actual[0], actual[1]
            );
            if *expired {
                let _ = write!(
                    s,
                    "; older than heartbeat_max_age_s = {max_age_s:.1} s, so {uav} had dropped it"
                );
            }
            s
        }
        Evidence::NeverHeard {
            at_s,
            delivered_before,
        } => format!(
            "stale heartbeat: at {at_s:.1} s {uav} knew nothing of {other} (no entry for it in {uav}'s \
             heartbeats; {delivered_before} copies from {other} delivered to {uav} before)"
        ),
        Evidence::DroppedLink {
            from_s,
            to_s,
            copies,
            delivered,
            dropped,
            faults,
        } => {
            let n: u64 = dropped.values().sum();
            let mut s = format!(
                "dropped link: {n} of {copies} heartbeats from {other} to {uav} dropped in {from_s:.1}–{to_s:.1} s \
                 ({delivered} delivered), reason {}",
                counts(dropped)
            );
            if !faults.is_empty() {
                let _ = write!(s, "; scenario fault: {}", faults.join(", "));
            }
            s
        }
        Evidence::NotConsidered {
            decisions,
            from_s,
            to_s,
            max_neighbours_in_range,
            horizontal_m,
            height_diff_m,
            max_range_m,
            height_gate_m,
            why,
        } => {
            let mut s = format!(
                "not considered: none of {uav}'s {decisions} decisions in {from_s:.1}–{to_s:.1} s had a constraint \
                 from {other} (at most {max_neighbours_in_range} neighbours in its gate)"
            );
            if let (Some(h), Some(dz)) = (horizontal_m, height_diff_m) {
                let _ = write!(
                    s,
                    "; {other} was {h:.1} m away horizontally (range {max_range_m:.0} m) and {dz:.1} m \
                     higher or lower (gate {height_gate_m:.0} m)"
                );
                if *h > *max_range_m || *dz > *height_gate_m {
                    s += ", outside the 3-D gate";
                }
            }
            s += match why {
                Unconsidered::Unknown => " — it knew nothing recent of it",
                Unconsidered::OutOfGate => " — as it knew it, it was outside its 3-D gate",
                Unconsidered::NoConflictSeen => {
                    " — it was in the gate, but as known it posed no conflict"
                }
            };
            s
        }
        Evidence::NoAdmissibleVelocity {
            count,
            of,
            since_s,
            fallbacks,
        } => format!(
            "no admissible velocity: {count} of {uav}'s {of} decisions since {since_s:.1} s, fallback {}",
            counts(fallbacks)
        ),
        Evidence::WrongSide {
            cross,
            left_decisions,
            left_kept,
            sides,
        } => {
            let mut s = if *left_kept > 0 && left_kept >= left_decisions {
                format!(
                    "left pass kept: {uav} and {other} passed on the left; they were already \
                     passing left to left outside the cone (the rule's exception, see avoid's \
                     \"Pass on the right\")"
                )
            } else {
                format!(
                    "wrong side pass: {uav} and {other} passed on the left (pass-on-the-right rule not followed)"
                )
            };
            if let Some(c) = cross {
                let _ = write!(s, "; r × v at closest approach = {c:.1} m²/s (< 0: left)");
            }
            if sides.is_empty() {
                let _ = write!(
                    s,
                    "; no decision of {uav} had a sided constraint from {other}"
                );
            } else {
                let _ = write!(
                    s,
                    "; {left_decisions} constraints chose the left (sides {})",
                    counts(sides)
                );
            }
            if *left_kept > 0 {
                let _ = write!(s, "; {left_kept} of them kept the left (cone_left_kept)");
            }
            s
        }
        Evidence::WentSilent {
            last_heard_s,
            end_s,
        } => format!(
            "process died / went silent: {uav}'s last heartbeat or status was at {last_heard_s:.1} s, \
             the recording ends at {end_s:.1} s"
        ),
        Evidence::Unexplained => format!(
            "nothing in the recording explains it: {uav} and {other} knew each other's fresh state, \
             no heartbeat was dropped, neither was silent, none of the checked causes was found"
        ),
        Evidence::Nominal => format!(
            "nothing unusual: {uav} and {other} knew each other's fresh state, no heartbeat was dropped, \
             no pass on the left"
        ),
    }
}

/// `name count, …` of a count table.
pub(crate) fn counts(m: &BTreeMap<String, u64>) -> String {
    m.iter()
        .map(|(k, v)| format!("{k} {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The whole diagnosis as text.
pub fn render(d: &Diagnosis) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "run: {} — {:.1} s recorded, safe distance {:.1} m",
        d.scenario, d.duration_s, d.safe_distance_m
    );
    if d.truncated {
        let _ = writeln!(
            s,
            "note: the recording is TRUNCATED ({}); only what was complete is diagnosed",
            d.truncation.as_deref().unwrap_or("cut short")
        );
    }
    for (topic, n) in &d.undecodable {
        let _ = writeln!(
            s,
            "note: {n} messages on {topic} did not decode and were skipped"
        );
    }
    match &d.min_separation {
        Some(m) => {
            let _ = writeln!(
                s,
                "min separation: {:.1} m between {} and {} at {:.1} s",
                m.horizontal, m.pair.0, m.pair.1, m.t_s
            );
        }
        None => s += "min separation: no co-altitude airborne pair\n",
    }
    let _ = writeln!(
        s,
        "violations: {} (separation), {} (obstacle)",
        d.violations,
        d.judgement.obstacle_violations.len()
    );
    if let Some((a, b)) = d.pair_filter {
        let _ = writeln!(s, "(only pair {a}-{b})");
    }
    if d.encounters.is_empty() && d.obstacle_violations.is_empty() {
        s += "no encounter to explain\n";
    } else if d.encounters.is_empty() {
        s += "no pair encounter to explain\n";
    }
    if d.violations == 0 && !d.encounters.is_empty() {
        let _ = writeln!(
            s,
            "no separation violation; closest approaches ({}):",
            d.encounters.len()
        );
    }
    for e in &d.encounters {
        let (a, b) = e.pair;
        match e.kind {
            EncounterKind::Violation => {
                let _ = writeln!(
                    s,
                    "\nVIOLATION {a}-{b}: {:.1}–{:.1} s, closest {:.1} m at {:.1} s{}",
                    e.t_start_s,
                    e.t_end_s,
                    e.min_distance_m,
                    e.t_min_s,
                    if e.open_at_end {
                        " (still open when the recording ends)"
                    } else {
                        ""
                    }
                );
            }
            EncounterKind::ClosestApproach => {
                let _ = writeln!(
                    s,
                    "\nclosest approach {a}-{b}: {:.1} m at {:.1} s",
                    e.min_distance_m, e.t_min_s
                );
            }
        }
        for c in &e.causes {
            let _ = writeln!(s, "  - {}", c.text);
        }
    }
    for o in &d.obstacle_violations {
        let e = &o.encounter;
        let _ = writeln!(
            s,
            "\nOBSTACLE VIOLATION {} – obstacle {}: {:.1}–{:.1} s, least clearance {:.1} m at {:.1} s \
             at ({:.1}, {:.1}){}{}",
            e.uav,
            e.obstacle,
            e.t_start_s,
            e.t_end_s,
            e.min_clearance_m,
            e.t_min_s,
            e.at[0],
            e.at[1],
            if e.inside { ", INSIDE it" } else { "" },
            if o.open_at_end {
                " (still open when the recording ends)"
            } else {
                ""
            }
        );
        for c in &o.causes {
            let _ = writeln!(s, "  - {}", c.text);
        }
    }
    if let Some(u) = &d.unfinished {
        s += &u.render();
    }
    s
}
