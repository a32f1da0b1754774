//! Semantic checks, and the conversion of the flat file forms into the model's enums.
//!
//! Every check runs, so a file with five problems reports five; each problem names the field path
//! of the offending value, which `parse` turns into a line and column.

use std::collections::HashMap;

use crate::file::{
    FaultKind, FileFault, FileNetwork, FileObstacle, FileScenario, ObstacleKind, TopologyKind,
};
use crate::geometry::{self, PolygonDefect};
use crate::model::{
    Fault, GcsTimeline, Land, Network, Obstacle, Params, PlantOptions, RouteMode, Scenario,
    StartMission, Topology, Uav,
};
use crate::spans::FieldPath;

/// The longest run a scenario may ask for (s): a week of sim time; longer is a typo (1e300).
pub const MAX_DURATION_S: f64 = 604_800.0;

/// A number as a person reads it in an error: `1e300`, not three hundred digits.
pub(crate) fn number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-3..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// One semantic problem, located by field path.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Issue {
    pub path: FieldPath,
    pub message: String,
}

#[derive(Default)]
struct Checker {
    issues: Vec<Issue>,
}

impl Checker {
    fn fail(&mut self, path: &FieldPath, message: impl Into<String>) {
        self.issues.push(Issue {
            path: path.clone(),
            message: message.into(),
        });
    }

    /// Finite; returns false (after reporting) when not.
    fn finite(&mut self, path: &FieldPath, v: f64) -> bool {
        if v.is_finite() {
            true
        } else {
            self.fail(path, format!("must be a finite number, got {}", number(v)));
            false
        }
    }

    fn positive(&mut self, path: &FieldPath, v: f64) {
        if self.finite(path, v) && v <= 0.0 {
            self.fail(path, format!("must be > 0, got {}", number(v)));
        }
    }

    fn non_negative(&mut self, path: &FieldPath, v: f64) {
        if self.finite(path, v) && v < 0.0 {
            self.fail(path, format!("must be >= 0, got {}", number(v)));
        }
    }

    fn probability(&mut self, path: &FieldPath, v: f64) {
        if self.finite(path, v) && !(0.0..=1.0).contains(&v) {
            self.fail(
                path,
                format!("must be a probability in [0, 1], got {}", number(v)),
            );
        }
    }

    fn point(&mut self, path: &FieldPath, p: [f64; 2]) -> bool {
        let ok = p.iter().all(|c| c.is_finite());
        if !ok {
            self.fail(
                path,
                format!(
                    "coordinates must be finite numbers, got [{}, {}]",
                    p[0], p[1]
                ),
            );
        }
        ok
    }

    /// Reports a required key that the kind needs, or a key the kind does not use.
    fn needs<T>(&mut self, table: &FieldPath, key: &str, what: &str, v: Option<T>) -> Option<T> {
        if v.is_none() {
            self.fail(table, format!("missing `{key}`, required for {what}"));
        }
        v
    }

    fn unused<T>(&mut self, table: &FieldPath, key: &str, what: &str, v: &Option<T>) {
        if v.is_some() {
            self.fail(&table.key(key), format!("`{key}` is not used by {what}"));
        }
    }
}

/// Checks the file and builds the scenario. The scenario is only meaningful when no issue is
/// returned.
pub(crate) fn build(f: FileScenario) -> (Scenario, Vec<Issue>) {
    let mut c = Checker::default();
    let root = FieldPath::root();
    if f.name.trim().is_empty() {
        c.fail(&root.key("name"), "must not be empty");
    }
    c.positive(&root.key("duration_s"), f.duration_s);
    if f.duration_s > MAX_DURATION_S {
        c.fail(
            &root.key("duration_s"),
            format!(
                "must be at most {MAX_DURATION_S} s (a week of sim time), got {}",
                number(f.duration_s)
            ),
        );
    }
    check_params(&mut c, &f.params, &root.key("params"));
    check_plant(&mut c, &f.plant, &root.key("plant"));
    let obstacles: Vec<Obstacle> = f
        .obstacle
        .iter()
        .enumerate()
        .filter_map(|(i, o)| obstacle(&mut c, o, &root.key("obstacle").index(i)))
        .collect();
    check_uavs(&mut c, &f.uav, &obstacles, &f.params);
    let ids: HashMap<u32, usize> = f.uav.iter().enumerate().map(|(i, u)| (u.id, i)).collect();
    let network = network(&mut c, &f.network, &ids, &root.key("network"));
    let faults = f
        .fault
        .iter()
        .enumerate()
        .filter_map(|(i, x)| fault(&mut c, x, &ids, f.duration_s, &root.key("fault").index(i)))
        .collect();
    check_gcs(&mut c, &f.gcs, f.duration_s, &root.key("gcs"));
    let scenario = Scenario {
        name: f.name,
        description: f.description,
        duration_s: f.duration_s,
        seed: f.seed,
        params: f.params,
        network,
        uavs: f.uav,
        obstacles,
        faults,
        gcs: f.gcs,
        plant: f.plant,
    };
    (scenario, c.issues)
}

