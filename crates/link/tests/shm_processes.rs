//! The shared-memory link between two real processes: this test binary re-executes itself as
//! the payload process (`LINK_TEST_CHILD=<role>:<namespace>:<uav>`), so it needs no harness.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

use link::shm::{ShmPayloadLink, ShmPlantEndpoint};
use link::{Namespace, PayloadLink, PlantEndpoint, StateSample, VelocityCommand};

const CHILD_ENV: &str = "LINK_TEST_CHILD";
const WATCHDOG: Duration = Duration::from_secs(30);
const SAMPLES: u64 = 50;

fn main() -> ExitCode {
    if let Ok(spec) = std::env::var(CHILD_ENV) {
        return child(&spec);
    }
    let tests: [(&str, fn()); 4] = [
        (
            "samples_and_commands_cross_processes",
            samples_and_commands_cross_processes,
        ),
        ("killed_payload_is_cleaned_up", killed_payload_is_cleaned_up),
        (
            "a_crashed_run_is_cleaned_up_by_the_next_start",
            a_crashed_run_is_cleaned_up_by_the_next_start,
        ),
        (
            "a_live_runs_namespace_is_not_swept",
            a_live_runs_namespace_is_not_swept,
        ),
    ];
    for (name, test) in tests {
        print!("test {name} ... ");
        test();
        println!("ok");
    }
    ExitCode::SUCCESS
}

fn sample(seq: u64) -> StateSample {
    StateSample {
        t_s: seq as f64 * 0.1,
        position: [seq as f64, 0.5, 60.0],
        velocity: [5.0, 0.0, -(seq as f64)],
        seq,
    }
}

fn spawn_child(role: &str, ns: &Namespace, uav: u32) -> Child {
    Command::new(std::env::current_exe().unwrap())
        .env(CHILD_ENV, format!("{role}:{ns}:{uav}"))
        .stdout(Stdio::piped())
        .spawn()
        .unwrap()
}

/// The payload process: echoes each state sample back as a command with the same seq and
/// position as velocity, until the last sample; or opens the link and hangs, to be killed.
fn child(spec: &str) -> ExitCode {
    let mut parts = spec.splitn(3, ':');
    let (Some(role), Some(ns), Some(uav)) = (parts.next(), parts.next(), parts.next()) else {
        return ExitCode::from(2);
    };
    let ns = Namespace::new(ns).unwrap();
    let mut link = ShmPayloadLink::open(&ns, uav.parse().unwrap()).unwrap();
    println!("ready");
    if role == "hang" {
        std::thread::sleep(WATCHDOG);
        return ExitCode::from(3);
    }
    let start = Instant::now();
    while start.elapsed() < WATCHDOG {
        let Some(s) = link.wait_state(WATCHDOG).unwrap() else {
            break;
        };
        assert_eq!(s, sample(s.seq), "child got a corrupted sample");
        let cmd = VelocityCommand {
            t_s: s.t_s,
            velocity: s.position,
            seq: s.seq,
        };
        link.send_command(&cmd).unwrap();
        if s.seq == SAMPLES {
            return ExitCode::SUCCESS;
        }
    }
    ExitCode::from(4)
}

fn wait_for_ready(child: &mut Child) {
    let mut line = String::new();
    BufReader::new(child.stdout.as_mut().unwrap())
        .read_line(&mut line)
        .unwrap();
    assert_eq!(line.trim(), "ready");
}

fn samples_and_commands_cross_processes() {
    let ns = Namespace::unique();
    let mut plant = ShmPlantEndpoint::create(&ns, 113).unwrap();
    let mut child = spawn_child("echo", &ns, 113);
    wait_for_ready(&mut child);
    let start = Instant::now();
    for seq in 1..=SAMPLES {
        plant.publish_state(&sample(seq)).unwrap();
        // The echo of this sample; an older one means the child read a sample twice.
        let cmd = plant
            .wait_command(WATCHDOG)
            .unwrap()
            .unwrap_or_else(|| panic!("no echo of sample {seq}"));
        assert_eq!(cmd.seq, seq);
        assert_eq!(cmd.velocity, sample(seq).position);
        assert!(start.elapsed() < WATCHDOG, "watchdog");
    }
    let status = child.wait().unwrap();
    assert!(status.success(), "payload process failed: {status}");
    assert_eq!(plant.stats().received, SAMPLES);
    drop(plant);
    assert_eq!(ns.resource_files(), Vec::<std::path::PathBuf>::new());
}

fn killed_payload_is_cleaned_up() {
    let ns = Namespace::unique();
    let mut child = spawn_child("hang", &ns, 7);
    wait_for_ready(&mut child);
    child.kill().unwrap(); // SIGKILL: no destructor runs
    child.wait().unwrap();
    assert!(
        !ns.resource_files().is_empty(),
        "a killed payload leaves files"
    );
    assert!(link::namespaces_on_disk().contains(&ns));

    let cleaned = ns.cleanup_dead_nodes().unwrap();
    assert_eq!(cleaned, 1);
    assert_eq!(ns.resource_files(), Vec::<std::path::PathBuf>::new());
    assert!(!link::namespaces_on_disk().contains(&ns));
}

/// What `hil run` does before it starts: sweep every namespace on the machine, not only its own
/// fresh one, so a run that crashed (SIGKILL: no destructor ran) leaves nothing behind for long.
fn a_crashed_run_is_cleaned_up_by_the_next_start() {
    // A run's namespace names the process that made it; here one that has ended.
    let mut gone = std::process::Command::new("true").spawn().unwrap();
    gone.wait().unwrap();
    let crashed = Namespace::new(&format!("hil-{}-c0ffee00", gone.id())).unwrap();
    let mut child = spawn_child("hang", &crashed, 9);
    wait_for_ready(&mut child);
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!crashed.resource_files().is_empty());

    let cleaned = link::cleanup_dead_nodes().unwrap();
    assert!(cleaned >= 1, "cleaned {cleaned} dead nodes");
    assert_eq!(crashed.resource_files(), Vec::<std::path::PathBuf>::new());
    assert!(!link::namespaces_on_disk().contains(&crashed));
}

/// The sweep leaves a live run's namespace alone, dead nodes and all: its owner cleans it, and a
/// node it is creating right now could look dead.
fn a_live_runs_namespace_is_not_swept() {
    let live = Namespace::unique(); // `hil-<this test's pid>-…`
    let mut child = spawn_child("hang", &live, 11);
    wait_for_ready(&mut child);
    child.kill().unwrap();
    child.wait().unwrap();
    link::cleanup_dead_nodes().unwrap();
    assert!(
        !live.resource_files().is_empty(),
        "a live run's namespace was swept"
    );
    assert_eq!(live.cleanup_dead_nodes().unwrap(), 1);
    assert_eq!(live.resource_files(), Vec::<std::path::PathBuf>::new());
}
