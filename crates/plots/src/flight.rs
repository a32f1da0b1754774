//! Figure 23: the flight paths of the swarm, seen from above.

use crate::downsample::thin_path;
use crate::render::usable;
use crate::render::{
    FONT, Figure, colour, draw_err, padded, render, ring, short, split_at_reversals, star,
    tick_formatter, titled,
};
use crate::{FlightPlot, MIN_EXTENT_M, Obstacle, ObstacleViolationMark, PlotError, Rendered};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Width of the legend column right of the chart.
const LEGEND_W: u32 = 200;
/// Height of one legend row.
const ROW_H: i32 = 28;
const OBSTACLE_FILL: RGBColor = RGBColor(211, 211, 211);
const OBSTACLE_EDGE: RGBColor = RGBColor(150, 150, 150);
/// Circles are drawn as polygons in metres, so their size follows the (equal) axis scaling.
const CIRCLE_SEGMENTS: usize = 90;
/// The required-clearance outline around circle obstacles: thin, dashed, darker than the edge.
const CLEARANCE_EDGE: RGBColor = RGBColor(120, 120, 120);
/// Obstacle violation marks: a pure red, unlike any track colour (tab10's red is (214, 39, 40)).
const VIOLATION: RGBColor = RGBColor(230, 0, 0);
/// Their labels: a darker red, readable as text.
const VIOLATION_TEXT: RGBColor = RGBColor(170, 0, 0);
/// At most this many violations are labelled (the worst first); every one is marked.
const MAX_VIOLATION_LABELS: usize = 12;

/// Draws the flight paths (Figure 23) and writes them as PNG and SVG.
///
/// One colour per UAV with a legend of the ids, stars at the launch points, circles at the
/// waypoints, obstacles filled light grey, equal scaling of both axes ("East (m)", "North (m)").
/// Obstacle violations are red marks (a red X; a filled red disc with a white X where the UAV was
/// inside the obstacle) labelled "<id>: <clearance> m", with a legend row "obstacle violation";
/// with [`FlightPlot::obstacle_clearance_m`] circle obstacles get a dashed clearance outline.
///
/// Any number of tracks plots, one included, and so do tracks with a single point or no
/// waypoints; each axis spans at least [`MIN_EXTENT_M`]. Non-finite coordinates (and those beyond
/// 10^9 m) are skipped; when nothing finite is left the axes are drawn around the origin. Fails
/// with [`PlotError::Empty`] only when there are no tracks, no obstacles and no violations at all.
pub fn flight_paths(plot: &FlightPlot, png: &Path, svg: &Path) -> Result<(), PlotError> {
    render_flight_paths(plot)?.write(png, svg)
}

/// Like [`flight_paths`], but returns the PNG bytes and the SVG text instead of writing files.
pub fn render_flight_paths(plot: &FlightPlot) -> Result<Rendered, PlotError> {
    let fig = Flight::new(plot)?;
    render(&fig)
}

/// A closed outline in metres (the last point joins the first).
type Outline = Vec<(f64, f64)>;

struct Flight<'a> {
    plot: &'a FlightPlot<'a>,
    /// Bounding box of everything drawn: x0, x1, y0, y1.
    bounds: (f64, f64, f64, f64),
    obstacles: Vec<Outline>,
    /// The required clearance and its outlines around the circle obstacles (empty: none drawn).
    clearance: Option<(f64, Vec<Outline>)>,
    /// The violations at finite points, worst (smallest clearance) first.
    marks: Vec<&'a ObstacleViolationMark>,
}

fn finite(p: &[f64; 2]) -> bool {
    usable(p[0]) && usable(p[1])
}

/// A plottable clearance in metres, or `+inf` (sorts last) for a non-finite one.
fn clearance_key(m: &ObstacleViolationMark) -> f64 {
    if usable(m.clearance_m) {
        m.clearance_m
    } else {
        f64::INFINITY
    }
}

