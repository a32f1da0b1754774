//! The `gcs` binary's command line.

use std::process::Command;

fn gcs(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gcs"))
        .args(args)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (out.status.code(), text)
}

#[test]
fn help_lists_the_groups_and_the_key() {
    let (code, text) = gcs(&["--help"]);
    assert_eq!(code, Some(0));
    for option in [
        "--downlink",
        "--uplink",
        "--interface",
        "--key",
        "--no-key",
        "--speed",
    ] {
        assert!(text.contains(option), "--help lacks {option}:\n{text}");
    }
}

#[test]
fn a_missing_scenario_or_key_is_a_clear_error() {
    let groups = ["--downlink", "239.255.1.1:9", "--uplink", "239.255.1.2:9"];
    let mut args = vec!["/nonexistent/scenario.toml"];
    args.extend(groups);
    args.push("--no-key");
    let (code, text) = gcs(&args);
    assert_eq!(code, Some(2));
    assert!(text.contains("/nonexistent/scenario.toml"), "{text}");
    let mut args = vec!["hils-crossing-patrol"];
    args.extend(groups);
    let (code, text) = gcs(&args);
    assert_eq!(code, Some(2));
    assert!(text.contains("no swarm key"), "{text}");
    assert!(!text.contains("panicked"));
}
