//! Inspection helpers for the plot tests: temporary directories, PNG pixels, SVG structure and text.

#![allow(dead_code)]

use plots::SIZE;
use std::path::PathBuf;

/// A fresh directory per test, so the tests run in parallel.
pub struct TempDir(pub PathBuf);
impl TempDir {
    pub fn new(name: &str) -> Self {
        let p = std::env::temp_dir().join(format!("plots-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        Self(p)
    }
}
impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Decoded RGB pixels of a PNG file, after checking the signature and the IHDR size bytes.
pub struct Image {
    pub w: usize,
    pub h: usize,
    rgb: Vec<u8>,
}
impl Image {
    pub fn load(bytes: &[u8]) -> Self {
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
        assert_eq!(&bytes[12..16], b"IHDR");
        let be = |o: usize| u32::from_be_bytes(bytes[o..o + 4].try_into().unwrap());
        assert_eq!((be(16), be(20)), SIZE, "IHDR width/height");
        let mut r = png::Decoder::new(bytes).read_info().unwrap();
        let mut rgb = vec![0; r.output_buffer_size()];
        let info = r.next_frame(&mut rgb).unwrap();
        assert_eq!((info.width, info.height), SIZE);
        assert_eq!(info.color_type, png::ColorType::Rgb);
        Self {
            w: info.width as usize,
            h: info.height as usize,
            rgb,
        }
    }
    pub fn px(&self, x: usize, y: usize) -> (u8, u8, u8) {
        let i = (y * self.w + x) * 3;
        (self.rgb[i], self.rgb[i + 1], self.rgb[i + 2])
    }
    /// Pixels of exactly colour `c` in the rectangle x0..x1, y0..y1, with their bounding box.
    pub fn find(
        &self,
        c: (u8, u8, u8),
        x0: usize,
        x1: usize,
        y0: usize,
        y1: usize,
    ) -> (usize, [usize; 4]) {
        let mut n = 0;
        let mut bb = [usize::MAX, 0, usize::MAX, 0];
        for y in y0..y1.min(self.h) {
            for x in x0..x1.min(self.w) {
                if self.px(x, y) == c {
                    n += 1;
                    bb = [bb[0].min(x), bb[1].max(x), bb[2].min(y), bb[3].max(y)];
                }
            }
        }
        (n, bb)
    }
}

/// Valid-ish XML: one root `<svg>`, and every opened element closed in order.
pub fn check_svg(svg: &str) {
    assert!(svg.trim_start().starts_with("<svg"), "starts with <svg");
    assert!(svg.trim_end().ends_with("</svg>"), "ends with </svg>");
    let mut stack: Vec<&str> = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        let end = rest[i..].find('>').expect("unterminated tag") + i;
        let tag = &rest[i + 1..end];
        if !tag.starts_with('?') && !tag.starts_with('!') {
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(stack.pop(), Some(name.trim()), "closing tag matches");
            } else if !tag.ends_with('/') {
                stack.push(tag.split_whitespace().next().unwrap());
            }
        }
        rest = &rest[end + 1..];
    }
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
    assert!(
        !svg.contains("NaN") && !svg.contains("inf"),
        "no non-finite coordinates"
    );
}

/// The trimmed contents of the SVG's `<text>` elements (plotters puts them on their own line).
pub fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..t.find("</text>")?];
            Some(body.trim().to_string())
        })
        .collect()
}

pub fn has_text(svg: &str, s: &str) -> bool {
    texts(svg).iter().any(|t| t == s)
}

/// A y-axis tick label (right-aligned text, unlike the centred x ticks).
pub fn has_y_tick(svg: &str, s: &str) -> bool {
    svg.split("<text").skip(1).any(|t| {
        let (Some(open), Some(close)) = (t.find('>'), t.find("</text>")) else {
            return false;
        };
        t[..open].contains("text-anchor=\"end\"") && t[open + 1..close].trim() == s
    })
}

pub fn has_text_starting(svg: &str, s: &str) -> bool {
    texts(svg).iter().any(|t| t.starts_with(s))
}

/// Highest minus lowest y-axis tick value (0 with fewer than two numeric ticks).
pub fn y_tick_span(svg: &str) -> f64 {
    let ticks: Vec<f64> = svg
        .split("<text")
        .skip(1)
        .filter_map(|t| {
            let (open, close) = (t.find('>')?, t.find("</text>")?);
            if !t[..open].contains("text-anchor=\"end\"") {
                return None;
            }
            t[open + 1..close].trim().parse().ok()
        })
        .collect();
    let (lo, hi) = ticks
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &v| {
            (a.0.min(v), a.1.max(v))
        });
    if ticks.len() < 2 { 0.0 } else { hi - lo }
}
