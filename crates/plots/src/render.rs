//! Shared drawing helpers: font, colours, markers, and rendering one figure to PNG and SVG.

use crate::{PlotError, Rendered, SIZE};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, RGBColor};
use std::sync::OnceLock;

/// Registered under plotters' default family name, so every text (including the defaults of the
/// mesh and the legend) finds it.
pub(crate) const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// plotters' ab_glyph font table is process-global; registering once is the only way to use it.
/// The result is cached so a broken font is reported on every call, not only the first.
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// Coordinates beyond a million kilometres are garbage (an uninitialised or overflowed value), and
/// plotters' tick computation panics on spans that overflow: such values are skipped like NaN.
pub(crate) const MAX_ABS: f64 = 1e9;

/// A value that can be plotted: finite and within [`MAX_ABS`].
pub(crate) fn usable(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_ABS
}

/// One figure that can be drawn on any plotters backend.
pub(crate) trait Figure {
    /// Draws the whole figure onto `root` (of [`SIZE`] pixels).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// Draws the figure twice, into an RGB buffer (then PNG) and into an SVG string.
pub(crate) fn render(fig: &impl Figure) -> Result<Rendered, PlotError> {
    ensure_font()?;
    let (w, h) = SIZE;
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
        fig.draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    let png = encode_png(&rgb, SIZE)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        fig.draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    Ok(Rendered { png, svg })
}

fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, PlotError> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    // Plots are mostly flat white with thin lines: adaptive filtering makes them about six times
    // smaller than plotters' own encoder does; `Best` deflate gains nothing more here.
    enc.set_compression(png::Compression::Default);
    enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let enc_err = |e: png::EncodingError| PlotError::Encode(e.to_string());
    let mut writer = enc.write_header().map_err(enc_err)?;
    writer.write_image_data(rgb).map_err(enc_err)?;
    writer.finish().map_err(enc_err)?;
    Ok(out)
}

pub(crate) fn draw_err<E: std::error::Error + Send + Sync>(
    e: DrawingAreaErrorKind<E>,
) -> PlotError {
    PlotError::Drawing(e.to_string())
}

/// Matplotlib's "tab10" colours: distinct, readable on white, familiar from the paper's figures.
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

/// The `i`-th colour of the figure palette: tab10, then hues spread by the golden ratio at a
/// fixed, dark enough lightness (plotters' Palette99 has pastel colours that vanish on white).
pub(crate) fn colour(i: usize) -> RGBColor {
    if i < TAB10.len() {
        TAB10[i]
    } else {
        let h = ((i - TAB10.len()) as f64 * 0.618_033_988_75 + 0.1).fract();
        let l = if i.is_multiple_of(2) { 0.38 } else { 0.5 };
        let c = HSLColor(h, 0.75, l).to_rgba();
        RGBColor(c.0, c.1, c.2)
    }
}

/// A five-pointed star around the origin in pixel offsets (y down), for launch points.
pub(crate) fn star(outer: f64) -> Vec<(i32, i32)> {
    let inner = outer * 0.42;
    (0..10)
        .map(|k| {
            let r = if k % 2 == 0 { outer } else { inner };
            let a = std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::PI / 5.0;
            ((r * a.cos()).round() as i32, (-r * a.sin()).round() as i32)
        })
        .collect()
}

/// Draws the title centred in a strip at the top and returns the area below it.
pub(crate) fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    root.fill(&WHITE).map_err(draw_err)?;
    // plotters puts the text's top at the area's edge; the margin keeps the ascenders visible.
    root.margin(14, 0, 0, 0)
        .titled(title, (FONT, 30).into_font())
        .map_err(draw_err)
}

/// A finite `lo..hi` range (never empty) covering `values` with `pad` fraction of margin.
pub(crate) fn padded(lo: f64, hi: f64, pad: f64, min_span: f64) -> (f64, f64) {
    let span = (hi - lo).max(min_span);
    let mid = (lo + hi) / 2.0;
    let half = span * (0.5 + pad);
    (mid - half, mid + half)
}

/// Splits a polyline (in pixel-proportional units) where it turns back by more than 90 degrees.
///
/// plotters fills a wide line as one polygon with the even-odd rule, so a path that folds back on
/// itself (a patrol's return leg) cancels out into a hollow double line; pieces that never turn
/// back are filled solid.
pub(crate) fn split_at_reversals(points: &[(f64, f64)], sx: f64, sy: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut dir: Option<(f64, f64)> = None;
    for &p in points {
        if let Some(&last) = cur.last() {
            let d = ((p.0 - last.0) / sx, (p.1 - last.1) / sy);
            if d.0 == 0.0 && d.1 == 0.0 {
                continue;
            }
            if let Some(prev) = dir
                && prev.0 * d.0 + prev.1 * d.1 < 0.0
            {
                out.push(std::mem::replace(&mut cur, vec![last]));
            }
            dir = Some(d);
        }
        cur.push(p);
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// A 2 px ring of radius `r` built from two 1 px circles: plotters' wide circle outlines have
/// notches, and a filled disc would hide the curve under the marker.
pub(crate) fn ring<C: Clone>(at: C, r: i32, c: RGBColor) -> [Circle<C, i32>; 2] {
    [
        Circle::new(at.clone(), r, c.stroke_width(1)),
        Circle::new(at, r - 1, c.stroke_width(1)),
    ]
}

/// Tick label with as few decimals as the axis span needs.
pub(crate) fn tick_formatter(span: f64) -> impl Fn(&f64) -> String {
    let decimals = if span >= 20.0 {
        0
    } else if span >= 2.0 {
        1
    } else {
        2
    };
    move |v: &f64| {
        let s = format!("{v:.decimals$}");
        // "-0" reads as a glitch on an axis.
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    }
}

/// `15` rather than `15.0`, but `15.5` kept.
pub(crate) fn short(v: f64) -> String {
    if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}
