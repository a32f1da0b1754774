//! The official Python `mcap` reader reads our files completely.
//!
//! Needs `python3` with `pip install mcap`; without them the test prints a notice and passes
//! (CI installs the module).

mod common;

use std::collections::BTreeMap;
use std::process::Command;

use record::{RecorderConfig, topics};

#[test]
fn python_mcap_reads_every_message() {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/read_with_python.py");
    let probe = Command::new("python3")
        .args(["-c", "import mcap.reader"])
        .output();
    match probe {
        Ok(out) if out.status.success() => {}
        // CI installs the reader (.ci/run), so there a missing reader is a failure, not a skip.
        _ if std::env::var_os("CI").is_some() => {
            panic!("CI is set but python3 with the `mcap` module is not found (pip install mcap)")
        }
        _ => {
            eprintln!("SKIPPED: python3 with the `mcap` module not found (pip install mcap)");
            return;
        }
    }

    let dir = std::env::temp_dir().join(format!("record-py-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.mcap");
    let config = RecorderConfig {
        chunk_size: 8 * 1024,
        ..RecorderConfig::default()
    };
    let mut rec = record::create_file(&path, config).unwrap();
    for i in 0..400 {
        common::write_message(&mut rec, i);
        if i.is_multiple_of(50) {
            let t = i * 100_000_000;
            rec.write_frame_transforms(t, &[("uav/113".to_owned(), [i as f64, 0.0, 60.0])])
                .unwrap();
            rec.write_scene_update(t, &[(113u32, [i as f64, 0.0, 60.0], 15.0)], &[])
                .unwrap();
            rec.write_raw_with_encoding(topics::NET_REJECTED, "swarm-hil/v1", t, b"\x00bad")
                .unwrap();
        }
    }
    let counts = rec.counts().clone();
    rec.finish().unwrap();

    let out = Command::new("python3")
        .arg(script)
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "python reader failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let read: BTreeMap<String, u64> = serde_json::from_value(report["counts"].clone()).unwrap();
    let summary: BTreeMap<String, u64> =
        serde_json::from_value(report["summary_counts"].clone()).unwrap();
    assert_eq!(read, counts);
    assert_eq!(summary, counts);
    let json_topics: u64 = counts
        .iter()
        .filter(|(t, _)| !t.starts_with("/net/"))
        .map(|(_, n)| n)
        .sum();
    assert_eq!(report["json_ok"], json_topics);
    assert_eq!(report["json_bad"], 0);
    std::fs::remove_dir_all(&dir).unwrap();
}
