//! A payload whose plant never speaks (not started yet, or a wrong `--namespace`) must sleep
//! in the plant link, not spin: it once woke at a deadline already in the past, for ever.

mod common;

use std::process::{Command, Stdio};
use std::thread;
use std::time::Duration;

use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

/// User + system CPU of a process so far, in seconds (`/proc/PID/stat` fields 14 and 15).
fn cpu_s(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).expect("stat");
    let (_, rest) = stat.rsplit_once(')').expect("stat format");
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // After the command: state is field 3, utime 14, stime 15 (1-based, whole line).
    let ticks: f64 = fields[11].parse::<f64>().unwrap() + fields[12].parse::<f64>().unwrap();
    ticks / 100.0 // USER_HZ is 100 on Linux
}

#[test]
fn a_payload_without_a_plant_sleeps() {
    let b = common::bins();
    let layout = net::RunLayout::local(common::free_base_port());
    let ns = link::Namespace::unique();
    let mut child = Command::new(&b.payload)
        .args(["--id", "7", "--namespace", &ns.to_string(), "--no-key"])
        .args(["--radio", &format!("air://{}", layout.air)])
        .args(["--downlink", &layout.downlink.to_string()])
        .args(["--uplink", &layout.uplink.to_string()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("payload starts");
    thread::sleep(Duration::from_secs(1));
    let before = cpu_s(child.id());
    thread::sleep(Duration::from_secs(3));
    let used = cpu_s(child.id()) - before;
    // SIGTERM: the clean stop removes the services the payload created.
    kill(Pid::from_raw(child.id() as i32), Signal::SIGTERM).expect("SIGTERM");
    let status = child.wait().expect("payload exits");
    assert!(status.success(), "payload exit status {status}");
    common::assert_namespace_clean(&ns);
    // A spinning loop takes a whole core (≈ 3 s here); a sleeping one a few milliseconds.
    assert!(
        used < 1.0,
        "the waiting payload used {used:.2} s of CPU in 3 s"
    );
}
