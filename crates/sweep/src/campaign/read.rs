//! Reading the campaign TOML with every value located: a small reader over toml's spanned
//! `DeTable` that reports unknown keys, wrong types and bad ranges at file:line:column with the
//! field's dotted path, and keeps going so that one pass reports every problem.

use std::ops::Range as Span;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::error::CampaignError;
use super::model::Range;

/// A located value of the document.
pub(crate) type Val<'i> = Spanned<DeValue<'i>>;

/// A check on one number: `Err(message)` when it does not fit.
pub(crate) type Check = fn(f64) -> Result<(), String>;

pub(crate) fn non_negative(v: f64) -> Result<(), String> {
    if v >= 0.0 {
        Ok(())
    } else {
        Err(format!("must be >= 0, got {v}"))
    }
}

pub(crate) fn positive(v: f64) -> Result<(), String> {
    if v > 0.0 {
        Ok(())
    } else {
        Err(format!("must be > 0, got {v}"))
    }
}

pub(crate) fn share(v: f64) -> Result<(), String> {
    if (0.0..=1.0).contains(&v) {
        Ok(())
    } else {
        Err(format!("must be in [0, 1], got {v}"))
    }
}

/// `parent.key`, quoting a key that contains a dot (`axes."network.loss"`).
pub(crate) fn join(parent: &str, key: &str) -> String {
    let key = if key.contains('.') || key.is_empty() {
        format!("\"{key}\"")
    } else {
        key.to_owned()
    };
    if parent.is_empty() {
        key
    } else {
        format!("{parent}.{key}")
    }
}

/// The entries of a table in file order (toml's map does not keep it).
pub(crate) fn entries<'a, 'i>(
    t: &'a DeTable<'i>,
) -> Vec<(&'a Spanned<std::borrow::Cow<'i, str>>, &'a Val<'i>)> {
    let mut v: Vec<_> = t.iter().collect();
    v.sort_by_key(|(k, _)| k.span().start);
    v
}

fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a datetime",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// The errors of one file, and the text to place them in.
pub(crate) struct Reader<'t> {
    file: String,
    text: &'t str,
    errors: Vec<(usize, CampaignError)>,
}

impl<'t> Reader<'t> {
    pub fn new(file: &str, text: &'t str) -> Self {
        Reader {
            file: file.to_owned(),
            text,
            errors: Vec::new(),
        }
    }

    /// The error at byte `pos`, without recording it.
    pub fn error(&self, pos: usize, field: &str, message: impl Into<String>) -> CampaignError {
        let (line, column) = line_col(self.text, pos);
        CampaignError {
            file: self.file.clone(),
            line,
            column,
            field: field.to_owned(),
            message: message.into(),
        }
    }

    /// Records an error at `span`.
    pub fn fail(&mut self, span: Span<usize>, field: &str, message: impl Into<String>) {
        let e = self.error(span.start, field, message);
        self.errors.push((span.start, e));
    }

