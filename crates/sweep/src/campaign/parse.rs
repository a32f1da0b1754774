//! Campaign text → [`Campaign`]: the top-level keys and the random generator's tables. The
//! grid's own keys are read in `grid.rs`.

use std::path::Path;

use serde::Deserialize;
use toml::de::{DeTable, DeValue};

use super::error::{CampaignError, CampaignErrors};
use super::layout::needed_area;
use super::model::{
    CampaignKind, Duration, Layout, NetworkSpec, ObstacleShape, ObstacleSpec, PlantSpec,
    RandomSpec, Range, UavSpec,
};
use super::read::{self, Reader, non_negative, positive, share};
use super::{Campaign, grid};

const COMMON: &[&str] = &["name", "description", "kind", "seed"];
const RANDOM: &[&str] = &[
    "runs",
    "duration_s",
    "duration_factor",
    "max_duration_s",
    "uavs",
    "obstacles",
    "network",
    "plant",
    "params",
];

/// Parses a campaign; `origin` names the file in errors and anchors a grid's relative `base`.
pub(crate) fn parse(text: &str, origin: &Path) -> Result<Campaign, CampaignErrors> {
    let file = origin.display().to_string();
    let mut r = Reader::new(&file, text);
    let (doc, syntax) = DeTable::parse_recoverable(text);
    if !syntax.is_empty() {
        for e in &syntax {
            let span = e.span().unwrap_or(0..0);
            r.fail(span, "", e.message().trim_end().to_owned());
        }
        return Err(CampaignErrors(r.into_errors()));
    }
    let root = doc.get_ref();
    let kind = r.string(root, "kind", "");
    let name = r.string(root, "name", "");
    let description = r.string(root, "description", "").unwrap_or_default();
    let seed = r.seed(root, "seed", "").unwrap_or(0);
    if root.get("name").is_none() {
        r.fail(0..0, "name", "missing field `name`");
    } else if name.as_deref().is_some_and(|n| n.trim().is_empty()) {
        r.fail(
            root.get("name").map_or(0..0, |v| v.span()),
            "name",
            "must not be empty",
        );
    }
    let spec = match kind.as_deref() {
        Some("random") => {
            let allowed: Vec<&str> = COMMON.iter().chain(RANDOM).copied().collect();
            r.known_keys(root, "", &allowed);
            random(&mut r, root).map(|(runs, spec)| (runs, CampaignKind::Random(spec)))
        }
        Some("grid") => {
            let allowed: Vec<&str> = COMMON.iter().chain(grid::KEYS).copied().collect();
            for (k, _) in read::entries(root) {
                if k.get_ref() == "runs" {
                    r.fail(
                        k.span(),
                        "runs",
                        "a grid campaign has cells × seeds_per_cell runs; remove `runs`",
                    );
                }
            }
            let allowed: Vec<&str> = allowed.into_iter().chain(["runs"]).collect();
            r.known_keys(root, "", &allowed);
            grid::read(&mut r, root, origin).map(|spec| {
                let runs = spec.cells() * spec.seeds_per_cell;
                (runs, CampaignKind::Grid(spec))
            })
        }
        Some(other) => {
            let span = root.get("kind").map_or(0..0, |v| v.span());
            r.fail(
                span,
                "kind",
                format!("unknown value \"{other}\", expected \"random\" or \"grid\""),
            );
            None
        }
        None => {
            if root.get("kind").is_none() {
                r.fail(
                    0..0,
                    "kind",
                    "missing field `kind` (\"random\" or \"grid\")",
                );
            }
            None
        }
    };
    match (spec, name) {
        (Some((runs, kind)), Some(name)) if !r.has_errors() => {
            let campaign = Campaign {
                name,
                description,
                runs,
                seed,
                kind,
                origin: file.clone(),
                source: text.to_owned(),
            };
            // Run 0 is generated once here, so that parameters the scenario crate rejects are
            // reported when the campaign is read, not in the middle of a sweep.
            if campaign.runs > 0 {
                campaign.run(0).map_err(|e| {
                    let at = root.get("params").map_or(0, |v| v.span().start);
                    let mut located = r.error(at, "", e.message.clone());
                    if matches!(campaign.kind, CampaignKind::Random(_)) && at > 0 {
                        located.field = "params".into();
                    }
                    CampaignErrors(vec![if e.line > 0 { e } else { located }])
                })?;
            }
            Ok(campaign)
        }
        _ => {
            let errors = r.into_errors();
            if errors.is_empty() {
                Err(CampaignErrors(vec![CampaignError {
                    file,
                    line: 0,
                    column: 0,
                    field: String::new(),
                    message: "not a campaign".into(),
                }]))
            } else {
                Err(CampaignErrors(errors))
            }
        }
    }
}

