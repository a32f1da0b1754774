//! The `payload` binary's command line: help, and clear errors for bad configuration.

use std::process::Command;

fn payload(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_payload"))
        .args(args)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (out.status.success(), text)
}

#[test]
fn help_lists_the_links() {
    let (ok, text) = payload(&["--help"]);
    assert!(ok);
    for option in [
        "--id",
        "--plant",
        "--radio",
        "--downlink",
        "--uplink",
        "--key",
        "--speed",
    ] {
        assert!(text.contains(option), "--help lacks {option}:\n{text}");
    }
}

#[test]
fn bad_configuration_is_a_clear_error_not_a_panic() {
    let base = [
        "--radio",
        "air://127.0.0.1:9",
        "--downlink",
        "239.255.1.1:9",
        "--uplink",
        "239.255.1.2:9",
    ];
    let cases: [(&[&str], &str); 4] = [
        (&["--no-key"], "--id is required"),
        (
            &["--id", "1", "--no-key", "--plant", "tcp://x"],
            "expected `shm` or `udp://HOST:PORT`",
        ),
        (&["--id", "1"], "no swarm key"),
        (
            &["--id", "1", "--key", "/nonexistent/key"],
            "/nonexistent/key",
        ),
    ];
    for (extra, expected) in cases {
        let args: Vec<&str> = base.iter().copied().chain(extra.iter().copied()).collect();
        let (ok, text) = payload(&args);
        assert!(!ok, "{args:?} should fail");
        assert!(
            text.contains(expected),
            "{args:?}: expected {expected:?} in:\n{text}"
        );
        assert!(!text.contains("panicked"), "{args:?} panicked:\n{text}");
    }
    let (ok, text) = payload(&[
        "--id",
        "1",
        "--no-key",
        "--radio",
        "ftp://x",
        "--downlink",
        "239.255.1.1:9",
        "--uplink",
        "239.255.1.2:9",
    ]);
    assert!(!ok);
    assert!(
        text.contains("expected `air://HOST:PORT` or `multicast://GROUP:PORT`"),
        "{text}"
    );
}
