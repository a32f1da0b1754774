//! Both plots of a synthetic eight-UAV crossing, written to a temporary directory and inspected.

mod common;
mod support;

use plots::{
    FlightPlot, Obstacle, ObstacleViolationMark, PlotError, SeparationPlot, SeparationSeries, Track,
};
use support::{Image, TempDir, check_svg, has_text, has_text_starting, has_y_tick, y_tick_span};

const OBSTACLE_GREY: (u8, u8, u8) = (211, 211, 211);
const SAFE_RED: (u8, u8, u8) = (230, 0, 0);
/// The obstacle violation marks' red (the same as the separation plot's safe line).
const VIOLATION_RED: (u8, u8, u8) = (230, 0, 0);

#[test]
fn flight_paths_of_the_crossing() {
    let dir = TempDir::new("flight");
    let (tracks, obstacles) = (common::tracks(), common::obstacles());
    let plot = FlightPlot {
        title: "crossing",
        tracks: &tracks,
        obstacles: &obstacles,
        obstacle_violations: &[],
        obstacle_clearance_m: None,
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
        obstacle_violations: &[],
        obstacle_clearance_m: Some(10.0),
    };
    assert!(matches!(
        plots::render_flight_paths(&none),
        Err(PlotError::Empty(_))
    ));
    // A track without a single finite position is still a UAV of the run: empty axes and its id.
    let nan = [Track {
        id: 1,
        points: vec![[f64::NAN, 0.0]; 3],
        launch: [f64::INFINITY, 0.0],
        waypoints: vec![],
    }];
    let bad_obstacle = [Obstacle::Circle {
        center: [0.0, 0.0],
        radius_m: f64::NAN,
    }];
    for obstacles in [&bad_obstacle[..], &[]] {
        let plot = FlightPlot {
            title: "",
            tracks: &nan,
            obstacles,
            obstacle_violations: &[],
            obstacle_clearance_m: None,
        };
        let r = plots::render_flight_paths(&plot).unwrap();
        check_svg(&r.svg);
        Image::load(&r.png);
        assert!(has_text(&r.svg, "UAV 1"));
        assert!(y_tick_span(&r.svg) >= plots::MIN_EXTENT_M * 0.75);
    }
    // Obstacles alone, even unplottable ones, or violations alone: still a plot.
    let plot = FlightPlot {
        title: "",
        tracks: &[],
        obstacles: &bad_obstacle,
        obstacle_violations: &[],
        obstacle_clearance_m: None,
    };
    check_svg(&plots::render_flight_paths(&plot).unwrap().svg);
    let marks = [ObstacleViolationMark {
        id: 4,
        at: [1.0, 2.0],
        clearance_m: 3.0,
        inside: false,
    }];
    let plot = FlightPlot {
        title: "",
        tracks: &[],
        obstacles: &[],
        obstacle_violations: &marks,
        obstacle_clearance_m: None,
    };
    let svg = plots::render_flight_paths(&plot).unwrap().svg;
    assert!(has_text(&svg, "4: 3.0 m"));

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
        Obstacle::Polygon {
            vertices: vec![[0.0, 0.0], [f64::NAN, 1.0]],
        },
        Obstacle::Circle {
            center: [f64::NAN, 0.0],
            radius_m: 3.0,
        },
    ];
    let r = plots::render_flight_paths(&FlightPlot {
        title: "nan",
        tracks: &tracks,
        obstacles: &obstacles,
        obstacle_violations: &[],
        obstacle_clearance_m: None,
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
        obstacle_violations: &[],
        obstacle_clearance_m: None,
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
        obstacle_violations: &[],
        obstacle_clearance_m: None,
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
        obstacle_violations: &[],
        obstacle_clearance_m: None,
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

fn one_track(points: Vec<[f64; 2]>, launch: [f64; 2], waypoints: Vec<[f64; 2]>) -> [Track; 1] {
    [Track {
        id: 113,
        points,
        launch,
        waypoints,
    }]
}

fn flight(tracks: &[Track]) -> plots::Rendered {
    let plot = FlightPlot {
        title: "one UAV",
        tracks,
        obstacles: &[],
        obstacle_violations: &[],
        obstacle_clearance_m: None,
    };
    plots::render_flight_paths(&plot).unwrap()
}

#[test]
fn one_uav_plots() {
    let dir = TempDir::new("one-uav");
    // A straight east-west line: zero extent north, and no waypoints.
    let tracks = one_track(
        (0..=100).map(|i| [i as f64 * 4.0, 50.0]).collect(),
        [-20.0, 50.0],
        vec![],
    );
    let plot = FlightPlot {
        title: "one UAV",
        tracks: &tracks,
        obstacles: &[],
        obstacle_violations: &[],
        obstacle_clearance_m: None,
    };
    let (png, svg) = (dir.0.join("one.png"), dir.0.join("one.svg"));
    plots::flight_paths(&plot, &png, &svg).unwrap();
    let img = Image::load(&std::fs::read(&png).unwrap());
    // Left of the legend column.
    let (n, bb) = img.find((31, 119, 180), 0, img.w - 220, 0, img.h);
    assert!(n > 500, "the path is drawn ({n} px)");
    // Equal scaling: 420 m east by 0 m north is a flat line, not a box.
    assert!(bb[3] - bb[2] < 30, "the line is flat: {bb:?}");
    let svg = std::fs::read_to_string(&svg).unwrap();
    check_svg(&svg);
    assert!(has_text(&svg, "UAV 113") && !has_text(&svg, "+ 1 more"));
    assert!(
        y_tick_span(&svg) > 100.0,
        "the north axis is scaled like the east one"
    );

    // A north-south line, with waypoints.
    let tracks = one_track(
        vec![[7.0, -100.0], [7.0, 100.0]],
        [7.0, -100.0],
        vec![[7.0, 100.0]],
    );
    let r = flight(&tracks);
    check_svg(&r.svg);
    Image::load(&r.png);
}

#[test]
fn a_single_point_plots() {
    for (points, launch) in [
        (vec![[5.0, 5.0]], [5.0, 5.0]),
        (vec![[5.0, 5.0]; 50], [f64::NAN, 0.0]),
        (vec![], [-3.0, 12.0]),
        // Far from the origin: the span must not vanish in rounding.
        (vec![[4.0e8, -7.0e8]], [4.0e8, -7.0e8]),
    ] {
        let tracks = one_track(points, launch, vec![]);
        let r = flight(&tracks);
        check_svg(&r.svg);
        assert!(has_text(&r.svg, "UAV 113"));
        let span = y_tick_span(&r.svg);
        assert!(
            (plots::MIN_EXTENT_M * 0.75..=plots::MIN_EXTENT_M * 1.5).contains(&span),
            "y ticks span {span} m around {launch:?}"
        );
        let img = Image::load(&r.png);
        assert!(
            img.find((31, 119, 180), 0, img.w, 0, img.h).0 > 20,
            "marker drawn"
        );
    }
}

fn crossing_with(
    violations: &[ObstacleViolationMark],
    clearance: Option<f64>,
) -> (plots::Rendered, Image) {
    let (tracks, obstacles) = (common::tracks(), common::obstacles());
    let plot = FlightPlot {
        title: "crossing",
        tracks: &tracks,
        obstacles: &obstacles,
        obstacle_violations: violations,
        obstacle_clearance_m: clearance,
    };
    let r = plots::render_flight_paths(&plot).unwrap();
    check_svg(&r.svg);
    let img = Image::load(&r.png);
    (r, img)
}

#[test]
fn obstacle_violations_are_marked_and_labelled() {
    // The crossing's circle obstacle is centred on (120, 120) with a radius of 25 m; UAV 25600
    // flies east along y = 80 (15 m from its edge) and UAV 107 north along x = 40.
    let marks = [
        ObstacleViolationMark {
            id: 113,
            at: [120.0, 120.0],
            clearance_m: -12.34,
            inside: true,
        },
        ObstacleViolationMark {
            id: 25600,
            at: [120.0, 80.0],
            clearance_m: 15.0,
            inside: false,
        },
    ];
    let (plain, plain_img) = crossing_with(&[], None);
    let (marked, img) = crossing_with(&marks, Some(20.0));

    for label in [
        "113: -12.3 m",
        "25600: 15.0 m",
        "obstacle violation",
        "inside obstacle",
        "clearance 20 m",
    ] {
        assert!(has_text(&marked.svg, label), "SVG has {label:?}");
        assert!(
            !has_text(&plain.svg, label),
            "no {label:?} without violations"
        );
    }
    // The dashed clearance outline (grey #787878) only when asked for.
    assert!(marked.svg.contains("#787878") && !plain.svg.contains("#787878"));

    assert_eq!(
        plain_img
            .find(VIOLATION_RED, 0, plain_img.w, 0, plain_img.h)
            .0,
        0,
        "no red without violations"
    );
    // The obstacle circle's centre in pixels, from its grey fill on the plain plot.
    let (_, bb) = plain_img.find(
        OBSTACLE_GREY,
        plain_img.w / 2,
        plain_img.w - 220,
        60,
        plain_img.h / 2,
    );
    let (cx, cy) = ((bb[0] + bb[1]) / 2, (bb[2] + bb[3]) / 2);
    let r = (bb[1] - bb[0]) / 2; // 25 m in pixels
    let (n, red) = img.find(VIOLATION_RED, cx - 15, cx + 16, cy - 15, cy + 16);
    assert!(n > 200, "filled red disc at the centre ({n} px)");
    assert!(
        red[0].abs_diff(cx) <= 12 && red[1].abs_diff(cx) <= 12,
        "disc centred: {red:?} vs ({cx}, {cy})"
    );
    // The X 40 m below the centre (1.6 radii), on the UAV's path.
    let y = cy + r * 8 / 5;
    let (n, _) = img.find(VIOLATION_RED, cx - 16, cx + 17, y - 16, y + 17);
    assert!(n > 40, "red X at the close approach ({n} px)");
    // Nothing red far from the two marks.
    let (total, _) = img.find(VIOLATION_RED, 0, img.w, 0, img.h);
    let legend = img.find(VIOLATION_RED, img.w - 200, img.w, 0, img.h).0;
    let near = img.find(VIOLATION_RED, cx - 16, cx + 17, cy - 16, y + 17).0;
    assert_eq!(
        total,
        near + legend,
        "red only at the marks and in the legend"
    );
    assert!(legend > 40, "legend marks drawn");
}

#[test]
fn only_inside_marks_are_called_obstacle_violations() {
    let marks = [ObstacleViolationMark {
        id: 9,
        at: [120.0, 120.0],
        clearance_m: -0.5,
        inside: true,
    }];
    let (r, _) = crossing_with(&marks, None);
    assert!(has_text(&r.svg, "obstacle violation") && !has_text(&r.svg, "inside obstacle"));
    assert!(has_text(&r.svg, "9: -0.5 m"));
    assert!(!has_text_starting(&r.svg, "clearance"));
}

#[test]
fn bad_violation_inputs_do_not_panic() {
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let mark = |at: [f64; 2], clearance_m: f64, inside: bool| ObstacleViolationMark {
        id: 77,
        at,
        clearance_m,
        inside,
    };
    let marks = [
        mark([nan, 0.0], 1.0, false),
        mark([0.0, inf], 1.0, true),
        mark([-inf, inf], nan, true),
        mark([1e300, 0.0], 1.0, false),
        mark([10.0, 10.0], nan, false),
        mark([20.0, 10.0], inf, true),
        mark([30.0, 10.0], -inf, false),
        mark([40.0, 10.0], 1e300, false),
        mark([50.0, 10.0], -0.0, true),
    ];
    let tracks = one_track(vec![[0.0, 0.0], [50.0, 10.0]], [0.0, 0.0], vec![]);
    let obstacles = [
        Obstacle::Circle {
            center: [25.0, 30.0],
            radius_m: 5.0,
        },
        Obstacle::Circle {
            center: [9.0e8, 0.0],
            radius_m: 9.0e8,
        },
        Obstacle::Circle {
            center: [0.0, 0.0],
            radius_m: nan,
        },
        Obstacle::Polygon {
            vertices: vec![[0.0, 40.0], [10.0, 40.0], [5.0, 50.0]],
        },
    ];
    let clearances = [
        None,
        Some(nan),
        Some(inf),
        Some(-inf),
        Some(-5.0),
        Some(0.0),
        Some(1e300),
        Some(9.0e8),
        Some(3.0),
    ];
    let cases = clearances
        .iter()
        .map(|&c| (&marks[..], &obstacles[..], c))
        .chain([
            (&marks[..1], &[][..], Some(3.0)),
            (&marks[..], &[][..], Some(3.0)),
        ]);
    for (marks, obstacles, clearance) in cases {
        let plot = FlightPlot {
            title: "bad",
            tracks: &tracks,
            obstacles,
            obstacle_violations: marks,
            obstacle_clearance_m: clearance,
        };
        let r = plots::render_flight_paths(&plot).unwrap();
        check_svg(&r.svg);
        Image::load(&r.png);
        // A mark without a finite clearance is labelled with its id alone.
        if marks.len() > 1 {
            assert!(has_text(&r.svg, "77"), "{clearance:?}");
        }
    }
    // Marks only, none of them plottable: axes around the origin.
    let plot = FlightPlot {
        title: "",
        tracks: &[],
        obstacles: &[],
        obstacle_violations: &marks[..3],
        obstacle_clearance_m: Some(nan),
    };
    check_svg(&plots::render_flight_paths(&plot).unwrap().svg);
}

#[test]
fn many_violations_get_a_bounded_number_of_labels() {
    let marks: Vec<ObstacleViolationMark> = (0..500)
        .map(|i| ObstacleViolationMark {
            id: 5000 + i,
            at: [
                (i % 25) as f64 * 16.0 - 200.0,
                (i / 25) as f64 * 20.0 - 200.0,
            ],
            clearance_m: i as f64 * 0.1 - 20.0,
            inside: i % 3 == 0,
        })
        .collect();
    let (r, _) = crossing_with(&marks, Some(10.0));
    let labels = marks
        .iter()
        .filter(|m| has_text_starting(&r.svg, &format!("{}: ", m.id)))
        .count();
    assert!((1..=12).contains(&labels), "{labels} labels");
    // The worst one is always labelled.
    assert!(has_text(&r.svg, "5000: -20.0 m"));
}