impl<'a> Flight<'a> {
    fn new(plot: &'a FlightPlot<'a>) -> Result<Self, PlotError> {
        if plot.tracks.is_empty()
            && plot.obstacles.is_empty()
            && plot.obstacle_violations.is_empty()
        {
            return Err(PlotError::Empty("no tracks, obstacles or violations"));
        }
        let obstacles: Vec<Outline> = plot
            .obstacles
            .iter()
            .map(obstacle_outline)
            .filter(|v| v.len() >= 3)
            .collect();
        let clearance = plot
            .obstacle_clearance_m
            .filter(|c| usable(*c) && *c > 0.0)
            .map(|c| {
                let outlines: Vec<Outline> = plot
                    .obstacles
                    .iter()
                    .filter_map(|o| match o {
                        Obstacle::Circle { center, radius_m } if usable(*radius_m) => {
                            Some(circle(*center, radius_m.max(0.0) + c))
                        }
                        _ => None,
                    })
                    .filter(|v| v.len() >= 3)
                    .collect();
                (c, outlines)
            })
            .filter(|(_, outlines)| !outlines.is_empty());
        let mut marks: Vec<&ObstacleViolationMark> = plot
            .obstacle_violations
            .iter()
            .filter(|m| finite(&m.at))
            .collect();
        marks.sort_by(|a, b| clearance_key(a).total_cmp(&clearance_key(b)));

        let mut pts: Vec<(f64, f64)> = Vec::new();
        for t in plot.tracks {
            let all = t
                .points
                .iter()
                .chain(&t.waypoints)
                .chain(std::iter::once(&t.launch));
            pts.extend(all.filter(|p| finite(p)).map(|p| (p[0], p[1])));
        }
        pts.extend(obstacles.iter().flatten().copied());
        if let Some((_, outlines)) = &clearance {
            pts.extend(outlines.iter().flatten().copied());
        }
        pts.extend(marks.iter().map(|m| (m.at[0], m.at[1])));
        // Nothing finite at all (say one UAV that never reported, launch unknown): empty axes
        // around the origin, with the legend, rather than no plot.
        let bounds = if pts.is_empty() {
            (0.0, 0.0, 0.0, 0.0)
        } else {
            pts.iter().fold(
                (
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ),
                |b, p| (b.0.min(p.0), b.1.max(p.0), b.2.min(p.1), b.3.max(p.1)),
            )
        };
        Ok(Self {
            plot,
            bounds,
            obstacles,
            clearance,
            marks,
        })
    }
}

/// A circle as a polygon in metres; empty when it cannot be plotted.
fn circle(center: [f64; 2], radius_m: f64) -> Outline {
    if !(finite(&center) && usable(radius_m) && radius_m > 0.0) {
        return Vec::new();
    }
    let pts: Outline = (0..CIRCLE_SEGMENTS)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / CIRCLE_SEGMENTS as f64;
            (
                center[0] + radius_m * a.cos(),
                center[1] + radius_m * a.sin(),
            )
        })
        .collect();
    // Centre and radius are each within range, their sum need not be.
    if pts.iter().all(|p| usable(p.0) && usable(p.1)) {
        pts
    } else {
        Vec::new()
    }
}

fn obstacle_outline(o: &Obstacle) -> Outline {
    match o {
        Obstacle::Circle { center, radius_m } => circle(*center, *radius_m),
        Obstacle::Polygon { vertices } => vertices
            .iter()
            .filter(|p| finite(p))
            .map(|p| (p[0], p[1]))
            .collect(),
    }
}

/// The label of a violation: "113: -12.3 m", or only the id when the clearance is not finite.
fn violation_label(m: &ObstacleViolationMark) -> String {
    if usable(m.clearance_m) {
        format!("{}: {:.1} m", m.id, m.clearance_m)
    } else {
        m.id.to_string()
    }
}

/// A diagonal cross ("X") around the origin in pixel offsets: arms reaching `r` from the centre,
/// `half_w` half as thick, as one polygon (12 vertices).
fn cross(r: f64, half_w: f64) -> Vec<(i32, i32)> {
    // The turn below scales by sqrt 2, so both are divided by it here.
    let (r, t) = (
        r / std::f64::consts::SQRT_2,
        half_w / std::f64::consts::SQRT_2,
    );
    // A "+" of arm length r...
    let plus = [
        (-t, -r),
        (t, -r),
        (t, -t),
        (r, -t),
        (r, t),
        (t, t),
        (t, r),
        (-t, r),
        (-t, t),
        (-r, t),
        (-r, -t),
        (-t, -t),
    ];
    // ...turned by 45 degrees.
    plus.iter()
        .map(|&(x, y)| ((x - y).round() as i32, (x + y).round() as i32))
        .collect()
}

