//! Both plots of a synthetic eight-UAV crossing, written to a temporary directory and inspected.

mod common;
mod support;

use plots::{FlightPlot, Obstacle2d, PlotError, SeparationPlot, SeparationSeries, Track};
use support::{Image, TempDir, check_svg, has_text, has_text_starting, has_y_tick};

const OBSTACLE_GREY: (u8, u8, u8) = (211, 211, 211);
const SAFE_RED: (u8, u8, u8) = (230, 0, 0);

#[test]
fn flight_paths_of_the_crossing() {
    let dir = TempDir::new("flight");
    let (tracks, obstacles) = (common::tracks(), common::obstacles());
    let plot = FlightPlot {
        title: "crossing",
        tracks: &tracks,
        obstacles: &obstacles,
    };
    let (png, svg) = (dir.0.join("paths.png"), dir.0.join("paths.svg"));
    plots::flight_paths(&plot, &png, &svg).unwrap();

    let img = Image::load(&std::fs::read(&png).unwrap());
    // Every UAV's colour is on the image (tab10 blue = first track, grey = eighth).
    for c in [(31, 119, 180), (255, 127, 14), (127, 127, 127)] {
        assert!(
            img.find(c, 0, img.w, 0, img.h).0 > 200,
            "colour {c:?} drawn"
        );
    }
    // The circle obstacle (upper right quadrant, alone there) is round: equal axis scaling.
    let (n, bb) = img.find(OBSTACLE_GREY, img.w / 2, img.w - 220, 60, img.h / 2);
    assert!(n > 500, "circle filled ({n} px)");
    let (w, h) = (bb[1] - bb[0], bb[3] - bb[2]);
    assert!(w.abs_diff(h) <= 2, "circle is {w} x {h} px");

    let svg = std::fs::read_to_string(&svg).unwrap();
    check_svg(&svg);
    for label in [
        "crossing",
        "East (m)",
        "North (m)",
        "launch / landing",
        "waypoint",
        "obstacle",
    ] {
        assert!(has_text(&svg, label), "SVG has {label:?}");
    }
    for t in &tracks {
        assert!(
            has_text(&svg, &format!("UAV {}", t.id)),
            "legend has UAV {}",
            t.id
        );
    }
}

fn crossing_separation(y_max_m: Option<f64>) -> (Vec<SeparationSeries>, plots::Rendered) {
    let series = common::separations();
    assert_eq!(series.len(), 28);
    let plot = SeparationPlot {
        title: "separation",
        series: &series,
        safe_distance_m: 15.0,
        y_max_m,
    };
    let r = plots::render_separation(&plot).unwrap();
    (series, r)
}

#[test]
fn separation_of_the_crossing() {
    let dir = TempDir::new("separation");
    let series = common::separations();
    let plot = SeparationPlot {
        title: "separation",
        series: &series,
        safe_distance_m: 15.0,
        y_max_m: None,
    };
    let (png, svg) = (dir.0.join("sep.png"), dir.0.join("sep.svg"));
    plots::separation(&plot, &png, &svg).unwrap();

    let img = Image::load(&std::fs::read(&png).unwrap());
    // The dashed safe line: one row (two for its 2 px width) with red over most of the width.
    let rows: Vec<usize> = (0..img.h)
        .map(|y| img.find(SAFE_RED, 0, img.w, y, y + 1).0)
        .collect();
    let full = rows.iter().filter(|&&n| n > img.w / 3).count();
    assert!((1..=3).contains(&full), "{full} rows of dashed red line");
    // It sits low: 15 m on a 150 m axis.
    let y = rows.iter().position(|&n| n > img.w / 3).unwrap();
    assert!(y > img.h * 3 / 4, "safe line at row {y}");

    let svg = std::fs::read_to_string(&svg).unwrap();
    check_svg(&svg);
    for label in [
        "time (s)",
        "horizontal separation (m)",
        "safe distance 15 m",
        "other pairs (22)",
    ] {
        assert!(has_text(&svg, label), "SVG has {label:?}");
    }
    // The closest pair and every pair below 15 m are labelled with their ids.
    let min = |s: &SeparationSeries| s.points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let closest = series
        .iter()
        .min_by(|a, b| min(a).total_cmp(&min(b)))
        .unwrap();
    let name = |s: &SeparationSeries| format!("{}\u{2013}{}", s.pair.0, s.pair.1);
    assert!(has_text_starting(
        &svg,
        &format!("{} closest: {:.1} m", name(closest), min(closest))
    ));
    let below: Vec<&SeparationSeries> = series.iter().filter(|s| min(s) < 15.0).collect();
    assert!(below.len() >= 2, "the synthetic crossing has close calls");
    for s in below.iter().filter(|s| s.pair != closest.pair) {
        assert!(
            has_text_starting(&svg, &format!("{} below safe", name(s))),
            "{} labelled",
            name(s)
        );
    }
    // Pairs that stayed clear are not labelled one by one.
    let clear = series.iter().find(|s| min(s) > 30.0).unwrap();
    assert!(!has_text_starting(&svg, &name(clear)));
}