fn check_params(c: &mut Checker, p: &Params, at: &FieldPath) {
    for (key, v) in [
        ("safe_distance_m", p.safe_distance_m),
        ("max_speed_mps", p.max_speed_mps),
        ("max_accel_mps2", p.max_accel_mps2),
        ("max_range_m", p.max_range_m),
        ("max_height_diff_m", p.max_height_diff_m),
        ("obstacle_tau_s", p.obstacle_tau_s),
        ("obstacle_range_m", p.obstacle_range_m),
        ("cruise_altitude_m", p.cruise_altitude_m),
        ("climb_rate_mps", p.climb_rate_mps),
        ("heartbeat_hz", p.heartbeat_hz),
        ("sample_hz", p.sample_hz),
        ("command_hz", p.command_hz),
        ("heartbeat_max_age_s", p.heartbeat_max_age_s),
        ("gcs_silence_s", p.gcs_silence_s),
        ("arrival_radius_m", p.arrival_radius_m),
    ] {
        c.positive(&at.key(key), v);
    }
    c.non_negative(&at.key("margin_m"), p.margin_m);
    // The payload acts on samples: it cannot command or broadcast faster than it samples.
    if p.command_hz > p.sample_hz {
        c.fail(
            &at.key("command_hz"),
            format!(
                "command rate {} Hz exceeds the sample rate {} Hz",
                p.command_hz, p.sample_hz
            ),
        );
    }
    if p.heartbeat_hz > p.sample_hz {
        c.fail(
            &at.key("heartbeat_hz"),
            format!(
                "heartbeat rate {} Hz exceeds the sample rate {} Hz",
                p.heartbeat_hz, p.sample_hz
            ),
        );
    }
    // A neighbour first seen inside the planning distance can no longer be avoided.
    let planning = p.safe_distance_m + p.margin_m;
    if p.max_range_m.is_finite() && planning.is_finite() && p.max_range_m <= planning {
        c.fail(
            &at.key("max_range_m"),
            format!(
                "{} m must exceed safe_distance_m + margin_m = {planning} m",
                p.max_range_m
            ),
        );
    }
    // Entries must outlive the gap between two heartbeats, or every neighbour vanishes between them.
    if p.heartbeat_hz > 0.0
        && p.heartbeat_max_age_s > 0.0
        && p.heartbeat_max_age_s * p.heartbeat_hz < 1.0
    {
        c.fail(
            &at.key("heartbeat_max_age_s"),
            format!(
                "{} s is shorter than one heartbeat period ({} s)",
                p.heartbeat_max_age_s,
                1.0 / p.heartbeat_hz
            ),
        );
    }
}

fn check_plant(c: &mut Checker, p: &PlantOptions, at: &FieldPath) {
    if let Some(a) = p.accel_limit_mps2 {
        c.positive(&at.key("accel_limit_mps2"), a);
    }
    if let Some(l) = p.lag_s {
        c.non_negative(&at.key("lag_s"), l);
    }
    if !p.wind_mps.iter().all(|w| w.is_finite()) {
        c.fail(&at.key("wind_mps"), "components must be finite numbers");
    }
    c.non_negative(&at.key("gust_mps"), p.gust_mps);
    c.non_negative(&at.key("gps_noise_m"), p.gps_noise_m);
}

