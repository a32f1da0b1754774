//! Writes both plots of a synthetic eight-UAV crossing patrol into a directory
//! (default `crates/plots/examples-out`): `cargo run -p plots --example crossing [DIR]`.

#[path = "../tests/common/mod.rs"]
mod common;

use plots::{FlightPlot, ObstacleViolationMark, SeparationPlot};
use std::path::PathBuf;

fn main() -> Result<(), plots::PlotError> {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples-out"));
    let (tracks, obstacles, series) =
        (common::tracks(), common::obstacles(), common::separations());
    // Made up, to show the marks: UAV 25600's lane passes 15 m from the circle obstacle's edge,
    // closer than a 20 m clearance; UAV 111 is put inside the square one.
    let violations = [
        ObstacleViolationMark {
            id: 25600,
            at: [120.0, 80.0],
            clearance_m: 15.0,
            inside: false,
        },
        ObstacleViolationMark {
            id: 111,
            at: [-135.0, 110.0],
            clearance_m: -10.0,
            inside: true,
        },
    ];
    let flight = FlightPlot {
        title: "Crossing patrol of eight UAVs (synthetic)",
        tracks: &tracks,
        obstacles: &obstacles,
        obstacle_violations: &violations,
        obstacle_clearance_m: Some(20.0),
    };
    plots::flight_paths(
        &flight,
        &dir.join("flight_paths.png"),
        &dir.join("flight_paths.svg"),
    )?;
    let sep = SeparationPlot {
        title: "Horizontal separation of every pair (synthetic)",
        series: &series,
        safe_distance_m: 15.0,
        y_max_m: None,
    };
    plots::separation(
        &sep,
        &dir.join("separation.png"),
        &dir.join("separation.svg"),
    )?;
    println!("wrote {}", dir.display());
    Ok(())
}