/// The keys of a random campaign; `None` after an error.
fn random(r: &mut Reader<'_>, root: &DeTable<'_>) -> Option<(u64, RandomSpec)> {
    let runs = match root.get("runs") {
        Some(_) => r.int(root, "runs", "", 0).map(|v| v as u64),
        None => {
            r.fail(
                0..0,
                "runs",
                "missing field `runs` (how many runs the campaign has)",
            );
            None
        }
    };
    let fixed = r.number(root, "duration_s", "", positive);
    let factor = r.number(root, "duration_factor", "", |v| {
        if v >= 1.0 {
            Ok(())
        } else {
            Err(format!(
                "must be >= 1 (a run must outlast the flights), got {v}"
            ))
        }
    });
    let max_s = r.number(root, "max_duration_s", "", positive);
    if let (Some(_), Some(v)) = (fixed, root.get("duration_factor")) {
        r.fail(
            v.span(),
            "duration_factor",
            "set duration_s or duration_factor, not both",
        );
    }
    let duration = match fixed {
        Some(d) => Duration::Fixed(d),
        None => Duration::Factor {
            factor: factor.unwrap_or(3.0),
            max_s: max_s.unwrap_or(3600.0),
        },
    };
    let empty = DeTable::new();
    let params = params(r, root);

    let t = r.table(root, "uavs", "").unwrap_or(&empty);
    let p = "uavs";
    r.known_keys(
        t,
        p,
        &[
            "count",
            "layout",
            "area_m",
            "min_spacing_m",
            "patrol_share",
            "patrol_cycles",
            "priorities",
            "variant",
            "cruise_altitude_m",
        ],
    );
    let all_layouts: Vec<&str> = Layout::ALL.iter().map(|l| l.name()).collect();
    let count = r.irange(t, "count", p, 1).unwrap_or(Range::fixed(8));
    let layout: Vec<Layout> = r
        .choices(t, "layout", p, &all_layouts)
        .map(|v| v.iter().filter_map(|n| Layout::from_name(n)).collect())
        .unwrap_or_else(|| Layout::ALL.to_vec());
    let area_m = r
        .frange(t, "area_m", p, positive)
        .unwrap_or(Range::fixed(400.0));
    let min_spacing_m = r.number(t, "min_spacing_m", p, positive).unwrap_or(20.0);
    let patrol_share = r.number(t, "patrol_share", p, share).unwrap_or(0.0);
    let patrol_cycles = r.int(t, "patrol_cycles", p, 1).unwrap_or(1).min(1000) as u32;
    let priorities = r.irange(t, "priorities", p, 1).unwrap_or(Range::fixed(2));
    if priorities.hi > 3 {
        r.fail(
            t.get("priorities").map_or(0..0, |v| v.span()),
            "uavs.priorities",
            format!("priorities are 1 (low) ..= 3 (high), got {}", priorities.hi),
        );
    }
    let variant = r
        .choices(t, "variant", p, &["vo", "rvo", "orca"])
        .map(|v| {
            v.iter()
                .map(|n| match n.as_str() {
                    "rvo" => scenario::Variant::Rvo,
                    "orca" => scenario::Variant::Orca,
                    _ => scenario::Variant::Vo,
                })
                .collect()
        })
        .unwrap_or_else(|| vec![params.variant]);
    let cruise_altitude_m = r
        .frange(t, "cruise_altitude_m", p, positive)
        .unwrap_or(Range::fixed(params.cruise_altitude_m));
    if min_spacing_m < params.safe_distance_m {
        r.fail(
            t.get("min_spacing_m").map_or(0..0, |v| v.span()),
            "uavs.min_spacing_m",
            format!(
                "{min_spacing_m} m is below params.safe_distance_m = {} m (starts that close are a violation at t = 0)",
                params.safe_distance_m
            ),
        );
    }
    // Every layout must fit the largest swarm at the largest spacing in the largest area.
    for l in &layout {
        let needed = needed_area(*l, count.hi as usize, min_spacing_m);
        if needed > area_m.hi {
            r.fail(
                t.get("area_m").map_or(0..0, |v| v.span()),
                "uavs.area_m",
                format!(
                    "the {} layout needs a side of at least {needed:.0} m for {} UAVs {min_spacing_m} m apart, but area_m is at most {} m",
                    l.name(),
                    count.hi,
                    area_m.hi
                ),
            );
        }
    }
    let uavs = UavSpec {
        count,
        layout,
        area_m,
        min_spacing_m,
        patrol_share,
        patrol_cycles,
        priorities,
        variant,
        cruise_altitude_m,
    };

    let t = r.table(root, "obstacles", "").unwrap_or(&empty);
    let p = "obstacles";
    r.known_keys(t, p, &["count", "kinds", "size_m"]);
    let all_shapes: Vec<&str> = ObstacleShape::ALL.iter().map(|s| s.name()).collect();
    let obstacles = ObstacleSpec {
        count: r.irange(t, "count", p, 0).unwrap_or(Range::fixed(0)),
        kinds: r
            .choices(t, "kinds", p, &all_shapes)
            .map(|v| {
                v.iter()
                    .filter_map(|n| ObstacleShape::from_name(n))
                    .collect()
            })
            .unwrap_or_else(|| ObstacleShape::ALL.to_vec()),
        size_m: r
            .frange(t, "size_m", p, |v| {
                if v >= 2.0 {
                    Ok(())
                } else {
                    Err(format!("must be >= 2 m, got {v}"))
                }
            })
            .unwrap_or(Range { lo: 20.0, hi: 60.0 }),
    };

    let t = r.table(root, "network", "").unwrap_or(&empty);
    let p = "network";
    r.known_keys(
        t,
        p,
        &[
            "heartbeat_hz",
            "loss",
            "latency_ms",
            "jitter_ms",
            "topology",
            "range_m",
            "outages",
        ],
    );
    let heartbeat_hz = r
        .frange(t, "heartbeat_hz", p, positive)
        .unwrap_or(Range::fixed(params.heartbeat_hz));
    if heartbeat_hz.hi > params.sample_hz {
        r.fail(
            t.get("heartbeat_hz").map_or(0..0, |v| v.span()),
            "network.heartbeat_hz",
            format!(
                "{} Hz exceeds params.sample_hz = {} Hz",
                heartbeat_hz.hi, params.sample_hz
            ),
        );
    }
    let o = r.table(t, "outages", p).unwrap_or(&empty);
    let op = "network.outages";
    r.known_keys(o, op, &["count", "length_s"]);
    let network = NetworkSpec {
        heartbeat_hz,
        loss: r.frange(t, "loss", p, share).unwrap_or(Range::fixed(0.0)),
        latency_ms: r
            .frange(t, "latency_ms", p, non_negative)
            .unwrap_or(Range::fixed(5.0)),
        jitter_ms: r
            .frange(t, "jitter_ms", p, non_negative)
            .unwrap_or(Range::fixed(0.0)),
        topology: r
            .choices(t, "topology", p, &["full", "range"])
            .unwrap_or_else(|| vec!["full".into()]),
        range_m: r
            .frange(t, "range_m", p, positive)
            .unwrap_or(Range::fixed(150.0)),
        outage_count: r.irange(o, "count", op, 0).unwrap_or(Range::fixed(0)),
        outage_length_s: r
            .frange(o, "length_s", op, positive)
            .unwrap_or(Range::fixed(2.0)),
    };

    let t = r.table(root, "plant", "").unwrap_or(&empty);
    let p = "plant";
    r.known_keys(
        t,
        p,
        &[
            "realism_share",
            "accel_limit_mps2",
            "lag_s",
            "gps_noise_m",
            "wind_share",
            "wind_mps",
            "gust_mps",
        ],
    );
    let plant = PlantSpec {
        realism_share: r.number(t, "realism_share", p, share).unwrap_or(0.0),
        accel_limit_mps2: r
            .frange(t, "accel_limit_mps2", p, positive)
            .unwrap_or(Range { lo: 2.0, hi: 5.0 }),
        lag_s: r
            .frange(t, "lag_s", p, non_negative)
            .unwrap_or(Range { lo: 0.0, hi: 0.5 }),
        gps_noise_m: r
            .frange(t, "gps_noise_m", p, non_negative)
            .unwrap_or(Range { lo: 0.0, hi: 2.0 }),
        wind_share: r.number(t, "wind_share", p, share).unwrap_or(0.0),
        wind_mps: r
            .frange(t, "wind_mps", p, non_negative)
            .unwrap_or(Range { lo: 0.0, hi: 3.0 }),
        gust_mps: r
            .frange(t, "gust_mps", p, non_negative)
            .unwrap_or(Range { lo: 0.0, hi: 1.0 }),
    };
    let spec = RandomSpec {
        duration,
        uavs,
        obstacles,
        network,
        plant,
        params,
    };
    Some((runs?, spec))
}

/// `[params]`: scenario parameters, as in a scenario file.
fn params(r: &mut Reader<'_>, root: &DeTable<'_>) -> scenario::Params {
    let Some(v) = root.get("params") else {
        return scenario::Params::default();
    };
    let DeValue::Table(_) = v.get_ref() else {
        r.table(root, "params", "");
        return scenario::Params::default();
    };
    if let (DeValue::Table(t), Ok(toml::Value::Table(defaults))) = (
        v.get_ref(),
        toml::Value::try_from(scenario::Params::default()),
    ) {
        let keys: Vec<&str> = defaults.keys().map(String::as_str).collect();
        let before = r.error_count();
        r.known_keys(t, "params", &keys);
        if r.error_count() > before {
            return scenario::Params::default();
        }
    }
    let value = read::to_value(v.get_ref()).unwrap_or(toml::Value::Table(toml::Table::new()));
    match scenario::Params::deserialize(value) {
        Ok(p) => p,
        Err(e) => {
            // toml::Value carries no spans: the error names the table, and the message the key.
            r.fail(v.span(), "params", e.message().trim_end().to_owned());
            scenario::Params::default()
        }
    }
}