fn obstacle(c: &mut Checker, o: &FileObstacle, at: &FieldPath) -> Option<Obstacle> {
    match o.kind {
        ObstacleKind::Circle => {
            c.unused(at, "vertices", "a circle", &o.vertices);
            let center = c.needs(at, "center", "kind = \"circle\"", o.center);
            let radius_m = c.needs(at, "radius_m", "kind = \"circle\"", o.radius_m);
            let (center, radius_m) = (center?, radius_m?);
            let ok = c.point(&at.key("center"), center);
            let before = c.issues.len();
            c.positive(&at.key("radius_m"), radius_m);
            (ok && c.issues.len() == before).then_some(Obstacle::Circle { center, radius_m })
        }
        ObstacleKind::Polygon => {
            c.unused(at, "center", "a polygon", &o.center);
            c.unused(at, "radius_m", "a polygon", &o.radius_m);
            let vertices = c.needs(at, "vertices", "kind = \"polygon\"", o.vertices.clone())?;
            let vat = at.key("vertices");
            if !vertices
                .iter()
                .enumerate()
                .all(|(i, v)| c.point(&vat.index(i), *v))
            {
                return None;
            }
            if vertices.len() < 3 {
                c.fail(
                    &vat,
                    format!(
                        "a polygon needs at least 3 vertices, got {}",
                        vertices.len()
                    ),
                );
                return None;
            }
            let n = vertices.len();
            match geometry::polygon_defect(&vertices) {
                None => Some(Obstacle::Polygon { vertices }),
                Some(PolygonDefect::RepeatedVertex(i)) => {
                    c.fail(
                        &vat.index((i + 1) % n),
                        format!("vertex {} repeats vertex {i}", (i + 1) % n),
                    );
                    None
                }
                Some(PolygonDefect::Crossing(i, j)) => {
                    c.fail(
                        &vat,
                        format!(
                            "polygon is self-intersecting: edge {i}→{} meets edge {j}→{} (list the vertices in order around the outline)",
                            (i + 1) % n,
                            (j + 1) % n
                        ),
                    );
                    None
                }
                Some(PolygonDefect::ZeroArea) => {
                    c.fail(&vat, "polygon has no area (all vertices on one line)");
                    None
                }
            }
        }
    }
}

fn inside(p: [f64; 2], obstacles: &[Obstacle]) -> Option<usize> {
    obstacles.iter().position(|o| match o {
        Obstacle::Circle { center, radius_m } => geometry::in_circle(p, *center, *radius_m),
        Obstacle::Polygon { vertices } => geometry::in_polygon(p, vertices),
    })
}

fn check_uavs(c: &mut Checker, uavs: &[Uav], obstacles: &[Obstacle], params: &Params) {
    let root = FieldPath::root().key("uav");
    if uavs.is_empty() {
        c.fail(&root, "a scenario needs at least one [[uav]]");
    }
    let mut seen: HashMap<u32, usize> = HashMap::new();
    for (i, u) in uavs.iter().enumerate() {
        let at = root.index(i);
        if let Some(first) = seen.insert(u.id, i) {
            seen.insert(u.id, first);
            c.fail(
                &at.key("id"),
                format!("duplicate id {}: uav[{first}] has it too", u.id),
            );
        }
        if !(1..=3).contains(&u.priority) {
            c.fail(
                &at.key("priority"),
                format!("must be 1 (low), 2 or 3 (high), got {}", u.priority),
            );
        }
        if let Some(alt) = u.altitude_m {
            c.positive(&at.key("altitude_m"), alt);
        }
        if c.point(&at.key("start"), u.start)
            && let Some(k) = inside(u.start, obstacles)
        {
            c.fail(
                &at.key("start"),
                format!("UAV {} starts inside obstacle[{k}]", u.id),
            );
        }
        if u.route.is_empty() {
            c.fail(&at.key("route"), "needs at least one [x, y] point");
        } else if u.mode == RouteMode::Patrol && u.route.len() < 2 {
            c.fail(
                &at.key("route"),
                "a patrol needs at least 2 points (or use mode = \"goto\")",
            );
        }
        for (j, p) in u.route.iter().enumerate() {
            if c.point(&at.key("route").index(j), *p)
                && let Some(k) = inside(*p, obstacles)
            {
                c.fail(
                    &at.key("route").index(j),
                    format!("route point [{}, {}] is inside obstacle[{k}]", p[0], p[1]),
                );
            }
        }
        // Launch points closer than the safe distance are a violation at t = 0.
        if params.safe_distance_m.is_finite() {
            for (j, other) in uavs[..i].iter().enumerate() {
                let d = geometry::distance(u.start, other.start);
                if d < params.safe_distance_m {
                    c.fail(
                        &at.key("start"),
                        format!(
                            "UAV {} starts {d:.1} m from UAV {} (uav[{j}]), closer than safe_distance_m = {}",
                            u.id, other.id, params.safe_distance_m
                        ),
                    );
                }
            }
        }
    }
}

