//! The report's figures, each as PNG and SVG: the minimum-separation histogram, the failure rate
//! against each numeric axis, and the heat map of a grid.
//!
//! Drawn with `plotters` set up like the `plots` crate (bitmap and SVG backends, DejaVu Sans
//! compiled in and registered through `ab_glyph`), whose helpers are private: the few lines of
//! font setup are repeated here, with the font file taken from `crates/plots/fonts`.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, RGBColor};

use super::axes::{self, AxisKind, Heat, label, short_number};
use super::{Report, ReportError};
use crate::RunRecord;

/// The directory next to `report.md` that its plot links point into.
pub const PLOTS_DIR: &str = "plots";
/// Pixel size of the PNGs (and the SVG canvas).
pub const SIZE: (u32, u32) = (1200, 800);

const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../../plots/fonts/DejaVuSans.ttf");
const SAFE_LINE: RGBColor = RGBColor(230, 0, 0);
const TAB10: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn ensure_font() -> Result<(), ReportError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok { Ok(()) } else { Err(ReportError::Font) }
}

/// A file name part made of `[A-Za-z0-9_-]`.
fn slug(s: &str) -> String {
    let s: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() { "axis".to_string() } else { s }
}

/// The figure of each name, in order.
enum Plot<'a> {
    Histogram,
    Rate(&'a axes::AxisBreakdown),
    Heat(Heat),
}

fn plots(report: &Report) -> Vec<(String, Plot<'_>)> {
    let mut out = vec![("min_separation".to_string(), Plot::Histogram)];
    for b in &report.breakdown {
        if b.kind == AxisKind::Numeric && b.range.is_some() {
            let mut name = format!("rate_{}", slug(&b.axis));
            while out.iter().any(|(n, _)| *n == name) {
                name.push('_');
            }
            out.push((name, Plot::Rate(b)));
        }
    }
    if let Some(h) = report
        .grid
        .as_ref()
        .filter(|g| g.axes.len() >= 2)
        .and_then(axes::heat)
    {
        out.push(("heatmap".to_string(), Plot::Heat(h)));
    }
    out
}

/// The plots [`write_plots`] writes for this report (without extension: `<name>.png`,
/// `<name>.svg`): `min_separation`, `rate_<axis>` per numeric axis, `heatmap` for a grid with
/// two axes or more.
pub fn plot_names(report: &Report) -> Vec<String> {
    plots(report).into_iter().map(|(n, _)| n).collect()
}

/// Writes every plot of [`plot_names`] as PNG and SVG into `dir` (created if needed) and
/// returns the files written. Empty input gives an empty histogram, not an error.
pub fn write_plots(
    report: &Report,
    records: &[RunRecord],
    dir: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    ensure_font()?;
    std::fs::create_dir_all(dir).map_err(|source| ReportError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut written = Vec::new();
    for (name, plot) in plots(report) {
        let fig: Box<DrawFn> = match plot {
            Plot::Histogram => {
                let h = Histogram::new(report, records);
                Box::new(move |t| t.draw(&h))
            }
            Plot::Rate(b) => {
                let f = RatePlot {
                    axis: b,
                    classes: &report.failures.classes,
                };
                Box::new(move |t| t.draw(&f))
            }
            Plot::Heat(h) => Box::new(move |t| t.draw(&h)),
        };
        for ext in ["png", "svg"] {
            let path = dir.join(format!("{name}.{ext}"));
            let target = if ext == "png" {
                Target::Png(&path)
            } else {
                Target::Svg(&path)
            };
            fig(target).map_err(|message| ReportError::Drawing {
                path: path.clone(),
                message,
            })?;
            // The bitmap backend reports some write failures only as a missing file.
            if !path.is_file() {
                return Err(ReportError::Io {
                    path,
                    source: std::io::Error::other("file not written"),
                });
            }
            written.push(path);
        }
    }
    Ok(written)
}

/// Draws one figure onto one target.
type DrawFn<'a> = dyn Fn(Target<'_>) -> Result<(), String> + 'a;
/// A named, coloured series of `(x, rate)` points.
type Series<'a> = (String, RGBColor, Vec<(f64, &'a super::Rate)>);

