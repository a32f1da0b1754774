//! Grid campaigns: the cartesian product of axes over a base scenario. An axis value is applied
//! by editing the base scenario's TOML (`to_toml` → `toml::Value` → set the dotted path →
//! serialise → `scenario::parse`), so the scenario crate's own validation judges every cell.

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::Value;
use toml::de::{DeTable, DeValue};

use super::error::CampaignError;
use super::model::{Axis, GridSpec};
use super::read::{self, Reader};
use super::seed;

/// The keys of a grid campaign besides name, description, kind and seed.
pub(crate) const KEYS: &[&str] = &["base", "seeds_per_cell", "axes", "fault"];

/// The parts of a scenario a grid may not vary: the campaign names and seeds runs itself.
/// Faults are lists of tables: a grid varies a field of one (`fault[0].from_s`), never the list.
const FORBIDDEN: &[&str] = &["name", "seed"];

/// Whether `path` names a field of one fault (`fault[2].uav`), the only way into the faults.
fn is_fault_field(path: &str) -> bool {
    path.strip_prefix("fault[")
        .and_then(|rest| rest.split_once("]."))
        .is_some_and(|(i, field)| i.parse::<usize>().is_ok() && !field.is_empty())
}

/// One step of an axis path.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// `network.loss` → [Key(network), Key(loss)]; `uav[2].priority` → [Key(uav), Index(2), …].
fn steps(path: &str) -> Result<Vec<Step>, String> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if key.is_empty() {
            return Err(format!("`{path}` is not a dotted scenario path"));
        }
        out.push(Step::Key(key.to_owned()));
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .filter(|_| rest.starts_with('['))
                .ok_or_else(|| format!("`{path}`: bad index in `{part}`"))?;
            let i = rest[1..close]
                .parse()
                .map_err(|_| format!("`{path}`: bad index in `{part}`"))?;
            out.push(Step::Index(i));
            rest = &rest[close + 1..];
        }
    }
    Ok(out)
}

/// Sets `path` in the scenario document; the key itself may be new (the scenario parser then
/// says whether it exists), the tables and arrays on the way must be there.
fn set(doc: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), String> {
    let steps = steps(path)?;
    let missing = |upto: usize| {
        let shown: Vec<String> = steps[..upto]
            .iter()
            .map(|s| match s {
                Step::Key(k) => format!(".{k}"),
                Step::Index(i) => format!("[{i}]"),
            })
            .collect();
        format!(
            "`{path}` is not a field of the scenario format (no `{}` in the base scenario)",
            shown.concat().trim_start_matches('.')
        )
    };
    let Some(Step::Key(first)) = steps.first() else {
        return Err(format!("`{path}` is not a dotted scenario path"));
    };
    if steps.len() == 1 {
        doc.insert(first.clone(), value);
        return Ok(());
    }
    let mut cur = doc.get_mut(first).ok_or_else(|| missing(1))?;
    for (n, step) in steps.iter().enumerate().skip(1) {
        let last = n + 1 == steps.len();
        cur = match (step, cur) {
            (Step::Key(k), toml::Value::Table(t)) => {
                if last {
                    t.insert(k.clone(), value);
                    return Ok(());
                }
                t.get_mut(k).ok_or_else(|| missing(n + 1))?
            }
            (Step::Index(i), toml::Value::Array(a)) => {
                let len = a.len();
                let item = a.get_mut(*i).ok_or_else(|| {
                    format!("`{path}`: index {i} is out of range (the base has {len})")
                })?;
                if last {
                    *item = value;
                    return Ok(());
                }
                item
            }
            _ => return Err(missing(n + 1)),
        };
    }
    *cur = value;
    Ok(())
}

