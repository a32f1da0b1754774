//! The recorder's per-connection report of its links, as notes: what each sender gave its link
//! and what was recorded, or what is missing and why.

use std::collections::BTreeMap;

/// Notes for `links` (the `links` object of the recorder's counters file).
pub fn link_notes(links: &serde_json::Value) -> Vec<String> {
    // A sender that reconnected has several connections: its end frame counts them all.
    let mut by_name: BTreeMap<String, Vec<&serde_json::Value>> = BTreeMap::new();
    for c in links["connections"].as_array().into_iter().flatten() {
        by_name.entry(name_of(c)).or_default().push(c);
    }
    // One line for every link that recorded all it was given; one per link that did not.
    let (mut senders, mut frames) = (0u64, 0u64);
    let mut notes = Vec::new();
    for (name, conns) in &by_name {
        match note(name, conns) {
            Ok(given) => {
                senders += 1;
                frames += given;
            }
            Err(problem) => notes.push(problem),
        }
    }
    if senders > 0 {
        notes.insert(
            0,
            format!("recorder links: {senders} sender(s) gave {frames} frames, all recorded"),
        );
    }
    if let Some(n) = links["refused"].as_u64().filter(|n| *n > 0) {
        notes.push(format!(
            "{n} recorder link(s) refused: too many connections"
        ));
    }
    notes
}

fn name_of(c: &serde_json::Value) -> String {
    let senders: Vec<u64> = c["senders"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|s| s.as_u64())
        .collect();
    match senders[..] {
        _ if senders.contains(&u64::from(plant::AIR_ID)) => "plant".into(),
        [id] if id == u64::from(gcs_core::GCS_ID) => "gcs".into(),
        [id] => format!("payload {id}"),
        _ => format!("recorder link {} from {}", c["conn"], c["peer"]),
    }
}

/// `Ok(frames given)` when the link recorded everything, otherwise what is missing and why.
fn note(name: &str, conns: &[&serde_json::Value]) -> Result<u64, String> {
    let sum = |field: &str| -> u64 { conns.iter().filter_map(|c| c[field].as_u64()).sum() };
    let (frames, rejected) = (sum("frames"), sum("rejected"));
    // Recorded from this link, or already from the air (the same datagram, recorded once).
    let recorded = sum("recorded") + sum("duplicates");
    let end = conns.iter().find_map(|c| {
        let e = &c["end"];
        Some((e["given"].as_u64()?, e["dropped"].as_u64()?))
    });
    let Some((given, dropped)) = end else {
        let how = conns
            .iter()
            .filter_map(|c| c["ended"].as_str())
            .next_back()
            .unwrap_or("?");
        return Err(format!(
            "{name}: no end frame on its recorder link ({how}) after {frames} frames, \
             {recorded} recorded: whatever it sent later is missing, how much cannot be told"
        ));
    };
    if recorded == given {
        return Ok(given);
    }
    let mut why = Vec::new();
    if dropped > 0 {
        why.push(format!(
            "{dropped} dropped by the link (queue full or oversize)"
        ));
    }
    let lost = given.saturating_sub(dropped).saturating_sub(frames);
    if lost > 0 {
        why.push(format!("{lost} lost on the way (the link reconnected)"));
    }
    if rejected > 0 {
        why.push(format!("{rejected} rejected by the recorder"));
    }
    Err(format!(
        "{name}: {given} frames given, {recorded} recorded: {}",
        why.join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn complete_and_incomplete_links() {
        let links = serde_json::json!({
            "connections": [
                { "conn": 1, "peer": "127.0.0.1:5", "senders": [101, 0xFFFF_FF01u32],
                  "frames": 10, "recorded": 10, "duplicates": 0, "rejected": 0,
                  "end": { "given": 10, "dropped": 0 }, "ended": "end frame" },
                { "conn": 2, "peer": "127.0.0.1:6", "senders": [103],
                  "frames": 7, "recorded": 4, "duplicates": 3, "rejected": 0,
                  "end": { "given": 9, "dropped": 2 }, "ended": "end frame" },
                { "conn": 3, "peer": "127.0.0.1:7", "senders": [0xFFFF_FF00u32],
                  "frames": 5, "recorded": 0, "duplicates": 5, "rejected": 0,
                  "end": null, "ended": "closed without end frame" },
            ],
            "refused": 0,
        });
        assert_eq!(
            link_notes(&links),
            [
                "recorder links: 1 sender(s) gave 10 frames, all recorded",
                "gcs: no end frame on its recorder link (closed without end frame) after 5 \
                 frames, 5 recorded: whatever it sent later is missing, how much cannot be told",
                "payload 103: 9 frames given, 7 recorded: 2 dropped by the link (queue full or \
                 oversize)",
            ]
        );
    }
}