enum Target<'a> {
    Png(&'a Path),
    Svg(&'a Path),
}

impl Target<'_> {
    fn draw(self, fig: &impl Figure) -> Result<(), String> {
        match self {
            Target::Png(p) => {
                let root = BitMapBackend::new(p, SIZE).into_drawing_area();
                fig.draw(&root)?;
                root.present().map_err(de)
            }
            Target::Svg(p) => {
                let root = SVGBackend::new(p, SIZE).into_drawing_area();
                fig.draw(&root)?;
                root.present().map_err(de)
            }
        }
    }
}

trait Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

fn de<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> String {
    e.to_string()
}

fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, String> {
    root.fill(&WHITE).map_err(de)?;
    root.margin(14, 0, 0, 0)
        .titled(title, (FONT, 28).into_font())
        .map_err(de)
}

/// A non-empty, finite `lo..hi` around the values, with `pad` of margin.
fn span(lo: f64, hi: f64, pad: f64, min: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, min.max(1.0));
    }
    let w = (hi - lo).max(min);
    let mid = 0.5 * (lo + hi);
    (mid - w * (0.5 + pad), mid + w * (0.5 + pad))
}

fn note<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let style = TextStyle::from((FONT, 24).into_font())
        .color(&RGBColor(120, 120, 120))
        .pos(Pos::new(HPos::Center, VPos::Center));
    area.draw(&Text::new(
        text.to_string(),
        (w as i32 / 2, h as i32 / 2),
        style,
    ))
    .map_err(de)
}

/// The distribution of the runs' minimum separation, the safe distance as a dashed red line.
struct Histogram {
    title: String,
    values: Vec<f64>,
    safe: Option<f64>,
}

impl Histogram {
    fn new(report: &Report, records: &[RunRecord]) -> Self {
        let mut values: Vec<f64> = records
            .iter()
            .filter_map(|r| r.min_separation_m)
            .filter(|v| v.is_finite() && v.abs() < 1e9)
            .collect();
        values.sort_by(f64::total_cmp);
        Self {
            title: format!("{}: minimum separation per run", report.campaign),
            values,
            safe: report
                .safe_distance_m
                .filter(|s| s.is_finite() && *s > 0.0 && *s < 1e9),
        }
    }
}

impl Figure for Histogram {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let area = titled(root, &self.title)?;
        let lo = self.values.first().copied().unwrap_or(0.0).min(0.0);
        let hi = self
            .values
            .last()
            .copied()
            .unwrap_or(1.0)
            .max(self.safe.map_or(0.0, |s| s * 1.5));
        let (x0, x1) = if hi > lo {
            (lo, hi)
        } else {
            span(lo, hi, 0.0, 1.0)
        };
        let n_bins = ((self.values.len() as f64).sqrt().ceil() as usize).clamp(10, 40);
        let w = (x1 - x0) / n_bins as f64;
        let mut counts = vec![0u64; n_bins];
        for &v in &self.values {
            counts[super::stats::bin_of(v, x0, x1, n_bins)] += 1;
        }
        let y_max = (counts.iter().copied().max().unwrap_or(0) as f64 * 1.12).max(1.0);
        let mut chart = ChartBuilder::on(&area)
            .margin(20)
            .margin_right(40)
            .x_label_area_size(60)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, 0.0..y_max)
            .map_err(de)?;
        chart
            .configure_mesh()
            .x_desc("minimum separation of the run (m)")
            .y_desc("runs")
            .y_label_formatter(&|v: &f64| short_number(*v))
            .x_label_formatter(&|v: &f64| short_number((v * 10.0).round() / 10.0))
            .label_style((FONT, 18))
            .axis_desc_style((FONT, 22))
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(de)?;
        let below = RGBColor(214, 39, 40);
        let above = RGBColor(31, 119, 180);
        chart
            .draw_series(
                counts
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| **c > 0)
                    .map(|(i, &c)| {
                        let a = x0 + w * i as f64;
                        let unsafe_bin = self.safe.is_some_and(|s| a + 0.5 * w < s);
                        let col = if unsafe_bin { below } else { above };
                        Rectangle::new([(a, 0.0), (a + w, c as f64)], col.mix(0.8).filled())
                    }),
            )
            .map_err(de)?;
        if let Some(s) = self.safe.filter(|s| *s >= x0 && *s <= x1) {
            chart
                .draw_series(DashedLineSeries::new(
                    [(s, 0.0), (s, y_max)],
                    12,
                    8,
                    SAFE_LINE.stroke_width(2),
                ))
                .map_err(de)?
                .label(format!("safe distance {} m", short_number(s)))
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 30, y)], SAFE_LINE.stroke_width(2))
                });
            let n_below = self.values.iter().filter(|v| **v < s).count();
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(x0, 0.0), (x0, 0.0)],
                    TRANSPARENT,
                )))
                .map_err(de)?
                .label(format!(
                    "{n_below} of {} runs below the safe distance",
                    self.values.len()
                ))
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 30, y + 6)], below.filled())
                });
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font((FONT, 18))
                .background_style(WHITE.mix(0.9))
                .border_style(RGBColor(120, 120, 120))
                .margin(12)
                .draw()
                .map_err(de)?;
        }
        if self.values.is_empty() {
            note(&area, "no run with a minimum separation")?;
        }
        Ok(())
    }
}