/// Applies `values` (axis name → value) to `base` and has the scenario crate check the result.
fn apply(
    base: &toml::Table,
    values: &[(&str, &toml::Value)],
    source: &str,
) -> Result<scenario::Scenario, String> {
    let mut doc = base.clone();
    for (path, v) in values {
        set(&mut doc, path, (*v).clone())?;
    }
    let text = toml::to_string(&doc).map_err(|e| e.to_string())?;
    scenario::parse(source, &text).map_err(|e| {
        // The scenario's own field and message, without its (generated) line and column.
        e.iter()
            .map(|x| {
                if x.field.is_empty() {
                    x.message.clone()
                } else {
                    format!("{}: {}", x.field, x.message)
                }
            })
            .collect::<Vec<_>>()
            .join("; ")
    })
}

fn base_table(s: &scenario::Scenario) -> toml::Table {
    s.to_toml().parse::<toml::Table>().unwrap_or_default()
}

/// The grid's keys; `None` after an error.
pub(crate) fn read(r: &mut Reader<'_>, root: &DeTable<'_>, origin: &Path) -> Option<GridSpec> {
    let base_name = match root.get("base") {
        Some(_) => r.string(root, "base", "")?,
        None => {
            r.fail(
                0..0,
                "base",
                "missing field `base` (a built-in scenario name or a scenario file)",
            );
            return None;
        }
    };
    let base_span = root.get("base").map_or(0..0, |v| v.span());
    let base = match scenario::builtin(&base_name) {
        Some(s) => s,
        None => {
            let path = origin
                .parent()
                .map_or_else(|| Path::new(&base_name).to_owned(), |d| d.join(&base_name));
            match scenario::load(&path) {
                Ok(s) => s,
                Err(e) => {
                    let names = scenario::builtin_names().join(", ");
                    r.fail(
                        base_span,
                        "base",
                        format!("not a built-in scenario ({names}) nor a valid scenario file: {e}"),
                    );
                    return None;
                }
            }
        }
    };
    let base = with_campaign_faults(r, root, base)?;
    let seeds_per_cell = r.int(root, "seeds_per_cell", "", 1).unwrap_or(1) as u64;
    let base_doc = base_table(&base);
    let empty = DeTable::new();
    let axes_table = r.table(root, "axes", "").unwrap_or(&empty);
    let mut flat = Vec::new();
    flatten(axes_table, "", &mut flat);
    let mut axes = Vec::new();
    for (name, key_span, v) in flat {
        let field = read::join("axes", &name);
        if let Some(f) = FORBIDDEN.iter().find(|f| {
            name == **f || name.starts_with(&format!("{f}.")) || name.starts_with(&format!("{f}["))
        }) {
            r.fail(
                key_span.clone(),
                &field,
                format!("`{f}` cannot be a grid axis (the campaign sets names and seeds)"),
            );
            continue;
        }
        if (name == "fault" || name.starts_with("fault.") || name.starts_with("fault["))
            && !is_fault_field(&name)
        {
            r.fail(
                key_span.clone(),
                &field,
                "the faults are a list of tables: an axis varies a field of one, e.g. `fault[0].from_s`",
            );
            continue;
        }
        let DeValue::Array(items) = v.get_ref() else {
            r.fail(
                v.span(),
                &field,
                "an axis is a list of values, e.g. [0.0, 0.1, 0.3]",
            );
            continue;
        };
        if items.is_empty() {
            r.fail(v.span(), &field, "an axis needs at least one value");
            continue;
        }
        let mut values = Vec::new();
        let mut last_error = None;
        for (i, item) in items.iter().enumerate() {
            let at = format!("{field}[{i}]");
            let Some(value) = read::to_value(item.get_ref()) else {
                r.fail(item.span(), &at, "datetimes are not scenario values");
                continue;
            };
            // Each value alone on the base: errors point at the value that causes them.
            // A bad path fails every value alike: it is reported once.
            if let Err(m) = apply(&base_doc, &[(&name, &value)], "grid")
                && last_error.as_ref() != Some(&m)
            {
                r.fail(item.span(), &at, format!("axis `{name}`: {m}"));
                last_error = Some(m);
            }
            values.push(value);
        }
        let (line, column) = read::line_col(r.text(), key_span.start);
        axes.push(Axis {
            name,
            values,
            line,
            column,
        });
    }
    Some(GridSpec {
        base_name,
        base,
        seeds_per_cell,
        axes,
    })
}