    /// The text being read.
    pub fn text(&self) -> &'t str {
        self.text
    }

    pub fn error_count(&self) -> usize {
        self.errors.len()
    }

    pub fn has_errors(&self) -> bool {
        !self.errors.is_empty()
    }

    /// The errors in file order (problems at one place keep the order they were found in).
    pub fn into_errors(mut self) -> Vec<CampaignError> {
        self.errors.sort_by_key(|(pos, _)| *pos);
        self.errors.into_iter().map(|(_, e)| e).collect()
    }

    /// Reports every key of `t` that is not in `allowed`.
    pub fn known_keys(&mut self, t: &DeTable<'_>, path: &str, allowed: &[&str]) {
        for (k, _) in entries(t) {
            if !allowed.contains(&k.get_ref().as_ref()) {
                let list = allowed
                    .iter()
                    .map(|a| format!("`{a}`"))
                    .collect::<Vec<_>>()
                    .join(", ");
                self.fail(
                    k.span(),
                    &join(path, k.get_ref()),
                    format!("unknown field `{}`, expected one of {list}", k.get_ref()),
                );
            }
        }
    }

    /// A sub-table (absent: `None`; not a table: an error and `None`).
    pub fn table<'a, 'i>(
        &mut self,
        t: &'a DeTable<'i>,
        key: &str,
        path: &str,
    ) -> Option<&'a DeTable<'i>> {
        let v = t.get(key)?;
        match v.get_ref() {
            DeValue::Table(inner) => Some(inner),
            other => {
                self.wrong(v, &join(path, key), "a table", other);
                None
            }
        }
    }

    fn wrong(&mut self, v: &Val<'_>, field: &str, expected: &str, got: &DeValue<'_>) {
        self.fail(
            v.span(),
            field,
            format!("invalid type: {}, expected {expected}", type_name(got)),
        );
    }

    pub fn string(&mut self, t: &DeTable<'_>, key: &str, path: &str) -> Option<String> {
        let v = t.get(key)?;
        match v.get_ref() {
            DeValue::String(s) => Some(s.to_string()),
            other => {
                self.wrong(v, &join(path, key), "a string", other);
                None
            }
        }
    }

    /// A number (integer or float) checked by `check`.
    pub fn number_value(&mut self, v: &Val<'_>, field: &str, check: Check) -> Option<f64> {
        let x = match v.get_ref() {
            DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
                .ok()
                .map(|i| i as f64),
            DeValue::Float(f) => f.as_str().parse::<f64>().ok(),
            other => {
                self.wrong(v, field, "a number", other);
                return None;
            }
        };
        let Some(x) = x.filter(|x| x.is_finite()) else {
            self.fail(v.span(), field, "must be a finite number");
            return None;
        };
        match check(x) {
            Ok(()) => Some(x),
            Err(m) => {
                self.fail(v.span(), field, m);
                None
            }
        }
    }

    pub fn number(&mut self, t: &DeTable<'_>, key: &str, path: &str, check: Check) -> Option<f64> {
        let v = t.get(key)?;
        self.number_value(v, &join(path, key), check)
    }

    /// An integer that is at least `min`.
    pub fn int_value(&mut self, v: &Val<'_>, field: &str, min: i64) -> Option<i64> {
        let x = match v.get_ref() {
            DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix()).ok(),
            other => {
                self.wrong(v, field, "an integer", other);
                return None;
            }
        };
        let Some(x) = x else {
            self.fail(v.span(), field, "integer out of range");
            return None;
        };
        if x < min {
            self.fail(v.span(), field, format!("must be >= {min}, got {x}"));
            return None;
        }
        Some(x)
    }

    pub fn int(&mut self, t: &DeTable<'_>, key: &str, path: &str, min: i64) -> Option<i64> {
        let v = t.get(key)?;
        self.int_value(v, &join(path, key), min)
    }

    /// A seed: any TOML integer, negative ones taken as the u64 with the same bits.
    pub fn seed(&mut self, t: &DeTable<'_>, key: &str, path: &str) -> Option<u64> {
        self.int(t, key, path, i64::MIN).map(|v| v as u64)
    }

    /// `x` (fixed) or `[lo, hi]` (uniform), each number checked by `check`, lo <= hi.
    pub fn frange(
        &mut self,
        t: &DeTable<'_>,
        key: &str,
        path: &str,
        check: Check,
    ) -> Option<Range<f64>> {
        let v = t.get(key)?;
        let field = join(path, key);
        self.range_value(
            v,
            &field,
            "a number or a [lo, hi] range of numbers",
            |r, v, f| r.number_value(v, f, check),
        )
    }

    /// `n` (fixed) or `[lo, hi]` (uniform over the integers), each at least `min`, lo <= hi.
    pub fn irange(
        &mut self,
        t: &DeTable<'_>,
        key: &str,
        path: &str,
        min: i64,
    ) -> Option<Range<i64>> {
        let v = t.get(key)?;
        let field = join(path, key);
        self.range_value(
            v,
            &field,
            "an integer or a [lo, hi] range of integers",
            |r, v, f| r.int_value(v, f, min),
        )
    }

    fn range_value<T: PartialOrd + Copy + std::fmt::Display>(
        &mut self,
        v: &Val<'_>,
        field: &str,
        expected: &str,
        mut one: impl FnMut(&mut Self, &Val<'_>, &str) -> Option<T>,
    ) -> Option<Range<T>> {
        match v.get_ref() {
            DeValue::Array(a) => {
                if a.len() != 2 {
                    self.fail(
                        v.span(),
                        field,
                        format!("a range is [lo, hi], got {} elements", a.len()),
                    );
                    return None;
                }
                let lo = one(self, &a[0], &format!("{field}[0]"));
                let hi = one(self, &a[1], &format!("{field}[1]"));
                let (lo, hi) = (lo?, hi?);
                if lo > hi {
                    self.fail(
                        v.span(),
                        field,
                        format!("empty range: lo = {lo} is greater than hi = {hi}"),
                    );
                    return None;
                }
                Some(Range { lo, hi })
            }
            DeValue::Integer(_) | DeValue::Float(_) => {
                one(self, v, field).map(|x| Range { lo: x, hi: x })
            }
            other => {
                self.wrong(v, field, expected, other);
                None
            }
        }
    }

    /// `"name"` or a non-empty list of names, each one of `allowed`.
    pub fn choices(
        &mut self,
        t: &DeTable<'_>,
        key: &str,
        path: &str,
        allowed: &[&str],
    ) -> Option<Vec<String>> {
        let v = t.get(key)?;
        let field = join(path, key);
        let expected = "a name or a non-empty list of names";
        let check = |r: &mut Self, item: &Val<'_>, f: &str| -> Option<String> {
            match item.get_ref() {
                DeValue::String(s) if allowed.contains(&s.as_ref()) => Some(s.to_string()),
                DeValue::String(s) => {
                    let list = allowed
                        .iter()
                        .map(|a| format!("\"{a}\""))
                        .collect::<Vec<_>>()
                        .join(", ");
                    r.fail(
                        item.span(),
                        f,
                        format!("unknown value \"{s}\", expected one of {list}"),
                    );
                    None
                }
                other => {
                    r.wrong(item, f, expected, other);
                    None
                }
            }
        };
        match v.get_ref() {
            DeValue::Array(a) if a.is_empty() => {
                self.fail(v.span(), &field, "needs at least one name");
                None
            }
            DeValue::Array(a) => {
                let out: Vec<Option<String>> = a
                    .iter()
                    .enumerate()
                    .map(|(i, item)| check(self, item, &format!("{field}[{i}]")))
                    .collect();
                out.into_iter().collect()
            }
            _ => check(self, v, &field).map(|s| vec![s]),
        }
    }
}

