//! The command lines a user types: help texts, `hil check` messages for broken scenario
//! files, the payload's refusals, and `hil keygen`.

mod common;

use std::fs::File;
use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs `program args…` to its end; the watchdog fails the test if it takes more than 30 s
/// (a payload that accepted bad arguments would fly forever).
fn run(program: &Path, args: &[&str]) -> Output {
    let dir = common::out_dir("cli-run");
    let (out_path, err_path) = (dir.join("stdout"), dir.join("stderr"));
    let mut child = Command::new(program)
        .args(args)
        .stdin(Stdio::null())
        .stdout(File::create(&out_path).expect("stdout file"))
        .stderr(File::create(&err_path).expect("stderr file"))
        .spawn()
        .unwrap_or_else(|e| panic!("starting {}: {e}", program.display()));
    let started = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("waiting for the child") {
            break s;
        }
        if started.elapsed() > Duration::from_secs(30) {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "watchdog: `{} {}` still running after 30 s",
                program.display(),
                args.join(" ")
            );
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let o = Output {
        status,
        stdout: std::fs::read(&out_path).unwrap_or_default(),
        stderr: std::fs::read(&err_path).unwrap_or_default(),
    };
    let _ = std::fs::remove_dir_all(&dir);
    o
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A clean failure: non-zero exit, a message, and no panic or backtrace.
fn assert_clean_failure(o: &Output, what: &str) -> String {
    let t = text(o);
    assert!(!o.status.success(), "{what}: exited 0:\n{t}");
    assert_ne!(
        o.status.code(),
        Some(101),
        "{what}: exit 101 is a panic:\n{t}"
    );
    assert!(
        !t.contains("panicked") && !t.contains("RUST_BACKTRACE") && !t.contains("stack backtrace"),
        "{what}: panicked:\n{t}"
    );
    assert!(!t.trim().is_empty(), "{what}: no message");
    t
}

#[test]
fn every_help_exits_zero_and_names_its_options() {
    let b = common::bins();
    let top = run(&b.hil, &["--help"]);
    assert!(top.status.success(), "{}", text(&top));
    let top_text = text(&top);
    let mut cases: Vec<(&Path, Vec<&str>, Vec<&str>)> = vec![
        (
            &b.hil,
            vec!["--help"],
            vec![
                "run",
                "sim",
                "scenarios",
                "scenario",
                "check",
                "plant",
                "record",
                "keygen",
            ],
        ),
        (
            &b.hil,
            vec!["run", "--help"],
            vec![
                "--speed",
                "--out",
                "--key",
                "--base-port",
                "--bridge-uav",
                "--external-uav",
                "--seed",
            ],
        ),
        (
            &b.hil,
            vec!["sim", "--help"],
            vec!["--seed", "--out", "--key"],
        ),
        (&b.hil, vec!["scenarios", "--help"], vec!["Usage"]),
        (&b.hil, vec!["scenario", "show", "--help"], vec!["<NAME>"]),
        (&b.hil, vec!["check", "--help"], vec!["<SCENARIO>"]),
        (
            &b.hil,
            vec!["plant", "--help"],
            vec![
                "--namespace",
                "--air",
                "--bridge",
                "--recorder",
                "--speed",
                "--key",
            ],
        ),
        (
            &b.hil,
            vec!["record", "--help"],
            vec!["--listen", "--downlink", "--uplink", "--out", "--key"],
        ),
        (&b.hil, vec!["keygen", "--help"], vec!["<FILE>"]),
        (
            &b.payload,
            vec!["--help"],
            vec![
                "--id",
                "--plant",
                "--namespace",
                "--radio",
                "--downlink",
                "--uplink",
                "--key",
                "--speed",
            ],
        ),
        (
            &b.gcs,
            vec!["--help"],
            vec!["--downlink", "--uplink", "--key", "--speed"],
        ),
    ];
    cases.extend([
        (b.hil.as_path(), vec!["scenario", "--help"], vec!["show"]),
        (
            b.hil.as_path(),
            vec!["scenario", "show", "--help"],
            vec!["<NAME>"],
        ),
        (
            b.payload.as_path(),
            vec!["keygen", "--help"],
            vec!["<FILE>"],
        ),
    ]);
    if top_text.contains("replay") {
        cases.push((&b.hil, vec!["replay", "--help"], vec!["Usage"]));
    }
    for (program, args, wants) in cases {
        let o = run(program, &args);
        let t = text(&o);
        assert!(
            o.status.success(),
            "{} {args:?}: {}\n{t}",
            program.display(),
            o.status
        );
        for w in wants {
            assert!(
                t.contains(w),
                "{} {args:?} does not mention {w}:\n{t}",
                program.display()
            );
        }
    }
    let list = run(&b.hil, &["scenarios"]);
    assert!(list.status.success());
    for name in common::builtin_names() {
        assert!(
            text(&list).contains(&name),
            "hil scenarios does not list {name}"
        );
    }
}

#[test]
fn hil_check_accepts_builtins_and_locates_errors() {
    let b = common::bins();
    for name in common::builtin_names() {
        let o = run(&b.hil, &["check", &name]);
        assert!(o.status.success(), "hil check {name}: {}", text(&o));
        // The printed TOML is itself a valid file.
        let show = run(&b.hil, &["scenario", "show", &name]);
        assert!(show.status.success(), "hil scenario show {name}");
        let dir = common::out_dir(&format!("check-{name}"));
        let f = common::write_file(&dir, "copy.toml", &String::from_utf8_lossy(&show.stdout));
        let o = run(&b.hil, &["check", &f.display().to_string()]);
        assert!(
            o.status.success(),
            "hil check on `hil scenario show {name}`: {}",
            text(&o)
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    let dir = common::out_dir("check-broken");
    let base = String::from_utf8_lossy(&run(&b.hil, &["scenario", "show", "paper-case3"]).stdout)
        .to_string();
    assert!(
        base.contains("\nseed = 1\n") && base.contains("\nduration_s = 300.0\n"),
        "paper-case3 changed"
    );
    // Line numbers of the edited lines in the file.
    let line_of = |text: &str, needle: &str| {
        text.lines()
            .position(|l| l.starts_with(needle))
            .expect("line present")
            + 1
    };
    let cases: Vec<(&str, String, &str, &str)> = vec![
        ("unknown-key", base.replacen("\nseed = 1\n", "\nseed = 1\ncolour = \"red\"\n", 1), "colour = ", "colour"),
        ("wrong-type", base.replacen("\nduration_s = 300.0\n", "\nduration_s = \"long\"\n", 1), "duration_s = ", "duration_s"),
        ("syntax", base.replacen("\nseed = 1\n", "\nseed = = 1\n", 1), "seed = ", "seed"),
        ("duplicate-id", base.replacen("\nid = 1\n", "\nid = 0\n", 1), "", "id"),
        (
            "start-in-obstacle",
            base.replacen(
                "\n[[uav]]\n",
                "\n[[obstacle]]\nkind = \"circle\"\ncenter = [-250.0, -250.0]\nradius_m = 20.0\n\n[[uav]]\n",
                1,
            ),
            "",
            "start",
        ),
    ];
    for (name, body, line_start, field) in cases {
        let path = common::write_file(&dir, &format!("{name}.toml"), &body);
        let p = path.display().to_string();
        let o = run(&b.hil, &["check", &p]);
        let t = assert_clean_failure(&o, &format!("hil check {name}"));
        let located = t.lines().any(|l| {
            let Some(rest) = l.strip_prefix(&format!("{p}:")) else {
                return false;
            };
            let mut parts = rest.splitn(3, ':');
            let line = parts.next().and_then(|x| x.parse::<usize>().ok());
            let col = parts.next().and_then(|x| x.parse::<usize>().ok());
            let ok_line = line_start.is_empty() || line == Some(line_of(&body, line_start));
            ok_line
                && line.is_some()
                && col.is_some()
                && parts.next().is_some_and(|m| m.contains(field))
        });
        assert!(
            located,
            "hil check {name}: no `{p}:LINE:COLUMN: ...{field}...` line:\n{t}"
        );
    }
    // The exact message of the commonest mistake.
    let p = dir.join("unknown-key.toml").display().to_string();
    let line = line_of(&std::fs::read_to_string(&p).expect("file"), "colour = ");
    let t = text(&run(&b.hil, &["check", &p]));
    let want = format!("{p}:{line}:1: colour: unknown field `colour`, expected one of");
    assert!(t.contains(&want), "want {want:?} in:\n{t}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn payload_refuses_bad_arguments_with_a_message() {
    let b = common::bins();
    let base = common::free_base_port();
    let layout = net::RunLayout::local(base);
    let (down, up) = (layout.downlink.to_string(), layout.uplink.to_string());
    let radio = format!("air://{}", layout.air);
    let groups = ["--downlink", down.as_str(), "--uplink", up.as_str()];
    let with = |extra: &[&str]| -> Vec<String> {
        extra
            .iter()
            .chain(groups.iter())
            .map(|s| s.to_string())
            .collect()
    };
    let cases: Vec<(&str, Vec<String>, &str)> = vec![
        (
            "missing --id",
            with(&["--radio", &radio, "--no-key"]),
            "--id",
        ),
        (
            "bad --plant",
            with(&[
                "--id", "1", "--plant", "bogus", "--radio", &radio, "--no-key",
            ]),
            "--plant",
        ),
        (
            "bad --plant address",
            with(&[
                "--id",
                "1",
                "--plant",
                "udp://nowhere",
                "--radio",
                &radio,
                "--no-key",
            ]),
            "--plant",
        ),
        (
            "bad --radio",
            with(&["--id", "1", "--radio", "carrier-pigeon://x", "--no-key"]),
            "--radio",
        ),
        (
            "missing key",
            with(&["--id", "1", "--radio", &radio]),
            "key",
        ),
        (
            "missing --radio",
            with(&["--id", "1", "--no-key"]),
            "--radio",
        ),
        (
            "missing --uplink",
            vec![
                "--id",
                "1",
                "--radio",
                &radio,
                "--downlink",
                &down,
                "--no-key",
            ]
            .into_iter()
            .map(String::from)
            .collect(),
            "--uplink",
        ),
        (
            "key file missing",
            with(&[
                "--id",
                "1",
                "--radio",
                &radio,
                "--key",
                "/nonexistent/swarm.key",
            ]),
            "/nonexistent/swarm.key",
        ),
    ];
    for (what, args, mention) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = run(&b.payload, &args);
        let t = assert_clean_failure(&o, &format!("payload with {what}"));
        assert!(
            t.contains(mention),
            "payload with {what}: message does not mention {mention}:\n{t}"
        );
    }
}

#[test]
fn keygen_writes_a_private_key_and_never_overwrites() {
    let b = common::bins();
    let dir = common::out_dir("keygen");
    // `payload keygen` is what a board's user runs, with no flight options.
    for (name, bin) in [("hil", &b.hil), ("payload", &b.payload)] {
        let f = dir.join(format!("{name}.key"));
        let p = f.display().to_string();
        let o = run(bin, &["keygen", &p]);
        assert!(o.status.success(), "{name} keygen: {}", text(&o));
        let mode = std::fs::metadata(&f)
            .expect("key file")
            .permissions()
            .mode()
            & 0o777;
        assert_eq!(mode, 0o600, "{name} keygen: key file mode {mode:o}");
        let key = net::read_key(&f).expect("the key reads back");
        let before = std::fs::read(&f).expect("key bytes");
        let again = run(bin, &["keygen", &p]);
        assert_clean_failure(&again, &format!("{name} keygen on an existing file"));
        assert_eq!(
            std::fs::read(&f).expect("key bytes"),
            before,
            "{name} keygen: the key was overwritten"
        );
        assert_eq!(net::read_key(&f).expect("key").to_hex(), key.to_hex());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--speed 0` (or negative) would stop sim time or divide by zero: every process that takes a
/// speed refuses it (`hil sim` runs in virtual time and has none).
#[test]
fn every_process_refuses_a_speed_out_of_range() {
    let b = common::bins();
    let dir = common::out_dir("speed-0");
    let out = dir.display().to_string();
    let layout = net::RunLayout::local(common::free_base_port());
    let (air, down, up) = (
        layout.air.to_string(),
        layout.downlink.to_string(),
        layout.uplink.to_string(),
    );
    let radio = format!("air://{air}");
    for speed in ["0", "-2", "1e-300", "1e9"] {
        // `--speed=-2`: after a separate `--speed`, clap would read "-2" as a flag.
        let speed_arg = format!("--speed={speed}");
        let s = speed_arg.as_str();
        let cases: Vec<(&str, &std::path::Path, Vec<&str>)> = vec![
            ("hil run", &b.hil, vec!["run", s, "--out", &out]),
            (
                "hil plant",
                &b.hil,
                vec![
                    "plant",
                    "paper-case4",
                    "--namespace",
                    "speed0",
                    "--air",
                    &air,
                    "--no-key",
                    s,
                ],
            ),
            (
                "payload",
                &b.payload,
                vec![
                    "--id",
                    "1",
                    "--radio",
                    &radio,
                    "--downlink",
                    &down,
                    "--uplink",
                    &up,
                    "--no-key",
                    s,
                ],
            ),
        ];
        for (what, bin, args) in cases {
            let t = assert_clean_failure(&run(bin, &args), &format!("{what} {s}"));
            assert!(t.contains("--speed"), "{what} {s}: {t}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_ports_and_durations_are_refused_with_a_message() {
    let b = common::bins();
    let dir = common::out_dir("bad-input");
    let out = dir.display().to_string();
    let t = assert_clean_failure(
        &run(&b.hil, &["run", "--base-port", "65535", "--out", &out]),
        "hil run --base-port 65535",
    );
    assert!(
        t.contains("--base-port 65535") && t.contains("65531"),
        "{t}"
    );
    let file = dir.join("long.toml");
    let mut s = scenario::builtin("paper-case4").unwrap();
    s.duration_s = 1e300;
    std::fs::write(&file, s.to_toml()).unwrap();
    let f = file.display().to_string();
    let check = assert_clean_failure(&run(&b.hil, &["check", &f]), "hil check 1e300 s");
    assert!(
        check.contains("duration_s") && check.contains("long.toml:"),
        "{check}"
    );
    let t = assert_clean_failure(&run(&b.hil, &["run", &f, "--out", &out]), "hil run 1e300 s");
    assert!(t.contains("duration_s"), "{t}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_swarm_too_large_for_the_open_file_limit_is_refused_before_anything_starts() {
    let b = common::bins();
    let dir = common::out_dir("too-large");
    let out = dir.display().to_string();
    let hil = b.hil.display().to_string();
    // The crossing patrol's plant needs about 16 + 8 x 24 = 208 descriptors.
    let t = assert_clean_failure(
        &run(
            Path::new("/bin/sh"),
            &[
                "-c",
                "ulimit -n 100 && exec \"$0\" run --out \"$1\"",
                &hil,
                &out,
            ],
        ),
        "hil run under ulimit -n 100",
    );
    assert!(
        t.contains("208 open files") && t.contains("the limit is 100 (`ulimit -n`)"),
        "{t}"
    );
    assert!(
        !dir.join("processes.json").exists(),
        "processes were started"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