/// Draws a violation mark at `at`: a red X, or a filled red disc with a white X when `inside`.
fn draw_violation<DB: DrawingBackend, CT: CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    at: CT::From,
    inside: bool,
) -> Result<(), PlotError>
where
    CT::From: Clone,
{
    if inside {
        let disc = EmptyElement::at(at.clone()) + Circle::new((0, 0), 11, VIOLATION.filled());
        area.draw(&disc).map_err(draw_err)?;
        let x = EmptyElement::at(at) + Polygon::new(cross(8.0, 2.0), WHITE.filled());
        area.draw(&x).map_err(draw_err)
    } else {
        let x = EmptyElement::at(at) + Polygon::new(cross(11.0, 3.5), VIOLATION.filled());
        area.draw(&x).map_err(draw_err)
    }
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

impl Flight<'_> {
    /// Labels the worst violations next to their marks, each where it fits inside the plotting
    /// area without covering an earlier label; a violation with no such place stays unlabelled.
    fn label_violations<DB: DrawingBackend>(&self, chart: &Chart<'_, DB>) -> Result<(), PlotError> {
        let area = chart.plotting_area();
        let (xr, yr) = area.get_pixel_range();
        let style = TextStyle::from((FONT, 16).into_font()).color(&VIOLATION_TEXT);
        let mut placed: Vec<[i32; 4]> = Vec::new();
        for m in &self.marks {
            if placed.len() >= MAX_VIOLATION_LABELS {
                break;
            }
            let text = violation_label(m);
            let (w, h) = area.estimate_text_size(&text, &style).map_err(draw_err)?;
            let (w, h) = (w as i32, h as i32);
            let at = (m.at[0], m.at[1]);
            let (px, py) = chart.backend_coord(&at);
            // Top-left corners to try: upper right of the mark, lower right, upper left, lower left.
            let g = 13;
            let corners = [(g, -g - h), (g, g - 4), (-g - w, -g - h), (-g - w, g - 4)];
            let inside = |b: &[i32; 4]| {
                b[0] >= xr.start && b[2] <= xr.end && b[1] >= yr.start && b[3] <= yr.end
            };
            let free = |b: &[i32; 4]| {
                placed
                    .iter()
                    .all(|p| b[2] <= p[0] || b[0] >= p[2] || b[3] <= p[1] || b[1] >= p[3])
            };
            let Some(b) = corners
                .iter()
                .map(|&(dx, dy)| [px + dx, py + dy, px + dx + w, py + dy + h])
                .find(|b| inside(b) && free(b))
            else {
                continue;
            };
            let label =
                EmptyElement::at(at) + Text::new(text, (b[0] - px, b[1] - py), style.clone());
            area.draw(&label).map_err(draw_err)?;
            placed.push(b);
        }
        Ok(())
    }
}

impl Figure for Flight<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let area = titled(root, self.plot.title)?;
        let (w, _) = area.dim_in_pixel();
        let (chart_area, legend_area) = area.split_horizontally(w.saturating_sub(LEGEND_W));

        let mut builder = ChartBuilder::on(&chart_area);
        builder
            .margin(20)
            .x_label_area_size(60)
            .y_label_area_size(80);
        // Build once with dummy ranges to learn the plotting area in pixels (nothing is drawn
        // yet), then widen one axis range so a metre is as long east as it is north.
        let (pw, ph) = builder
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(draw_err)?
            .plotting_area()
            .dim_in_pixel();
        let (bx0, bx1, by0, by1) = self.bounds;
        let (x0, x1) = padded(bx0, bx1, 0.04, MIN_EXTENT_M);
        let (y0, y1) = padded(by0, by1, 0.04, MIN_EXTENT_M);
        let (pw, ph) = (f64::from(pw.max(1)), f64::from(ph.max(1)));
        let scale = ((x1 - x0) / pw).max((y1 - y0) / ph);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let (hx, hy) = (scale * pw / 2.0, scale * ph / 2.0);
        let mut chart = builder
            .build_cartesian_2d(cx - hx..cx + hx, cy - hy..cy + hy)
            .map_err(draw_err)?;
        let fmt = tick_formatter(2.0 * hx.max(hy));
        chart
            .configure_mesh()
            .x_label_formatter(&fmt)
            .y_label_formatter(&fmt)
            .x_desc("East (m)")
            .y_desc("North (m)")
            .label_style((FONT, 18))
            .axis_desc_style((FONT, 22))
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(draw_err)?;

        for outline in &self.obstacles {
            let mut closed = outline.clone();
            closed.push(outline[0]);
            chart
                .draw_series([Polygon::new(outline.clone(), OBSTACLE_FILL.filled())])
                .map_err(draw_err)?;
            chart
                .draw_series([PathElement::new(closed, OBSTACLE_EDGE.stroke_width(1))])
                .map_err(draw_err)?;
        }

        if let Some((_, outlines)) = &self.clearance {
            for outline in outlines {
                let mut closed = outline.clone();
                closed.push(outline[0]);
                chart
                    .draw_series(DashedLineSeries::new(
                        closed,
                        6,
                        5,
                        CLEARANCE_EDGE.stroke_width(1),
                    ))
                    .map_err(draw_err)?;
            }
        }

        // Half a pixel in metres: thinner steps than that do not change the drawing.
        let step = scale * 0.5;
        for (i, t) in self.plot.tracks.iter().enumerate() {
            let path = thin_path(&t.points, step);
            for piece in split_at_reversals(&path, 1.0, 1.0) {
                chart
                    .draw_series(LineSeries::new(piece, colour(i).stroke_width(2)))
                    .map_err(draw_err)?;
            }
        }
        // Markers last, so no path hides them.
        for (i, t) in self.plot.tracks.iter().enumerate() {
            let c = colour(i);
            let circles = t.waypoints.iter().filter(|p| finite(p));
            chart
                .draw_series(circles.flat_map(|p| ring((p[0], p[1]), 7, c)))
                .map_err(draw_err)?;
            if finite(&t.launch) {
                draw_star(chart.plotting_area(), (t.launch[0], t.launch[1]), c)?;
            }
        }
        // Violations on top of everything; the least severe first, so the worst is not hidden.
        for m in self.marks.iter().rev() {
            draw_violation(chart.plotting_area(), (m.at[0], m.at[1]), m.inside)?;
        }
        self.label_violations(&chart)?;
        self.legend(&legend_area)
    }
}