/// 1-based line and column (in characters) of byte `pos`.
pub(crate) fn line_col(text: &str, pos: usize) -> (usize, usize) {
    let mut pos = pos.min(text.len());
    while pos > 0 && !text.is_char_boundary(pos) {
        pos -= 1;
    }
    let before = &text[..pos];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// A TOML value of the document as a `toml::Value` (datetimes are not used by scenarios).
pub(crate) fn to_value(v: &DeValue<'_>) -> Option<toml::Value> {
    Some(match v {
        DeValue::String(s) => toml::Value::String(s.to_string()),
        DeValue::Integer(i) => {
            toml::Value::Integer(i64::from_str_radix(i.as_str(), i.radix()).ok()?)
        }
        DeValue::Float(f) => toml::Value::Float(f.as_str().parse().ok()?),
        DeValue::Boolean(b) => toml::Value::Boolean(*b),
        DeValue::Datetime(_) => return None,
        DeValue::Array(a) => toml::Value::Array(
            a.iter()
                .map(|x| to_value(x.get_ref()))
                .collect::<Option<Vec<_>>>()?,
        ),
        DeValue::Table(t) => toml::Value::Table(
            entries(t)
                .into_iter()
                .map(|(k, x)| Some((k.get_ref().to_string(), to_value(x.get_ref())?)))
                .collect::<Option<toml::Table>>()?,
        ),
    })
}
