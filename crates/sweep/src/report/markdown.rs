//! `report.md`: the headline, the failures by class, the axis tables, the worst cases and the
//! plots.

use std::fmt::Write;

use super::axes::{self, label};
use super::plot::{PLOTS_DIR, plot_names};
use super::{Rate, Report, WorstCase};

fn opt(v: Option<f64>, unit: &str) -> String {
    v.map_or_else(|| "–".to_string(), |x| format!("{x:.2}{unit}"))
}

fn pct(r: &Rate) -> String {
    r.display()
}

/// Markdown table cells may not contain `|` or line breaks.
fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

fn worst_table(out: &mut String, title: &str, cases: &[WorstCase]) {
    if cases.is_empty() {
        return;
    }
    let _ = writeln!(out, "### {title}\n");
    let _ = writeln!(
        out,
        "| run | verdict | classes | min sep (m) | min clearance (m) | violations (pair / obstacle / inside) | incomplete | params |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|");
    for c in cases {
        let incomplete: Vec<String> = c
            .incomplete
            .iter()
            .filter(|(_, n)| **n > 0)
            .map(|(k, n)| format!("{k} {n}"))
            .collect();
        let params: Vec<String> = c
            .params
            .iter()
            .map(|(k, v)| format!("{k}={}", label(v)))
            .collect();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} / {} / {} | {} | {} |",
            c.index,
            cell(&c.verdict),
            cell(&c.failure_classes.join(", ")),
            opt(c.min_separation_m, ""),
            opt(c.min_obstacle_clearance_m, ""),
            c.violations,
            c.obstacle_violations,
            c.obstacle_intrusions,
            cell(&incomplete.join(", ")),
            cell(&params.join(" ")),
        );
    }
    let _ = writeln!(out, "\nRe-run and replay:\n\n```sh");
    for c in cases {
        let _ = writeln!(out, "{}", c.commands.join(" && "));
    }
    let _ = writeln!(out, "```\n");
}