#[test]
fn separation_is_clipped_at_y_max() {
    let (_, r) = crossing_separation(Some(50.0));
    let img = Image::load(&r.png);
    // Above the plot frame there is only the (black on white, so grey) title: no curve leaks out.
    let coloured = (0..img.w)
        .flat_map(|x| (0..55).map(move |y| (x, y)))
        .filter(|&(x, y)| {
            let (r, g, b) = img.px(x, y);
            r.max(g).max(b) - r.min(g).min(b) > 30
        })
        .count();
    assert_eq!(coloured, 0, "coloured pixels above the frame");
    assert!(has_y_tick(&r.svg, "50"), "y axis reaches 50 m");
    assert!(!has_y_tick(&r.svg, "60"), "y axis stops at 50 m");
}

#[test]
fn default_clip_keeps_close_approaches_readable() {
    let (_, r) = crossing_separation(None);
    assert!(
        has_y_tick(&r.svg, "140") && !has_y_tick(&r.svg, "160"),
        "auto top at 150 m"
    );
    // Data below the clip: the axis follows the data instead.
    let low = [SeparationSeries {
        pair: (1, 2),
        points: vec![(0.0, 40.0), (10.0, 20.0), (20.0, 60.0)],
    }];
    let plot = SeparationPlot {
        title: "",
        series: &low,
        safe_distance_m: 15.0,
        y_max_m: None,
    };
    let svg = plots::render_separation(&plot).unwrap().svg;
    assert!(
        has_y_tick(&svg, "60") && !has_y_tick(&svg, "70"),
        "axis follows the data"
    );
}

#[test]
fn empty_input_is_an_error_not_a_panic() {
    let none = FlightPlot {
        title: "",
        tracks: &[],
        obstacles: &[],
    };
    assert!(matches!(
        plots::render_flight_paths(&none),
        Err(PlotError::Empty(_))
    ));
    let nan = [Track {
        id: 1,
        points: vec![[f64::NAN, 0.0]; 3],
        launch: [f64::INFINITY, 0.0],
        waypoints: vec![],
    }];
    let bad_obstacle = [Obstacle2d::Circle {
        center: [0.0, 0.0],
        radius_m: f64::NAN,
    }];
    let plot = FlightPlot {
        title: "",
        tracks: &nan,
        obstacles: &bad_obstacle,
    };
    assert!(matches!(
        plots::render_flight_paths(&plot),
        Err(PlotError::Empty(_))
    ));

    let sep = SeparationPlot {
        title: "",
        series: &[],
        safe_distance_m: 15.0,
        y_max_m: None,
    };
    assert!(matches!(
        plots::render_separation(&sep),
        Err(PlotError::Empty(_))
    ));
    let nan = [SeparationSeries {
        pair: (1, 2),
        points: vec![(f64::NAN, 1.0), (1.0, f64::NAN)],
    }];
    let sep = SeparationPlot {
        title: "",
        series: &nan,
        safe_distance_m: 15.0,
        y_max_m: None,
    };
    assert!(matches!(
        plots::render_separation(&sep),
        Err(PlotError::Empty(_))
    ));
}

