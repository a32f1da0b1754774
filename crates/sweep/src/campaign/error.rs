//! Errors of a campaign: each names the file, line, column and field, like
//! `scenario::ScenarioErrors`.

use std::fmt;

/// One problem with a campaign, at one place of its file when it has one.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CampaignError {
    /// The campaign file as given to [`super::Campaign::parse`] (`builtin:NAME.toml` for a
    /// built-in).
    pub file: String,
    /// 1-based line; 0 when the problem has no place in the file (a run index out of range).
    pub line: usize,
    /// 1-based column, in characters; 0 with `line`.
    pub column: usize,
    /// Dotted path of the field (`uavs.count`, `axes."network.loss"[2]`); empty when the
    /// problem is not inside any field.
    pub field: String,
    /// What is wrong, and where useful, what would be right.
    pub message: String,
}

impl fmt::Display for CampaignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:", self.file)?;
        if self.line > 0 {
            write!(f, "{}:{}:", self.line, self.column)?;
        }
        f.write_str(" ")?;
        if !self.field.is_empty() {
            write!(f, "{}: ", self.field)?;
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for CampaignError {}

/// Every problem found in one campaign file, in file order. Never empty when returned.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CampaignErrors(pub Vec<CampaignError>);

impl CampaignErrors {
    /// The problems, in file order.
    pub fn iter(&self) -> std::slice::Iter<'_, CampaignError> {
        self.0.iter()
    }

    /// How many problems.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// No problem at all (never true for a returned error).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl From<CampaignError> for CampaignErrors {
    fn from(e: CampaignError) -> Self {
        CampaignErrors(vec![e])
    }
}

/// One problem per line, `file:line:col: field: message`.
impl fmt::Display for CampaignErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for CampaignErrors {}