/// The report as a short Markdown page (`report.md`).
///
/// The re-run commands keep [`super::DIR_PLACEHOLDER`]; the plots are linked as
/// `plots/<name>.png` (see [`PLOTS_DIR`]).
pub fn markdown(report: &Report) -> String {
    let mut out = String::new();
    let c = &report.counts;
    let r = &report.rates;
    let i = &report.intensities;
    let _ = writeln!(out, "# Campaign report: {}\n", report.campaign);
    let _ = writeln!(
        out,
        "{} runs: {} PASS, {} FAIL, {} CRASH{}; {} UAVs, {:.2} UAV-hours.\n",
        c.runs,
        c.pass,
        c.fail,
        c.crash,
        if c.other_verdict > 0 {
            format!(", {} other", c.other_verdict)
        } else {
            String::new()
        },
        c.uavs,
        c.uav_hours
    );
    let _ = writeln!(out, "**Pass rate: {}**\n", pct(&r.pass));
    let _ = writeln!(
        out,
        "Rates are runs with the property, with 95 % Wilson score intervals; all but pass and crash \
         are over the {} judged (non-CRASH) runs.\n",
        c.judged_runs
    );
    let _ = writeln!(
        out,
        "| runs with | rate [95 % CI] (count/runs) |\n|---|---|"
    );
    for (name, rate) in [
        ("a separation violation", &r.separation),
        ("an obstacle violation", &r.obstacle),
        ("an obstacle intrusion", &r.intrusion),
        ("an incomplete UAV", &r.incomplete),
        ("an unexpected event", &r.event),
        ("a crash", &r.crash),
    ] {
        let _ = writeln!(out, "| {name} | {} |", pct(rate));
    }
    let _ = writeln!(
        out,
        "\n| violations | per run [95 % CI] | per UAV-hour [95 % CI] | total |\n|---|---|---|---|"
    );
    let _ = writeln!(
        out,
        "| separation (pair) | {} | {} | {} |",
        i.pair_per_run.display(),
        i.pair_per_uav_hour.display(),
        i.pair_per_run.count
    );
    let _ = writeln!(
        out,
        "| obstacle | {} | {} | {} |",
        i.obstacle_per_run.display(),
        i.obstacle_per_uav_hour.display(),
        i.obstacle_per_run.count
    );
    let _ = writeln!(
        out,
        "\nIntervals of violation counts are exact Poisson (Garwood) ones: violations cluster \
         within runs, so read them as optimistic.\n"
    );
    let ms = &report.min_separation_m;
    let _ = writeln!(
        out,
        "Minimum separation over runs: min {}, median {}, max {} (safe distance {}, {}). \
         Mean time ratio of finished UAVs: {} ({} UAVs).\n",
        opt(ms.min, " m"),
        opt(ms.median, " m"),
        opt(ms.max, " m"),
        opt(report.safe_distance_m, " m"),
        report.safe_distance_source,
        opt(report.time_ratio.mean, ""),
        report.time_ratio.finished_uavs
    );
    if !report.incomplete_by_reason.is_empty() {
        let parts: Vec<String> = report
            .incomplete_by_reason
            .iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect();
        let _ = writeln!(out, "Incomplete UAVs by reason: {}.\n", parts.join(", "));
    }
    if !report.events_by_kind.is_empty() {
        let parts: Vec<String> = report
            .events_by_kind
            .iter()
            .map(|(k, v)| {
                let runs = report.event_runs_by_kind.get(k).copied().unwrap_or(0);
                format!("{k} {v} (in {runs} runs)")
            })
            .collect();
        let _ = writeln!(out, "Events by kind: {}.\n", parts.join(", "));
    }

    let _ = writeln!(out, "## Failures by class\n");
    if report.failures.sets.is_empty() {
        let _ = writeln!(out, "No failed run.\n");
    } else {
        let _ = writeln!(
            out,
            "| classes | runs [95 % CI] | example runs |\n|---|---|---|"
        );
        for s in &report.failures.sets {
            let ex: Vec<String> = s.examples.iter().map(u64::to_string).collect();
            let name = if s.classes.is_empty() {
                "(none)".to_string()
            } else {
                s.classes.join(" + ")
            };
            let _ = writeln!(
                out,
                "| {} | {} | {} |",
                cell(&name),
                pct(&s.runs),
                ex.join(", ")
            );
        }
        let _ = writeln!(out);
    }

    if !report.breakdown.is_empty() {
        let _ = writeln!(out, "## By axis\n");
        let _ = writeln!(
            out,
            "Failure rate (not PASS) and the rate of each class per bin, 95 % Wilson intervals.\n"
        );
    }
    for b in &report.breakdown {
        let kind = match (b.kind, b.binning) {
            (axes::AxisKind::Categorical, _) => "categorical".to_string(),
            (_, axes::Binning::Values) => "numeric, one bin per value".to_string(),
            (_, axes::Binning::EqualWidth) => {
                format!("numeric, {} equal-width bins", axes::NUMERIC_BINS)
            }
        };
        let _ = writeln!(out, "### {} ({kind})\n", b.axis);
        let classes = &report.failures.classes;
        let mut head = format!("| {} | runs | failure |", cell(&b.axis));
        let mut rule = "|---|---|---|".to_string();
        for c in classes {
            let _ = write!(head, " {} |", cell(c));
            rule.push_str("---|");
        }
        let _ = writeln!(out, "{head}\n{rule}");
        for bin in &b.bins {
            let mut row = format!(
                "| {} | {} | {} |",
                cell(&bin.label),
                bin.runs,
                pct(&bin.failure)
            );
            for c in classes {
                let v = bin.classes.get(c).map(pct).unwrap_or_default();
                let _ = write!(row, " {v} |");
            }
            let _ = writeln!(out, "{row}");
        }
        let _ = writeln!(out);
    }

    if let Some(h) = report.grid.as_ref().and_then(axes::heat) {
        let _ = writeln!(
            out,
            "## Grid: failure rate over {} × {}\n",
            h.x.0,
            if h.y.0.is_empty() { "–" } else { &h.y.0 }
        );
        let mut head = format!("| {} \\ {} |", cell(&h.y.0), cell(&h.x.0));
        let mut rule = "|---|".to_string();
        for v in &h.x.1 {
            let _ = write!(head, " {} |", cell(&label(v)));
            rule.push_str("---|");
        }
        let _ = writeln!(out, "{head}\n{rule}");
        for (iy, row) in h.rates.iter().enumerate() {
            let mut line = format!(
                "| {} |",
                cell(&h.y.1.get(iy).map(label).unwrap_or_default())
            );
            for rate in row {
                let v = match rate.rate {
                    Some(x) => format!("{:.0} % ({}/{})", 100.0 * x, rate.count, rate.total),
                    None => "–".to_string(),
                };
                let _ = write!(line, " {v} |");
            }
            let _ = writeln!(out, "{line}");
        }
        let _ = writeln!(
            out,
            "\n{} cells over all {} axes in `report.json` (`grid`).\n",
            report.grid.as_ref().map_or(0, |g| g.cells.len()),
            report.grid.as_ref().map_or(0, |g| g.axes.len())
        );
    }

    let w = &report.worst;
    if !(w.min_separation.is_empty()
        && w.obstacle_clearance.is_empty()
        && w.incomplete.is_empty()
        && w.crashes.is_empty())
    {
        let _ = writeln!(
            out,
            "## Worst cases\n\n`{}` is the sweep's output directory.\n",
            report.dir_placeholder
        );
    }
    worst_table(&mut out, "Lowest minimum separation", &w.min_separation);
    worst_table(&mut out, "Lowest obstacle clearance", &w.obstacle_clearance);
    worst_table(&mut out, "Incomplete runs", &w.incomplete);
    worst_table(&mut out, "Crashes", &w.crashes);

    let _ = writeln!(out, "## Plots\n");
    for name in plot_names(report) {
        let _ = writeln!(
            out,
            "- [{name}]({PLOTS_DIR}/{name}.png) ([SVG]({PLOTS_DIR}/{name}.svg))"
        );
    }
    out
}
