//! Figure 23: the flight paths of the swarm, seen from above.

use crate::downsample::thin_path;
use crate::render::usable;
use crate::render::{
    FONT, Figure, colour, draw_err, padded, render, ring, split_at_reversals, star, tick_formatter,
    titled,
};
use crate::{FlightPlot, Obstacle2d, PlotError, Rendered};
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

/// Draws the flight paths (Figure 23) and writes them as PNG and SVG.
///
/// One colour per UAV with a legend of the ids, stars at the launch points, circles at the
/// waypoints, obstacles filled light grey, equal scaling of both axes ("East (m)", "North (m)").
/// Fails with [`PlotError::Empty`] when there is no finite coordinate at all to draw
/// (coordinates beyond 10^9 m count as non-finite).
pub fn flight_paths(plot: &FlightPlot, png: &Path, svg: &Path) -> Result<(), PlotError> {
    render_flight_paths(plot)?.write(png, svg)
}

/// Like [`flight_paths`], but returns the PNG bytes and the SVG text instead of writing files.
pub fn render_flight_paths(plot: &FlightPlot) -> Result<Rendered, PlotError> {
    let fig = Flight::new(plot)?;
    render(&fig)
}

struct Flight<'a> {
    plot: &'a FlightPlot<'a>,
    /// Bounding box of everything drawn: x0, x1, y0, y1.
    bounds: (f64, f64, f64, f64),
    obstacles: Vec<Vec<(f64, f64)>>,
}

fn finite(p: &[f64; 2]) -> bool {
    usable(p[0]) && usable(p[1])
}

impl<'a> Flight<'a> {
    fn new(plot: &'a FlightPlot<'a>) -> Result<Self, PlotError> {
        let obstacles: Vec<Vec<(f64, f64)>> = plot
            .obstacles
            .iter()
            .map(obstacle_outline)
            .filter(|v| v.len() >= 3)
            .collect();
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
        let bounds = pts.iter().fold(
            (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ),
            |b, p| (b.0.min(p.0), b.1.max(p.0), b.2.min(p.1), b.3.max(p.1)),
        );
        if pts.is_empty() {
            return Err(PlotError::Empty(
                "no finite position in the tracks or obstacles",
            ));
        }
        Ok(Self {
            plot,
            bounds,
            obstacles,
        })
    }
}

fn obstacle_outline(o: &Obstacle2d) -> Vec<(f64, f64)> {
    match o {
        Obstacle2d::Circle { center, radius_m } => {
            if !(finite(center) && usable(*radius_m) && *radius_m > 0.0) {
                return Vec::new();
            }
            (0..CIRCLE_SEGMENTS)
                .map(|k| {
                    let a = k as f64 * std::f64::consts::TAU / CIRCLE_SEGMENTS as f64;
                    (
                        center[0] + radius_m * a.cos(),
                        center[1] + radius_m * a.sin(),
                    )
                })
                .collect()
        }
        Obstacle2d::Polygon { vertices } => vertices
            .iter()
            .filter(|p| finite(p))
            .map(|p| (p[0], p[1]))
            .collect(),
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
        let (x0, x1) = padded(bx0, bx1, 0.04, 20.0);
        let (y0, y1) = padded(by0, by1, 0.04, 20.0);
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
        let rows_fit = ((h as i32 - 40) / ROW_H - 4).max(1) as usize;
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
            area.draw(&Text::new("obstacle", (50, y), text))
                .map_err(draw_err)?;
        }
        Ok(())
    }
}