/// The failure rate and each class's rate against a numeric axis, with 95 % Wilson error bars.
struct RatePlot<'a> {
    axis: &'a axes::AxisBreakdown,
    classes: &'a [String],
}

impl Figure for RatePlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let b = self.axis;
        let area = titled(root, &format!("failure rate against {}", b.axis))?;
        let bins: Vec<&axes::AxisBin> = b
            .bins
            .iter()
            .filter(|bin| bin.runs > 0 && bin.centre().is_some_and(f64::is_finite))
            .collect();
        let (lo, hi) = b.range.unwrap_or((0.0, 1.0));
        let min_w = if hi > lo {
            0.0
        } else {
            (lo.abs() * 0.2).max(1.0)
        };
        let (x0, x1) = span(lo, hi, 0.08, min_w);
        let mut chart = ChartBuilder::on(&area)
            .margin(20)
            .margin_right(40)
            .x_label_area_size(60)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, 0.0..1.05)
            .map_err(de)?;
        let binning = match b.binning {
            axes::Binning::Values => "one point per value",
            axes::Binning::EqualWidth => "bin centres",
        };
        chart
            .configure_mesh()
            .x_desc(format!("{} ({binning})", b.axis))
            .y_desc("runs that failed (95 % Wilson interval)")
            .x_label_formatter(&|v: &f64| short_number(*v))
            .y_label_formatter(&|v: &f64| format!("{:.0} %", v * 100.0))
            .label_style((FONT, 18))
            .axis_desc_style((FONT, 22))
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(de)?;
        let mut series: Vec<Series<'_>> = vec![(
            "any failure".to_string(),
            BLACK,
            bins.iter()
                .filter_map(|bin| bin.centre().map(|x| (x, &bin.failure)))
                .collect(),
        )];
        for (i, c) in self.classes.iter().enumerate() {
            series.push((
                c.clone(),
                TAB10[i % TAB10.len()],
                bins.iter()
                    .filter_map(|bin| Some((bin.centre()?, bin.classes.get(c)?)))
                    .collect(),
            ));
        }
        let m = series.len() as f64;
        let dx = (x1 - x0) * 0.006;
        for (k, (name, col, pts)) in series.iter().enumerate() {
            let off = dx * (k as f64 - (m - 1.0) / 2.0);
            let pts: Vec<(f64, f64, f64, f64)> = pts
                .iter()
                .filter_map(|(x, r)| {
                    let (l, h) = r.ci95?;
                    Some((x + off, r.rate?, l, h))
                })
                .collect();
            let col = *col;
            let width = if k == 0 { 3 } else { 2 };
            chart
                .draw_series(LineSeries::new(
                    pts.iter().map(|p| (p.0, p.1)),
                    col.stroke_width(width),
                ))
                .map_err(de)?
                .label(name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 30, y)], col.stroke_width(width))
                });
            chart
                .draw_series(pts.iter().map(|p| {
                    PathElement::new(vec![(p.0, p.2), (p.0, p.3)], col.mix(0.8).stroke_width(2))
                }))
                .map_err(de)?;
            chart
                .draw_series(pts.iter().map(|p| Circle::new((p.0, p.1), 5, col.filled())))
                .map_err(de)?;
        }
        chart
            .draw_series(bins.iter().filter_map(|bin| {
                let x = bin.centre()?;
                let y = bin.failure.ci95.map_or(0.0, |c| c.1).min(0.97);
                let style = TextStyle::from((FONT, 15).into_font())
                    .color(&RGBColor(90, 90, 90))
                    .pos(Pos::new(HPos::Center, VPos::Bottom));
                Some(Text::new(format!("n={}", bin.runs), (x, y + 0.015), style))
            }))
            .map_err(de)?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .label_font((FONT, 18))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(120, 120, 120))
            .margin(12)
            .draw()
            .map_err(de)?;
        if bins.is_empty() {
            note(&area, "no run with this axis")?;
        }
        Ok(())
    }
}

