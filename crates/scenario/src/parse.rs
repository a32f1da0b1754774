//! Text → scenario (with every error located) and scenario → text.

use std::path::Path;

use serde::Deserialize;
use toml::de::DeTable;

use crate::error::{ErrorKind, LoadError, ScenarioError, ScenarioErrors};
use crate::file::FileScenario;
use crate::model::Scenario;
use crate::spans;
use crate::validate;

/// Parses and validates a scenario. `source_name` is used only in error messages (a path, or
/// `builtin:NAME`).
///
/// Syntax errors are all reported (toml recovers between lines); a schema error (unknown key,
/// wrong type, missing key) stops at the first; semantic errors are all reported.
pub fn parse(source_name: &str, text: &str) -> Result<Scenario, ScenarioErrors> {
    let at = |pos: usize, field: String, message: String, kind| {
        let (line, column) = spans::line_col(text, pos);
        ScenarioError {
            file: source_name.to_owned(),
            line,
            column,
            field,
            message,
            kind,
        }
    };
    let (doc, syntax) = DeTable::parse_recoverable(text);
    if !syntax.is_empty() {
        let errors = syntax
            .iter()
            .map(|e| {
                let span = e.span().unwrap_or(0..0);
                at(
                    span.start,
                    spans::path_near(doc.get_ref(), text, span.clone()).to_string(),
                    e.message().to_owned(),
                    ErrorKind::Syntax,
                )
            })
            .collect();
        return Err(ScenarioErrors(errors));
    }
    // Deserialize from the tree already parsed (a clone: the spans are still needed below).
    let file = match FileScenario::deserialize(toml::de::Deserializer::from(doc.clone())) {
        Ok(f) => f,
        Err(e) => {
            let span = e.span().unwrap_or(0..text.len());
            // An empty span is the document itself (toml gives the root table 0..0): a missing
            // top-level key, which belongs to no field.
            let field = if span.is_empty() {
                spans::FieldPath::root()
            } else {
                spans::path_at(doc.get_ref(), span.clone())
            };
            let pos = span.start;
            return Err(ScenarioErrors(vec![at(
                pos,
                field.to_string(),
                e.message().trim_end().to_owned(),
                ErrorKind::Schema,
            )]));
        }
    };
    let (scenario, issues) = validate::build(file);
    if issues.is_empty() {
        return Ok(scenario);
    }
    let mut errors: Vec<(usize, ScenarioError)> = issues
        .into_iter()
        .map(|i| {
            let pos = spans::span_of(doc.get_ref(), &i.path).start;
            (
                pos,
                at(pos, i.path.to_string(), i.message, ErrorKind::Semantic),
            )
        })
        .collect();
    // File order reads best; the sort is stable, so problems at one place keep check order.
    errors.sort_by_key(|(pos, _)| *pos);
    Err(ScenarioErrors(errors.into_iter().map(|(_, e)| e).collect()))
}

/// Reads and parses a scenario file; errors name the file as given.
pub fn load(path: &Path) -> Result<Scenario, LoadError> {
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse(&path.display().to_string(), &text).map_err(LoadError::Invalid)
}

impl Scenario {
    /// The scenario as a TOML document that [`parse`] reads back to an equal scenario
    /// (without the comments of a hand-written file).
    pub fn to_toml(&self) -> String {
        // Every field has a TOML form (seeds are written as i64 bits), so this cannot fail; the
        // fallback is still text rather than a panic.
        toml::to_string(&FileScenario::from(self))
            .unwrap_or_else(|e| format!("# cannot write this scenario: {e}\n"))
    }
}