/// The base scenario with the campaign's own `[[fault]]` tables after its faults (so a grid
/// can vary where and when a fault strikes a built-in scenario); the scenario crate checks the
/// result, and its complaint is reported at the campaign's `fault` key.
fn with_campaign_faults(
    r: &mut Reader<'_>,
    root: &DeTable<'_>,
    base: scenario::Scenario,
) -> Option<scenario::Scenario> {
    let Some(at) = root.get("fault").map(|v| v.span()) else {
        return Some(base);
    };
    let added = r
        .text()
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("fault"));
    let Some(toml::Value::Array(added)) = added else {
        r.fail(
            at,
            "fault",
            "faults are `[[fault]]` tables, as in a scenario file",
        );
        return None;
    };
    let mut doc = base_table(&base);
    let mut faults = match doc.remove("fault") {
        Some(toml::Value::Array(a)) => a,
        _ => Vec::new(),
    };
    faults.extend(added);
    doc.insert("fault".into(), toml::Value::Array(faults));
    match apply(&doc, &[], "grid") {
        Ok(s) => Some(s),
        Err(m) => {
            r.fail(
                at,
                "fault",
                format!("with the campaign's faults, the base scenario: {m}"),
            );
            None
        }
    }
}

/// `[axes]` with quoted dotted keys (`"network.loss" = [...]`) or nested tables
/// (`network.loss = [...]`, `[axes.network]`): every leaf as (dotted path, key span, value).
fn flatten<'a, 'i>(
    t: &'a DeTable<'i>,
    prefix: &str,
    out: &mut Vec<(String, std::ops::Range<usize>, &'a read::Val<'i>)>,
) {
    for (k, v) in read::entries(t) {
        let name = if prefix.is_empty() {
            k.get_ref().to_string()
        } else {
            format!("{prefix}.{}", k.get_ref())
        };
        match v.get_ref() {
            DeValue::Table(inner) => flatten(inner, &name, out),
            _ => out.push((name, k.span(), v)),
        }
    }
}

/// Run `k` of a grid campaign.
pub(crate) fn run(
    g: &GridSpec,
    campaign: &str,
    origin: &str,
    campaign_seed: u64,
    k: u64,
) -> Result<(scenario::Scenario, BTreeMap<String, Value>), CampaignError> {
    let mut cell = k / g.seeds_per_cell;
    // Mixed radix, the first axis slowest: decompose from the last.
    let mut picks = vec![0usize; g.axes.len()];
    for (i, a) in g.axes.iter().enumerate().rev() {
        let n = a.values.len() as u64;
        picks[i] = (cell % n) as usize;
        cell /= n;
    }
    let values: Vec<(&str, &toml::Value)> = g
        .axes
        .iter()
        .zip(&picks)
        .map(|(a, &p)| (a.name.as_str(), &a.values[p]))
        .collect();
    let name = format!("{campaign}-{k}");
    let mut s = apply(&base_table(&g.base), &values, &name).map_err(|m| {
        let first = g.axes.first();
        CampaignError {
            file: origin.to_owned(),
            line: first.map_or(0, |a| a.line),
            column: first.map_or(0, |a| a.column),
            field: "axes".into(),
            message: format!(
                "run {k} ({}): {m}",
                values
                    .iter()
                    .map(|(n, v)| format!("{n} = {v}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    })?;
    let cell_desc: Vec<String> = values.iter().map(|(n, v)| format!("{n} = {v}")).collect();
    s.description = format!(
        "Run {k} of campaign {campaign}: {} with {}.",
        g.base_name,
        if cell_desc.is_empty() {
            "no axes".to_owned()
        } else {
            cell_desc.join(", ")
        }
    );
    s.name = name;
    s.seed = seed::run_seed(campaign_seed, k);
    let params = values
        .iter()
        .map(|(n, v)| {
            (
                n.to_string(),
                serde_json::to_value(v).unwrap_or(Value::Null),
            )
        })
        .collect();
    Ok((s, params))
}
