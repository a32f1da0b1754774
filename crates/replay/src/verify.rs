//! `hil replay --verify`: every recorded decision made again from its recorded inputs
//! (`avoid::DecisionInputs`) with this build's avoidance, and compared field by field. The same
//! build gives the same decisions bit for bit; a decision that comes out different points at a
//! different build, or at an input the payload used but did not record.

use std::collections::{BTreeMap, BTreeSet};

use record::RecordedMessage;
use serde::Serialize;

/// How many differing decisions are described one by one.
const DESCRIBED: usize = 10;

/// What the verification found.
#[derive(Debug, Default, Serialize)]
pub struct VerifyReport {
    /// Decision records in the recording.
    pub decisions: u64,
    /// UAVs they came from.
    pub uavs: usize,
    /// Made again and identical.
    pub identical: u64,
    /// Recorded without inputs (older recordings, boards of older builds).
    pub without_inputs: u64,
    /// Records that do not parse, or inputs the avoidance refuses.
    pub unreadable: u64,
    /// Made again and different.
    pub differ: u64,
    /// The first few that differ.
    pub first_differences: Vec<Difference>,
    /// The build that made the recording (its MCAP metadata), when it says.
    pub recorded_by: Option<String>,
    /// The build verifying it.
    pub verified_by: String,
}

/// One decision that did not come out the same.
#[derive(Debug, Serialize)]
pub struct Difference {
    /// The UAV that made it.
    pub uav: u32,
    /// Its log time (sim s).
    pub t_s: f64,
    /// The top-level fields of the decision that differ.
    pub fields: Vec<String>,
}

impl VerifyReport {
    /// Every decision with inputs came out the same (and there was at least one).
    pub fn reproduced(&self) -> bool {
        self.differ == 0 && self.unreadable == 0 && self.identical > 0
    }

    /// For a person.
    pub fn render(&self) -> String {
        let mut s = format!(
            "verify: {} decision(s) of {} UAV(s) made again from their recorded inputs: {} identical, {} different",
            self.decisions, self.uavs, self.identical, self.differ
        );
        if self.without_inputs > 0 {
            s += &format!(
                ", {} recorded without inputs (not checked)",
                self.without_inputs
            );
        }
        if self.unreadable > 0 {
            s += &format!(", {} unreadable", self.unreadable);
        }
        s.push('\n');
        match &self.recorded_by {
            Some(b) if *b != self.verified_by => {
                s += &format!(
                    "  recorded by {b}, verified with {}: another build\n",
                    self.verified_by
                )
            }
            Some(b) => s += &format!("  recorded and verified by {b}\n"),
            None => s += "  the recording does not say which build made it\n",
        }
        for d in &self.first_differences {
            s += &format!(
                "  UAV {} at {:.2} s: {} differ\n",
                d.uav,
                d.t_s,
                d.fields.join(", ")
            );
        }
        if self.differ > 0 {
            s += "  (a different build of the avoidance, or an input the payload used but did not record)\n";
        }
        s
    }
}

/// Makes every recorded decision again (see the module docs); `metadata` is the recording's
/// (see [`record::read_metadata`]).
pub fn verify(
    messages: &[RecordedMessage],
    metadata: &[(String, BTreeMap<String, String>)],
) -> VerifyReport {
    let mut report = VerifyReport {
        recorded_by: metadata
            .iter()
            .find(|(name, _)| name == recorder::build::BUILD_METADATA)
            .map(|(_, m)| recorder::build::describe_build(m)),
        verified_by: recorder::build::describe_build(&recorder::build::build_metadata()),
        ..VerifyReport::default()
    };
    let mut uavs = BTreeSet::new();
    for m in messages {
        let Some(record::topics::Topic::UavDecision(id)) = record::topics::Topic::parse(&m.topic)
        else {
            continue;
        };
        report.decisions += 1;
        uavs.insert(id);
        let Ok(record) = m.json::<avoid::DecisionRecord>() else {
            report.unreadable += 1;
            continue;
        };
        let Some(inputs) = &record.inputs else {
            report.without_inputs += 1;
            continue;
        };
        let Ok(again) = payload_core::decide_again(inputs) else {
            report.unreadable += 1;
            continue;
        };
        if again == record.decision {
            report.identical += 1;
            continue;
        }
        report.differ += 1;
        if report.first_differences.len() < DESCRIBED {
            report.first_differences.push(Difference {
                uav: id,
                t_s: m.log_time_ns as f64 * 1e-9,
                fields: differing_fields(&record.decision, &again),
            });
        }
    }
    report.uavs = uavs.len();
    report
}

fn differing_fields(a: &avoid::Decision, b: &avoid::Decision) -> Vec<String> {
    let (a, b) = (serde_json::to_value(a), serde_json::to_value(b));
    let (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) = (a, b) else {
        return vec!["(the whole decision)".into()];
    };
    a.iter()
        .filter(|(k, v)| b.get(*k) != Some(*v))
        .map(|(k, _)| k.clone())
        .collect()
}
