//! Commands typed by hand at the GCS: `launch all`, `land 113 112`, `hold all`, `resume 102`,
//! `recover all`, `start all`.

use proto::gcs_to_uav::{Command, Target};

/// Parses one typed line into a command and its target.
pub fn parse(line: &str) -> Result<(Target, Command), String> {
    let mut words = line.split_whitespace();
    let verb = words.next().ok_or("empty command")?;
    let command = match verb {
        "launch" => Command::Launch,
        "start" => Command::StartMission,
        "recover" => Command::Recover,
        "land" => Command::Land,
        "hold" => Command::Hold,
        "resume" => Command::Resume,
        other => {
            return Err(format!(
                "unknown command {other:?} (launch, start, recover, land, hold, resume)"
            ));
        }
    };
    let rest: Vec<&str> = words.collect();
    let target = match rest.as_slice() {
        [] | ["all"] => Target::All,
        ids => Target::Ids(
            ids.iter()
                .map(|w| {
                    w.parse::<u32>()
                        .map_err(|_| format!("{w:?} is not a UAV id"))
                })
                .collect::<Result<_, _>>()?,
        ),
    };
    Ok((target, command))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_commands_parse() {
        assert_eq!(
            parse("land 113 112"),
            Ok((Target::Ids(vec![113, 112]), Command::Land))
        );
        assert_eq!(parse("hold all"), Ok((Target::All, Command::Hold)));
        assert_eq!(parse("launch"), Ok((Target::All, Command::Launch)));
        assert!(parse("fly 1").unwrap_err().contains("unknown command"));
        assert!(parse("land x").unwrap_err().contains("not a UAV id"));
    }
}
