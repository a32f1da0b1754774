//! Figure 24: the horizontal separation of every pair over time.

use crate::downsample::{clip_y, downsample};
use crate::render::usable;
use crate::render::{
    FONT, Figure, colour, draw_err, padded, render, ring, short, split_at_reversals,
    tick_formatter, titled,
};
use crate::{
    DEFAULT_SEPARATION_CLIP_M, MAX_POINTS_PER_SERIES, PlotError, Rendered, SeparationPlot,
};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// At most this many highlighted pairs get their own legend row; the rest share one.
const MAX_LABELLED: usize = 6;
const SAFE_LINE: RGBColor = RGBColor(230, 0, 0);
const MIN_PAIR: RGBColor = RGBColor(31, 119, 180);
/// Colours of the pairs that went below the safe distance (red is taken by the safe line).
const VIOLATORS: [RGBColor; 5] = [
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(44, 160, 44),
];

/// Draws the separation profile (Figure 24) and writes it as PNG and SVG.
///
/// Every pair is a thin line; the pair with the minimum separation and every pair that went below
/// `safe_distance_m` are drawn thick and labelled with their minimum; the safe distance is a red
/// dashed line. Fails with [`PlotError::Empty`] when no series has a finite point.
pub fn separation(plot: &SeparationPlot, png: &Path, svg: &Path) -> Result<(), PlotError> {
    render_separation(plot)?.write(png, svg)
}

/// Like [`separation`], but returns the PNG bytes and the SVG text instead of writing files.
pub fn render_separation(plot: &SeparationPlot) -> Result<Rendered, PlotError> {
    let fig = Separation::new(plot)?;
    render(&fig)
}

/// The closest approach of one pair.
#[derive(Clone, Copy)]
struct Minimum {
    t: f64,
    d: f64,
}

fn minimum(points: &[(f64, f64)]) -> Option<Minimum> {
    points
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|&(t, d)| Minimum { t, d })
}

struct Separation<'a> {
    plot: &'a SeparationPlot<'a>,
    /// Per series, its plottable points (see `usable`).
    points: Vec<Vec<(f64, f64)>>,
    /// Per series, its minimum (None: no finite point).
    minima: Vec<Option<Minimum>>,
    /// Index of the pair with the smallest separation.
    closest: usize,
    /// Indices of the pairs that went below the safe distance, closest first.
    violators: Vec<usize>,
    x: (f64, f64),
    y_max: f64,
    safe: Option<f64>,
}