impl Figure for Heat {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let area = titled(
            root,
            &format!("failure rate over {} × {}", self.x.0, self.y.0),
        )?;
        let (nx, ny) = (self.x.1.len().max(1), self.y.1.len().max(1));
        let mut chart = ChartBuilder::on(&area)
            .margin(20)
            .margin_right(40)
            .x_label_area_size(60)
            .y_label_area_size(120)
            .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)
            .map_err(de)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(0)
            .y_labels(0)
            .x_desc(self.x.0.clone())
            .y_desc(self.y.0.clone())
            .axis_desc_style((FONT, 22))
            .draw()
            .map_err(de)?;
        // The value labels, centred on the cells, in backend pixels on the root area.
        let tick = |h: HPos, v: VPos| TextStyle::from((FONT, 18).into_font()).pos(Pos::new(h, v));
        for (ix, v) in self.x.1.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(ix as f64 + 0.5, 0.0));
            root.draw(&Text::new(
                label(v),
                (px, py + 8),
                tick(HPos::Center, VPos::Top),
            ))
            .map_err(de)?;
        }
        for (iy, v) in self.y.1.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(0.0, iy as f64 + 0.5));
            root.draw(&Text::new(
                label(v),
                (px - 8, py),
                tick(HPos::Right, VPos::Center),
            ))
            .map_err(de)?;
        }
        for (iy, row) in self.rates.iter().enumerate() {
            for (ix, r) in row.iter().enumerate() {
                let (x, y) = (ix as f64, iy as f64);
                let fill = match r.rate {
                    Some(p) => {
                        // Pale (0 %) to red (100 %), so empty-looking cells still read as cells.
                        let p = p.clamp(0.0, 1.0);
                        RGBColor(255, (245.0 - 200.0 * p) as u8, (232.0 - 200.0 * p) as u8)
                    }
                    None => RGBColor(230, 230, 230),
                };
                chart
                    .draw_series([
                        Rectangle::new([(x, y), (x + 1.0, y + 1.0)], fill.filled()),
                        Rectangle::new([(x, y), (x + 1.0, y + 1.0)], RGBColor(160, 160, 160)),
                    ])
                    .map_err(de)?;
                let text = match r.rate {
                    Some(p) => format!("{:.0} % ({}/{})", 100.0 * p, r.count, r.total),
                    None => "no run".to_string(),
                };
                let style = TextStyle::from((FONT, 18).into_font())
                    .pos(Pos::new(HPos::Center, VPos::Center));
                chart
                    .draw_series(std::iter::once(Text::new(text, (x + 0.5, y + 0.5), style)))
                    .map_err(de)?;
            }
        }
        Ok(())
    }
}