#[test]
fn non_finite_points_are_skipped() {
    let tracks = [
        Track {
            id: 7,
            points: vec![
                [0.0, 0.0],
                [f64::NAN, 5.0],
                [10.0, f64::INFINITY],
                [20.0, 10.0],
            ],
            launch: [f64::NAN, f64::NAN],
            waypoints: vec![[20.0, 10.0], [f64::NAN, 1.0]],
        },
        // A single point, and a track with nothing but its launch point.
        Track {
            id: 8,
            points: vec![[5.0, 5.0]],
            launch: [0.0, 0.0],
            waypoints: vec![],
        },
        Track {
            id: 9,
            points: vec![],
            launch: [3.0, 3.0],
            waypoints: vec![],
        },
    ];
    let obstacles = [
        Obstacle2d::Polygon {
            vertices: vec![[0.0, 0.0], [f64::NAN, 1.0]],
        },
        Obstacle2d::Circle {
            center: [f64::NAN, 0.0],
            radius_m: 3.0,
        },
    ];
    let r = plots::render_flight_paths(&FlightPlot {
        title: "nan",
        tracks: &tracks,
        obstacles: &obstacles,
    })
    .unwrap();
    check_svg(&r.svg);
    assert!(has_text(&r.svg, "UAV 7") && !has_text(&r.svg, "obstacle"));

    let series = [
        SeparationSeries {
            pair: (7, 8),
            points: vec![
                (0.0, 30.0),
                (f64::NAN, 1.0),
                (1.0, f64::NEG_INFINITY),
                (2.0, 20.0),
            ],
        },
        SeparationSeries {
            pair: (7, 9),
            points: vec![(5.0, 5.0)],
        },
        SeparationSeries {
            pair: (8, 9),
            points: vec![],
        },
    ];
    for (safe, y_max) in [
        (15.0, None),
        (f64::NAN, Some(f64::NAN)),
        (-1.0, Some(-5.0)),
        (15.0, Some(1e300)),
    ] {
        let plot = SeparationPlot {
            title: "nan",
            series: &series,
            safe_distance_m: safe,
            y_max_m: y_max,
        };
        let r = plots::render_separation(&plot).unwrap();
        check_svg(&r.svg);
        Image::load(&r.png);
    }
    // All samples at one instant: the time axis still has a width.
    let instant = [SeparationSeries {
        pair: (1, 2),
        points: vec![(3.0, 10.0), (3.0, 12.0)],
    }];
    let plot = SeparationPlot {
        title: "",
        series: &instant,
        safe_distance_m: 15.0,
        y_max_m: None,
    };
    check_svg(&plots::render_separation(&plot).unwrap().svg);
}

#[test]
fn unwritable_path_is_an_io_error_with_the_path() {
    let (tracks, obstacles) = (common::tracks(), common::obstacles());
    let plot = FlightPlot {
        title: "",
        tracks: &tracks,
        obstacles: &obstacles,
    };
    let missing =
        std::env::temp_dir().join(format!("plots-test-{}-missing/dir", std::process::id()));
    let err =
        plots::flight_paths(&plot, &missing.join("a.png"), &missing.join("a.svg")).unwrap_err();
    match err {
        PlotError::Io { path, .. } => assert_eq!(path, missing.join("a.png")),
        other => panic!("expected Io, got {other:?}"),
    }
}