impl<'a> Separation<'a> {
    fn new(plot: &'a SeparationPlot<'a>) -> Result<Self, PlotError> {
        let points: Vec<Vec<(f64, f64)>> = plot
            .series
            .iter()
            .map(|s| {
                s.points
                    .iter()
                    .copied()
                    .filter(|p| usable(p.0) && usable(p.1))
                    .collect()
            })
            .collect();
        let minima: Vec<Option<Minimum>> = points.iter().map(|p| minimum(p)).collect();
        let closest = (0..minima.len())
            .filter_map(|i| minima[i].map(|m| (i, m.d)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
            .ok_or(PlotError::Empty("no finite separation sample"))?;
        let safe = Some(plot.safe_distance_m).filter(|s| usable(*s) && *s > 0.0);
        let mut violators: Vec<usize> = (0..minima.len())
            .filter(|&i| matches!((minima[i], safe), (Some(m), Some(s)) if m.d < s))
            .collect();
        violators.sort_by(|&a, &b| {
            let d = |i: usize| minima[i].map_or(f64::INFINITY, |m| m.d);
            d(a).total_cmp(&d(b))
        });

        let (t0, t1, d_max) = points.iter().flatten().fold(
            (f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
            |a, &(t, d)| (a.0.min(t), a.1.max(t), a.2.max(d)),
        );
        let x = if t1 > t0 {
            (t0, t1)
        } else {
            padded(t0, t1, 0.0, 1.0)
        };
        let y_max = match plot.y_max_m.filter(|y| usable(*y) && *y > 0.0) {
            Some(y) => y,
            None => {
                let auto = if d_max > DEFAULT_SEPARATION_CLIP_M {
                    DEFAULT_SEPARATION_CLIP_M
                } else {
                    d_max * 1.05
                };
                // Keep the safe line well inside the frame, and never a zero-height axis.
                auto.max(safe.unwrap_or(0.0) * 1.5).max(1.0)
            }
        };
        Ok(Self {
            plot,
            points,
            minima,
            closest,
            violators,
            x,
            y_max,
            safe,
        })
    }

    fn name(&self, i: usize) -> String {
        let (a, b) = self.plot.series[i].pair;
        format!("{a}\u{2013}{b}")
    }

    fn label(&self, i: usize) -> String {
        let m = self.minima[i].unwrap_or(Minimum {
            t: f64::NAN,
            d: f64::NAN,
        });
        let what = if i == self.closest {
            "closest"
        } else {
            "below safe"
        };
        format!("{} {what}: {:.1} m at t = {:.1} s", self.name(i), m.d, m.t)
    }
}

impl Figure for Separation<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let area = titled(root, self.plot.title)?;
        let mut chart = ChartBuilder::on(&area)
            .margin(20)
            .margin_right(40)
            .x_label_area_size(60)
            .y_label_area_size(80)
            .build_cartesian_2d(self.x.0..self.x.1, 0.0..self.y_max)
            .map_err(draw_err)?;
        let (xf, yf) = (
            tick_formatter(self.x.1 - self.x.0),
            tick_formatter(self.y_max),
        );
        chart
            .configure_mesh()
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .x_desc("time (s)")
            .y_desc("horizontal separation (m)")
            .label_style((FONT, 18))
            .axis_desc_style((FONT, 22))
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(draw_err)?;

        let series = self.plot.series;
        let highlighted = |i: usize| i == self.closest || self.violators.contains(&i);
        let mut background_labelled = false;
        for (i, points) in self
            .points
            .iter()
            .enumerate()
            .filter(|(i, _)| !highlighted(*i))
        {
            let style = lighten(colour(i), 0.4).stroke_width(1);
            let runs = clip_y(&downsample(points, MAX_POINTS_PER_SERIES), 0.0, self.y_max);
            for run in runs {
                let drawn = chart
                    .draw_series(LineSeries::new(run, style))
                    .map_err(draw_err)?;
                if !background_labelled {
                    background_labelled = true;
                    let others = (0..series.len()).filter(|&j| !highlighted(j)).count();
                    drawn
                        .label(format!("other pairs ({others})"))
                        .legend(|(x, y)| {
                            PathElement::new(vec![(x, y), (x + 30, y)], RGBColor(150, 150, 150))
                        });
                }
            }
        }

        if let Some(safe) = self.safe.filter(|s| *s <= self.y_max) {
            chart
                .draw_series(DashedLineSeries::new(
                    [(self.x.0, safe), (self.x.1, safe)],
                    12,
                    8,
                    SAFE_LINE.stroke_width(2),
                ))
                .map_err(draw_err)?
                .label(format!("safe distance {} m", short(safe)))
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 30, y)], SAFE_LINE.stroke_width(2))
                });
        }

        // Closest first, so the legend reads from the worst pair down.
        let mut order = self.violators.clone();
        if !order.contains(&self.closest) {
            order.push(self.closest);
        }
        for (rank, &i) in order.iter().enumerate() {
            let c = if i == self.closest {
                MIN_PAIR
            } else {
                VIOLATORS[rank % VIOLATORS.len()]
            };
            self.draw_highlight(&mut chart, i, c)?;
        }

        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FONT, 18))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(120, 120, 120))
            .margin(12)
            .draw()
            .map_err(draw_err)?;
        Ok(())
    }
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

impl Separation<'_> {
    /// Draws one highlighted pair thick, with a ring at its minimum, and labels it unless the
    /// legend is already full.
    fn draw_highlight<DB: DrawingBackend>(
        &self,
        chart: &mut Chart<'_, DB>,
        i: usize,
        c: RGBColor,
    ) -> Result<(), PlotError> {
        let rank = self.violators.iter().position(|&v| v == i);
        // The closest pair is always labelled; violators up to MAX_LABELLED, then one summary row.
        let labelled = i == self.closest || rank.is_some_and(|r| r < MAX_LABELLED);
        let summary = rank == Some(MAX_LABELLED) && i != self.closest;
        let runs = clip_y(
            &downsample(&self.points[i], MAX_POINTS_PER_SERIES),
            0.0,
            self.y_max,
        );
        // Pixel-proportional units for the fold test (the plot is about 1000 x 750 px).
        let (sx, sy) = ((self.x.1 - self.x.0) / 1000.0, self.y_max / 750.0);
        let pieces = runs.iter().flat_map(|r| split_at_reversals(r, sx, sy));
        let mut first = true;
        for run in pieces {
            let drawn = chart
                .draw_series(LineSeries::new(run, c.stroke_width(3)))
                .map_err(draw_err)?;
            if first && (labelled || summary) {
                let text = if labelled {
                    self.label(i)
                } else {
                    let more = self.violators.len() - MAX_LABELLED;
                    format!("+ {more} more pairs below safe")
                };
                drawn.label(text).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 30, y)], c.stroke_width(3))
                });
            }
            first = false;
        }
        if let Some(m) = self.minima[i].filter(|m| m.d <= self.y_max) {
            chart
                .draw_series(ring((m.t, m.d), 9, c))
                .map_err(draw_err)?;
        }
        Ok(())
    }
}

/// `c` blended towards white by `f` (0..1), opaque: with a translucent colour, the many short
/// segments of a 1 px line blend twice where they meet and the line looks dotted.
fn lighten(c: RGBColor, f: f64) -> RGBColor {
    let l = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * f).round() as u8;
    RGBColor(l(c.0), l(c.1), l(c.2))
}
