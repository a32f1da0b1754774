//! The plots of a run (the paper's Figures 23 and 24), drawn from its recording.

use std::path::Path;

use crate::analysis::analyze;

/// Writes `flight_paths.{png,svg}` and `separation.{png,svg}` into `out` from the recording
/// `mcap`. A plot that cannot be drawn is reported and skipped: the verdict does not depend on it.
pub fn write_plots(out: &Path, scenario: &scenario::Scenario, mcap: &Path) {
    if let Err(e) = try_write_plots(out, scenario, mcap) {
        eprintln!("hil: plots not written: {e:#}");
    }
}

fn try_write_plots(out: &Path, scenario: &scenario::Scenario, mcap: &Path) -> anyhow::Result<()> {
    let read = record::read_file(mcap)?;
    let a = analyze(&read.messages, scenario, Vec::new());
    let tracks: Vec<plots::Track> = scenario
        .uavs
        .iter()
        .map(|u| plots::Track {
            id: u.id,
            points: a.tracks.get(&u.id).cloned().unwrap_or_default(),
            launch: u.start,
            waypoints: u.route.clone(),
        })
        .collect();
    let marks: Vec<plots::ObstacleViolationMark> = a
        .judgement
        .obstacle_violations
        .iter()
        .map(|o| plots::ObstacleViolationMark {
            id: o.uav,
            at: o.at,
            clearance_m: o.min_clearance_m,
            inside: o.inside,
        })
        .collect();
    let title = format!("{}: flight paths", scenario.name);
    plots::flight_paths(
        &plots::FlightPlot {
            title: &title,
            tracks: &tracks,
            obstacles: &scenario.obstacles,
            obstacle_violations: &marks,
            obstacle_clearance_m: Some(a.judgement.required_obstacle_clearance_m),
        },
        &out.join("flight_paths.png"),
        &out.join("flight_paths.svg"),
    )?;
    let series: Vec<plots::SeparationSeries> = a
        .pair_series
        .iter()
        .map(|(pair, points)| plots::SeparationSeries {
            pair: *pair,
            points: points.clone(),
        })
        .collect();
    if series.is_empty() {
        // One UAV, or none ever airborne at a common height: no pair to plot.
        return Ok(());
    }
    let title = format!("{}: horizontal separation of every pair", scenario.name);
    plots::separation(
        &plots::SeparationPlot {
            title: &title,
            series: &series,
            safe_distance_m: scenario.params.safe_distance_m,
            y_max_m: None,
        },
        &out.join("separation.png"),
        &out.join("separation.svg"),
    )?;
    Ok(())
}
