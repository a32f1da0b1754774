//! A recorder process killed with SIGKILL leaves a file that reads up to its last flush.
//!
//! The test runs its own binary again as the child (`RECORD_SIGKILL_CHILD` set), lets it
//! record, kills it, and reads what is on disk.

mod common;

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use record::read_file;

const CHILD_ENV: &str = "RECORD_SIGKILL_CHILD";

/// The child: records until killed (or until a cap, so it can never run forever), and after
/// each flush writes how many messages are safe to `<file>.progress`.
#[test]
fn sigkill_child() {
    let Ok(path) = std::env::var(CHILD_ENV) else {
        return; // only meaningful as the child of `killed_recorder_file_reads_back`
    };
    let path = PathBuf::from(path);
    let progress = path.with_extension("progress");
    let mut rec = record::create_file(&path, common::small_config()).unwrap();
    for i in 0..2_000_000u64 {
        common::write_message(&mut rec, i);
        if (i + 1).is_multiple_of(10) {
            rec.flush_chunk().unwrap();
            std::fs::write(&progress, (i + 1).to_string()).unwrap();
        }
    }
    rec.finish().unwrap();
}

#[test]
fn killed_recorder_file_reads_back() {
    let dir = std::env::temp_dir().join(format!("record-kill-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.mcap");
    let progress = path.with_extension("progress");
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "sigkill_child", "--nocapture"])
        .env(CHILD_ENV, &path)
        .spawn()
        .unwrap();

    // Watchdog: fail rather than hang if the child never gets going.
    let deadline = Instant::now() + Duration::from_secs(60);
    let safe = loop {
        let n = std::fs::read_to_string(&progress)
            .ok()
            .and_then(|s| s.parse::<usize>().ok())
            .unwrap_or(0);
        if n >= 500 {
            break n;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("the child recorder made no progress in 60 s (at {n} messages)");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    child.kill().unwrap(); // SIGKILL on Unix: no destructors, no finish
    let status = child.wait().unwrap();
    assert!(!status.success(), "the child finished before it was killed");

    let read = read_file(&path).unwrap();
    assert!(read.truncated, "a killed recording has no footer");
    assert!(
        read.messages.len() >= safe,
        "{} messages read, {safe} were flushed before the kill",
        read.messages.len()
    );
    for (i, m) in read.messages.iter().enumerate() {
        assert_eq!(
            m.log_time_ns,
            i as u64 * 100_000_000,
            "message {i} out of place"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