#[test]
fn a_one_sample_dip_in_a_long_series_is_drawn() {
    // 30 000 samples (50 min at 10 Hz): far more than the per-series budget, and one sample at 5 m.
    let mut points: Vec<(f64, f64)> = (0..30_000)
        .map(|i| (i as f64 * 0.1, 100.0 + 20.0 * (i as f64 * 0.002).sin()))
        .collect();
    points[12_345].1 = 5.0;
    let series = [
        SeparationSeries {
            pair: (1, 2),
            points,
        },
        SeparationSeries {
            pair: (1, 3),
            points: (0..30_000).map(|i| (i as f64 * 0.1, 80.0)).collect(),
        },
    ];
    let plot = SeparationPlot {
        title: "",
        series: &series,
        safe_distance_m: 15.0,
        y_max_m: None,
    };
    let svg = plots::render_separation(&plot).unwrap().svg;
    assert!(
        svg.len() < 200_000,
        "downsampled SVG is {} bytes",
        svg.len()
    );
    assert!(has_text_starting(
        &svg,
        "1\u{2013}2 closest: 5.0 m at t = 1234.5 s"
    ));
    // The ring marks the dip; the thick line must reach down to it.
    let ring_y: i32 = svg
        .split("<circle")
        .nth(1)
        .and_then(|c| c.split("cy=\"").nth(1))
        .and_then(|c| c.split('"').next())
        .unwrap()
        .parse()
        .unwrap();
    let lowest = svg
        .split("<polyline")
        .filter(|p| p.contains("stroke=\"#1F77B4\" stroke-width=\"3\""))
        .flat_map(|p| {
            p.split("points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap()
                .split_whitespace()
        })
        .map(|xy| xy.split(',').nth(1).unwrap().parse::<i32>().unwrap())
        .max()
        .unwrap();
    assert!(
        (lowest - ring_y).abs() <= 1,
        "line reaches y = {lowest} px, dip at {ring_y} px"
    );
}

#[test]
fn huge_coordinates_do_not_panic() {
    let tracks = [Track {
        id: 1,
        points: vec![[-1e308, -1e308], [1e308, 1e308]],
        launch: [0.0, 0.0],
        waypoints: vec![],
    }];
    let plot = FlightPlot {
        title: "",
        tracks: &tracks,
        obstacles: &[],
    };
    let _ = plots::render_flight_paths(&plot);
    let series = [SeparationSeries {
        pair: (1, 2),
        points: vec![(-1e308, 1e308), (1e308, 0.0)],
    }];
    let plot = SeparationPlot {
        title: "",
        series: &series,
        safe_distance_m: 1e308,
        y_max_m: None,
    };
    let _ = plots::render_separation(&plot);
}

#[test]
fn a_big_swarm_legend_ends_with_a_summary_row() {
    // 40 UAVs on a circle flying through the centre (the paper's Case 4 layout).
    let tracks: Vec<Track> = (0..40)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 40.0;
            let (c, s) = (a.cos() * 300.0, a.sin() * 300.0);
            Track {
                id: 1000 + k,
                points: (0..=100)
                    .map(|i| {
                        let f = 1.0 - i as f64 / 50.0;
                        [c * f, s * f]
                    })
                    .collect(),
                launch: [c, s],
                waypoints: vec![[-c, -s]],
            }
        })
        .collect();
    let plot = FlightPlot {
        title: "40 UAVs",
        tracks: &tracks,
        obstacles: &[],
    };
    let r = plots::render_flight_paths(&plot).unwrap();
    check_svg(&r.svg);
    let shown = tracks
        .iter()
        .filter(|t| has_text(&r.svg, &format!("UAV {}", t.id)))
        .count();
    assert!((10..40).contains(&shown), "{shown} ids in the legend");
    assert!(has_text(&r.svg, &format!("+ {} more", 40 - shown)));
    assert!(
        !has_text(&r.svg, "obstacle"),
        "no obstacle row without obstacles"
    );
}
