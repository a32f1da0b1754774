//! Positions in the source: byte offset ↔ field path ↔ line and column.
//!
//! The document is parsed once more into toml's spanned `DeTable`. A serde error carries only a
//! byte span: [`path_at`] finds the field at that offset. A semantic error carries only a field
//! path: [`span_of`] finds where that field is written (or, for a defaulted field, where its
//! nearest written parent is).

use std::fmt;
use std::ops::Range;

use toml::de::{DeTable, DeValue};

/// One step of a field path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Seg {
    Key(String),
    Index(usize),
}

/// A dotted field path such as `uav[3].route[1]`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub(crate) struct FieldPath(pub Vec<Seg>);

impl FieldPath {
    pub fn root() -> Self {
        Self(Vec::new())
    }

    /// This path followed by a key.
    pub fn key(&self, k: &str) -> Self {
        let mut p = self.clone();
        p.0.push(Seg::Key(k.to_owned()));
        p
    }

    /// This path followed by an array index.
    pub fn index(&self, i: usize) -> Self {
        let mut p = self.clone();
        p.0.push(Seg::Index(i));
        p
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Seg::Key(k) if i == 0 => f.write_str(k)?,
                Seg::Key(k) => write!(f, ".{k}")?,
                Seg::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// `outer` covers all of `inner` (an empty `inner` at `outer`'s start counts).
fn contains(outer: &Range<usize>, inner: &Range<usize>) -> bool {
    if inner.is_empty() {
        outer.contains(&inner.start) || outer.start == inner.start
    } else {
        outer.start <= inner.start && inner.end <= outer.end
    }
}

/// The path of the deepest key or value whose span covers `span`. An error spanning the whole
/// document (a missing top-level key) has the empty path.
pub(crate) fn path_at(doc: &DeTable<'_>, span: Range<usize>) -> FieldPath {
    let mut out = Vec::new();
    in_table(doc, &span, &mut out);
    FieldPath(out)
}

// Table spans cover only the `[header]`, and an array of tables spans only its first header, so
// containers are always searched, whatever their own span says.
fn in_table(t: &DeTable<'_>, pos: &Range<usize>, out: &mut Vec<Seg>) -> bool {
    for (k, v) in t.iter() {
        out.push(Seg::Key(k.get_ref().to_string()));
        if contains(&k.span(), pos) || in_value(v.get_ref(), v.span(), pos, out) {
            return true;
        }
        out.pop();
    }
    false
}

fn in_value(v: &DeValue<'_>, span: Range<usize>, pos: &Range<usize>, out: &mut Vec<Seg>) -> bool {
    match v {
        DeValue::Table(t) => in_table(t, pos, out) || contains(&span, pos),
        DeValue::Array(a) => {
            for (i, item) in a.iter().enumerate() {
                out.push(Seg::Index(i));
                if in_value(item.get_ref(), item.span(), pos, out) {
                    return true;
                }
                out.pop();
            }
            // The brackets or the space between elements of an inline array.
            !matches!(
                a.iter().next().map(|x| x.get_ref()),
                Some(DeValue::Table(_))
            ) && contains(&span, pos)
        }
        _ => contains(&span, pos),
    }
}

/// For a syntax error, where the document has no value at `pos`: the field written on that line
/// (`key = ...`) inside the table whose header comes last before `pos`.
pub(crate) fn path_near(doc: &DeTable<'_>, text: &str, span: Range<usize>) -> FieldPath {
    let pos = span.start;
    let found = path_at(doc, span);
    if !found.0.is_empty() {
        return found;
    }
    let mut best: Option<(usize, Vec<Seg>)> = None;
    headers(doc, text, pos, &mut Vec::new(), &mut best);
    let mut path = FieldPath(best.map(|(_, p)| p).unwrap_or_default());
    let pos = floor_char_boundary(text, pos.min(text.len()));
    let line_start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let line = text[line_start..].lines().next().unwrap_or("");
    if let Some((key, _)) = line.split_once('=') {
        let key = key.trim();
        if !key.is_empty()
            && key
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
        {
            for k in key.split('.') {
                path = path.key(k);
            }
        }
    }
    path
}

/// The table header (`[t]` or `[[t]]`) that starts last before `pos`.
fn headers(
    t: &DeTable<'_>,
    text: &str,
    pos: usize,
    at: &mut Vec<Seg>,
    best: &mut Option<(usize, Vec<Seg>)>,
) {
    for (k, v) in t.iter() {
        at.push(Seg::Key(k.get_ref().to_string()));
        match v.get_ref() {
            DeValue::Table(inner) => {
                let start = v.span().start;
                if start <= pos
                    && is_header(text, start)
                    && best.as_ref().is_none_or(|(b, _)| start >= *b)
                {
                    *best = Some((start, at.clone()));
                }
                headers(inner, text, pos, at, best);
            }
            DeValue::Array(a) => {
                for (i, item) in a.iter().enumerate() {
                    if let DeValue::Table(inner) = item.get_ref() {
                        at.push(Seg::Index(i));
                        let start = item.span().start;
                        if start <= pos
                            && is_header(text, start)
                            && best.as_ref().is_none_or(|(b, _)| start >= *b)
                        {
                            *best = Some((start, at.clone()));
                        }
                        headers(inner, text, pos, at, best);
                        at.pop();
                    }
                }
            }
            _ => {}
        }
        at.pop();
    }
}

/// Inline tables and dotted keys make tables too; only `[header]` tables enclose later lines.
fn is_header(text: &str, start: usize) -> bool {
    text.get(start..).is_some_and(|t| t.starts_with('['))
}

/// Where `path` is written: the value's span, or that of its nearest written ancestor.
pub(crate) fn span_of(doc: &DeTable<'_>, path: &FieldPath) -> Range<usize> {
    let mut best = 0..0;
    let mut cur: Option<&DeValue<'_>> = None;
    for seg in &path.0 {
        let next = match (seg, cur) {
            (Seg::Key(k), None) => doc.get(k.as_str()),
            (Seg::Key(k), Some(DeValue::Table(t))) => t.get(k.as_str()),
            (Seg::Index(i), Some(DeValue::Array(a))) => a.get(*i),
            _ => None,
        };
        let Some(next) = next else { break };
        best = next.span();
        cur = Some(next.get_ref());
    }
    best
}

/// 1-based line and column (in characters) of byte `pos`.
pub(crate) fn line_col(text: &str, pos: usize) -> (usize, usize) {
    let pos = floor_char_boundary(text, pos.min(text.len()));
    let before = &text[..pos];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

fn floor_char_boundary(text: &str, mut pos: usize) -> usize {
    while pos > 0 && !text.is_char_boundary(pos) {
        pos -= 1;
    }
    pos
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "name = \"x\"\n[params]\nsample_hz = 10\n[[uav]]\nid = 1\n[[uav]]\nid = 2\nroute = [[1, 2], [3, 4]]\n";

    #[test]
    fn offsets_map_to_paths_and_back() {
        let doc = DeTable::parse(SRC).unwrap();
        let doc = doc.get_ref();
        let at = |needle: &str| SRC.find(needle).unwrap();
        let one = |pos: usize| pos..pos + 1;
        assert_eq!(path_at(doc, one(at("10"))).to_string(), "params.sample_hz");
        assert_eq!(path_at(doc, one(at("id = 2"))).to_string(), "uav[1].id");
        assert_eq!(
            path_at(doc, one(at("3, 4"))).to_string(),
            "uav[1].route[1][0]"
        );
        assert_eq!(
            path_at(doc, at("[1, 2]")..at(", [3, 4]")).to_string(),
            "uav[1].route[0]"
        );
        assert_eq!(path_at(doc, 0..SRC.len()).to_string(), "");
        let p = FieldPath::root().key("uav").index(1).key("route").index(1);
        assert_eq!(span_of(doc, &p).start, at("[3, 4]"));
        // A defaulted field points at its table.
        let p = FieldPath::root().key("params").key("command_hz");
        assert_eq!(span_of(doc, &p).start, at("[params]"));
    }

    #[test]
    fn syntax_errors_find_the_key_on_their_line() {
        let src =
            "plant = { gps_noise_m = 1.0 }\n[[uav]]\nid = 1\n[[uav]]\nid = 2\nmode = \"patrol\n";
        let (doc, errors) = DeTable::parse_recoverable(src);
        let span = errors[0].span().unwrap();
        assert_eq!(
            path_near(doc.get_ref(), src, span).to_string(),
            "uav[1].mode"
        );
        let src = "name = \"x\"\nduration_s = = 3\n";
        let (doc, errors) = DeTable::parse_recoverable(src);
        let span = errors[0].span().unwrap();
        assert_eq!(
            path_near(doc.get_ref(), src, span).to_string(),
            "duration_s"
        );
    }

    #[test]
    fn line_and_column_are_one_based_characters() {
        assert_eq!(line_col("ab\ncd", 0), (1, 1));
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
        assert_eq!(line_col("é = 1\nx", 4), (1, 4));
    }
}