fn network(c: &mut Checker, n: &FileNetwork, ids: &HashMap<u32, usize>, at: &FieldPath) -> Network {
    c.probability(&at.key("loss"), n.loss);
    c.non_negative(&at.key("latency_ms"), n.latency_ms);
    c.non_negative(&at.key("jitter_ms"), n.jitter_ms);
    let kind = format!("{:?}", n.topology).to_lowercase();
    let what = format!("topology = \"{kind}\"");
    if n.topology != TopologyKind::Range {
        c.unused(at, "range_m", &what, &n.range_m);
    }
    if n.topology != TopologyKind::Tree {
        c.unused(at, "fanout", &what, &n.fanout);
    }
    if n.topology != TopologyKind::Explicit {
        c.unused(at, "edges", &what, &n.edges);
    }
    let topology = match n.topology {
        TopologyKind::Full => Topology::Full,
        TopologyKind::Ring => Topology::Ring,
        TopologyKind::Line => Topology::Line,
        TopologyKind::Range => {
            let range_m = c
                .needs(at, "range_m", "topology = \"range\"", n.range_m)
                .unwrap_or(1.0);
            c.positive(&at.key("range_m"), range_m);
            Topology::Range { range_m }
        }
        TopologyKind::Tree => {
            let fanout = c
                .needs(at, "fanout", "topology = \"tree\"", n.fanout)
                .unwrap_or(1);
            if fanout == 0 {
                c.fail(&at.key("fanout"), "must be at least 1");
            }
            Topology::Tree {
                fanout: fanout as usize,
            }
        }
        TopologyKind::Explicit => {
            let edges = c
                .needs(at, "edges", "topology = \"explicit\"", n.edges.clone())
                .unwrap_or_default();
            for (i, [a, b]) in edges.iter().enumerate() {
                let eat = at.key("edges").index(i);
                for id in [a, b] {
                    if !ids.contains_key(id) {
                        c.fail(&eat, format!("no [[uav]] has id {id}"));
                    }
                }
                if a == b {
                    c.fail(&eat, format!("a link from UAV {a} to itself"));
                }
            }
            Topology::Explicit {
                edges: edges.iter().map(|&[a, b]| (a, b)).collect(),
            }
        }
    };
    Network {
        topology,
        loss: n.loss,
        latency_ms: n.latency_ms,
        jitter_ms: n.jitter_ms,
    }
}

fn fault(
    c: &mut Checker,
    f: &FileFault,
    ids: &HashMap<u32, usize>,
    duration_s: f64,
    at: &FieldPath,
) -> Option<Fault> {
    let before = c.issues.len();
    let from_ok = c.finite(&at.key("from_s"), f.from_s);
    if from_ok && f.from_s < 0.0 {
        c.fail(&at.key("from_s"), format!("must be >= 0, got {}", f.from_s));
    }
    // Every kind but a crash is a window: it needs an end after its start.
    let to_s = if f.kind == FaultKind::PayloadCrash {
        c.unused(at, "to_s", "a payload crash (it does not end)", &f.to_s);
        f.from_s
    } else {
        let to_s = c
            .needs(at, "to_s", "a fault window", f.to_s)
            .unwrap_or(f64::NAN);
        let to_ok = f.to_s.is_some() && c.finite(&at.key("to_s"), to_s);
        if from_ok && to_ok && f.from_s >= to_s {
            c.fail(
                &at.key("to_s"),
                format!(
                    "the window ends ({to_s} s) before it starts ({} s)",
                    f.from_s
                ),
            );
        }
        to_s
    };
    if from_ok && duration_s.is_finite() && duration_s > 0.0 && f.from_s >= duration_s {
        c.fail(
            &at.key("from_s"),
            format!("starts at or after the end of the run (duration_s = {duration_s})"),
        );
    }
    let fault = match f.kind {
        FaultKind::Outage => {
            c.unused(at, "loss", "an outage", &f.loss);
            c.unused(at, "extra_ms", "an outage", &f.extra_ms);
            let uav = c.needs(at, "uav", "kind = \"outage\"", f.uav);
            if let Some(id) = uav
                && !ids.contains_key(&id)
            {
                c.fail(&at.key("uav"), format!("no [[uav]] has id {id}"));
            }
            uav.map(|uav| Fault::Outage {
                uav,
                from_s: f.from_s,
                to_s,
            })
        }
        FaultKind::Loss => {
            c.unused(
                at,
                "uav",
                "a loss window (it applies to every link)",
                &f.uav,
            );
            c.unused(at, "extra_ms", "a loss window", &f.extra_ms);
            let loss = c.needs(at, "loss", "kind = \"loss\"", f.loss);
            if let Some(l) = loss {
                c.probability(&at.key("loss"), l);
            }
            loss.map(|loss| Fault::Loss {
                from_s: f.from_s,
                to_s,
                loss,
            })
        }
        FaultKind::Latency => {
            c.unused(
                at,
                "uav",
                "a latency window (it applies to every link)",
                &f.uav,
            );
            c.unused(at, "loss", "a latency window", &f.loss);
            let extra = c.needs(at, "extra_ms", "kind = \"latency\"", f.extra_ms);
            if let Some(e) = extra {
                c.non_negative(&at.key("extra_ms"), e);
            }
            extra.map(|extra_ms| Fault::Latency {
                from_s: f.from_s,
                to_s,
                extra_ms,
            })
        }
        FaultKind::PayloadCrash => {
            c.unused(at, "loss", "a payload crash", &f.loss);
            c.unused(at, "extra_ms", "a payload crash", &f.extra_ms);
            let uav = c.needs(at, "uav", "kind = \"payload_crash\"", f.uav);
            if let Some(id) = uav
                && !ids.contains_key(&id)
            {
                c.fail(&at.key("uav"), format!("no [[uav]] has id {id}"));
            }
            uav.map(|uav| Fault::PayloadCrash {
                uav,
                at_s: f.from_s,
            })
        }
    };
    if c.issues.len() == before {
        fault
    } else {
        None
    }
}

