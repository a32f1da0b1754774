//! A typed options struct written back as the argv its own parser reads.

use anyhow::{Context, Result, bail};
use clap::ArgAction;
use serde_json::Value;

/// The arguments that make `T`'s parser give back `args`: positionals in their order, then
/// `--long=value` for every option that is set (repeated for a list, the bare flag for a
/// `true` switch). A non-finite number serialises as JSON null and would be left out: the
/// options `hil run` writes are all checked finite before. Field names are clap's argument ids, enum values its kebab-case names —
/// the round-trip tests of each options struct hold the two to that.
pub fn to_argv<T: clap::Args + serde::Serialize>(args: &T) -> Result<Vec<String>> {
    let command = T::augment_args(clap::Command::new("argv"));
    let value = serde_json::to_value(args).context("options that are not text (a path?)")?;
    let Value::Object(fields) = value else {
        bail!("options are not a struct");
    };
    let mut positionals = Vec::new();
    let mut options = Vec::new();
    for arg in command.get_arguments() {
        let id = arg.get_id().as_str();
        let Some(value) = fields.get(id) else {
            bail!("option {id} is not serialised");
        };
        if arg.is_positional() {
            positionals.push(scalar(id, value)?);
            continue;
        }
        let long = format!(
            "--{}",
            arg.get_long().context("an option without a long name")?
        );
        match (arg.get_action(), value) {
            (ArgAction::SetTrue, Value::Bool(true)) => options.push(long),
            (ArgAction::SetTrue, Value::Bool(false)) | (_, Value::Null) => {}
            (_, Value::Array(items)) => {
                for item in items {
                    options.push(format!("{long}={}", scalar(id, item)?));
                }
            }
            // `--long=value`: a value that starts with `-` is not taken for a flag.
            (_, value) => options.push(format!("{long}={}", scalar(id, value)?)),
        }
    }
    positionals.extend(options);
    Ok(positionals)
}

fn scalar(id: &str, value: &Value) -> Result<String> {
    match value {
        Value::String(s) => Ok(s.clone()),
        Value::Number(n) => Ok(n.to_string()),
        Value::Bool(b) => Ok(b.to_string()),
        other => bail!("option {id}: {other} is not one value"),
    }
}