/// Draws a filled star with a black outline at `at` (data coordinates of `area`).
fn draw_star<DB: DrawingBackend, CT: CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    at: CT::From,
    c: RGBColor,
) -> Result<(), PlotError>
where
    CT::From: Clone,
{
    let pts = star(11.0);
    let mut outline = pts.clone();
    outline.push(pts[0]);
    let fill = EmptyElement::at(at.clone()) + Polygon::new(pts, c.filled());
    area.draw(&fill).map_err(draw_err)?;
    let edge = EmptyElement::at(at) + PathElement::new(outline, BLACK.stroke_width(1));
    area.draw(&edge).map_err(draw_err)
}

impl Flight<'_> {
    fn legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let text = TextStyle::from((FONT, 18).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
        let (_, h) = area.dim_in_pixel();
        let inside = self.marks.iter().any(|m| m.inside);
        let outside = self.marks.iter().any(|m| !m.inside);
        // Rows below the ids: a half-row gap, launch, waypoint, then the optional ones.
        let optional = [
            !self.obstacles.is_empty(),
            self.clearance.is_some(),
            outside,
            inside,
        ];
        let reserved = 4 + optional.iter().filter(|&&b| b).count() as i32;
        let rows_fit = ((h as i32 - 40) / ROW_H - reserved).max(1) as usize;
        let tracks = self.plot.tracks;
        let shown = if tracks.len() > rows_fit {
            rows_fit - 1
        } else {
            tracks.len()
        };
        let mut y = 40;
        for (i, t) in tracks.iter().enumerate().take(shown) {
            let line = PathElement::new(vec![(8, y), (40, y)], colour(i).stroke_width(3));
            area.draw(&line).map_err(draw_err)?;
            area.draw(&Text::new(format!("UAV {}", t.id), (50, y), text.clone()))
                .map_err(draw_err)?;
            y += ROW_H;
        }
        if shown < tracks.len() {
            let more = format!("+ {} more", tracks.len() - shown);
            area.draw(&Text::new(more, (50, y), text.clone()))
                .map_err(draw_err)?;
            y += ROW_H;
        }
        y += ROW_H / 2;
        draw_star(area, (24, y), WHITE)?;
        area.draw(&Text::new("launch / landing", (50, y), text.clone()))
            .map_err(draw_err)?;
        y += ROW_H;
        for r in ring((24, y), 7, BLACK) {
            area.draw(&r).map_err(draw_err)?;
        }
        area.draw(&Text::new("waypoint", (50, y), text.clone()))
            .map_err(draw_err)?;
        if !self.obstacles.is_empty() {
            y += ROW_H;
            area.draw(&Rectangle::new(
                [(12, y - 9), (36, y + 9)],
                OBSTACLE_FILL.filled(),
            ))
            .map_err(draw_err)?;
            area.draw(&Rectangle::new([(12, y - 9), (36, y + 9)], OBSTACLE_EDGE))
                .map_err(draw_err)?;
            area.draw(&Text::new("obstacle", (50, y), text.clone()))
                .map_err(draw_err)?;
        }
        if let Some((c, _)) = self.clearance {
            y += ROW_H;
            for x in [8, 19, 30] {
                let dash = PathElement::new(vec![(x, y), (x + 6, y)], CLEARANCE_EDGE);
                area.draw(&dash).map_err(draw_err)?;
            }
            let label = format!("clearance {} m", short(c));
            area.draw(&Text::new(label, (50, y), text.clone()))
                .map_err(draw_err)?;
        }
        // One row per kind of mark in use; a plot with only inside marks still says what they are.
        if outside {
            y += ROW_H;
            draw_violation(area, (24, y), false)?;
            area.draw(&Text::new("obstacle violation", (50, y), text.clone()))
                .map_err(draw_err)?;
        }
        if inside {
            y += ROW_H;
            draw_violation(area, (24, y), true)?;
            let label = if outside {
                "inside obstacle"
            } else {
                "obstacle violation"
            };
            area.draw(&Text::new(label, (50, y), text))
                .map_err(draw_err)?;
        }
        Ok(())
    }
}