fn check_gcs(c: &mut Checker, g: &GcsTimeline, duration_s: f64, at: &FieldPath) {
    let launch_ok = c.finite(&at.key("launch_at_s"), g.launch_at_s);
    if launch_ok && g.launch_at_s < 0.0 {
        c.fail(
            &at.key("launch_at_s"),
            format!("must be >= 0, got {}", g.launch_at_s),
        );
    }
    if launch_ok && duration_s.is_finite() && duration_s > 0.0 && g.launch_at_s >= duration_s {
        c.fail(
            &at.key("launch_at_s"),
            format!("is at or after the end of the run (duration_s = {duration_s})"),
        );
    }
    c.positive(&at.key("command_retry_s"), g.command_retry_s);
    let after_launch = |c: &mut Checker, key: &str, t: f64| {
        if c.finite(&at.key(key), t) && launch_ok && t <= g.launch_at_s {
            c.fail(
                &at.key(key),
                format!("{t} s is not after launch_at_s = {}", g.launch_at_s),
            );
        }
    };
    if let StartMission::AtS(t) = g.start_mission {
        after_launch(c, "start_mission", t);
    }
    if let Some(t) = g.recover_at_s {
        after_launch(c, "recover_at_s", t);
        if let StartMission::AtS(s) = g.start_mission
            && t <= s
        {
            c.fail(
                &at.key("recover_at_s"),
                format!("{t} s is not after start_mission = {s}"),
            );
        }
    }
    if g.recover_at_s.is_some() && g.recover_after_patrols.is_some() {
        c.fail(
            &at.key("recover_at_s"),
            "set recover_after_patrols or recover_at_s, not both",
        );
    }
    // With only goto UAVs, recover_after_patrols means "once every UAV has arrived".
    if g.recover_after_patrols == Some(0) {
        c.fail(&at.key("recover_after_patrols"), "must be at least 1");
    }
    if let Land::AtS(t) = g.land {
        after_launch(c, "land", t);
        if let Some(r) = g.recover_at_s
            && t <= r
        {
            c.fail(
                &at.key("land"),
                format!("{t} s is not after recover_at_s = {r}"),
            );
        }
    }
    // With no recovery option there is no landing either: the run ends at duration_s.
}

#[cfg(test)]
mod number_tests {
    use super::number;

    #[test]
    fn numbers_in_errors_stay_short() {
        assert_eq!(number(1e300), "1e300");
        assert_eq!(number(1e-300), "1e-300");
        assert_eq!(number(-2.5), "-2.5");
        assert_eq!(number(604_800.0), "604800");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(f64::NAN), "NaN");
    }
}
