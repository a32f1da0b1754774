//! Shared helpers of the end-to-end tests: where the binaries are, a guard that kills every
//! child it holds, a watchdog around `hil run`, and readers for what a run leaves behind.
//!
//! Every test that starts processes gets its own namespace, its own UDP ports and its own
//! output folder, so the tests run in parallel with each other and with the rest of
//! `cargo test --workspace`.

#![allow(dead_code)] // each test file uses its own subset

pub mod sim_spread;

use std::collections::BTreeMap;
use std::fs::{self, File};
use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

/// The sim-time speed of every real run in these tests (debug builds on shared cores).
pub const SPEED: &str = "20";

/// The `hil`, `payload` and `gcs` binaries of the build this test belongs to.
pub struct Bins {
    /// `target/<profile>/hil`.
    pub hil: PathBuf,
    /// `target/<profile>/payload`.
    pub payload: PathBuf,
    /// `target/<profile>/gcs`.
    pub gcs: PathBuf,
}

/// Finds the binaries: the test executable is `target/<profile>/deps/<test>-<hash>`, the
/// binaries are in `target/<profile>/`.
pub fn bins() -> Bins {
    let exe = std::env::current_exe().expect("path of the test executable");
    let dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("test executable is in target/<profile>/deps")
        .to_path_buf();
    let find = |name: &str| {
        let p = dir.join(name);
        assert!(
            p.exists(),
            "{} not found: run `cargo build --workspace --bins` (same profile and target dir) before these tests",
            p.display()
        );
        p
    };
    Bins {
        hil: find("hil"),
        payload: find("payload"),
        gcs: find("gcs"),
    }
}

/// A fresh, empty output folder for one test.
pub fn out_dir(test: &str) -> PathBuf {
    static N: AtomicU64 = AtomicU64::new(0);
    let dir = std::env::temp_dir().join(format!(
        "swarm-hil-e2e-{test}-{}-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed),
        net::wall_us() % 1_000_000
    ));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("creating the test's output folder");
    dir
}

/// A base port whose five UDP ports are free now, picked at random per call.
pub fn free_base_port() -> u16 {
    static N: AtomicU64 = AtomicU64::new(0);
    let mut seed = net::wall_us()
        ^ (u64::from(std::process::id()) << 20)
        ^ N.fetch_add(1, Ordering::Relaxed) << 40;
    // 10000..20000: below both hil run's own default range (20000 up) and the ephemeral ports,
    // which any process's socket may take between this check and the run's bind.
    net::free_run_base(std::net::Ipv4Addr::LOCALHOST, 10_000, 20_000, 200, || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        seed >> 33
    })
    .expect("no free range of five UDP ports on 127.0.0.1")
}

/// Children that are killed when the guard is dropped (also when the test panics): SIGTERM
/// first, so `hil run` can stop its own children in order, then SIGKILL after a grace time.
#[derive(Default)]
pub struct Guard {
    children: Vec<(String, Child)>,
}

impl Guard {
    /// Starts `program args…` with stdout and stderr into `log`.
    pub fn spawn(&mut self, name: &str, program: &Path, args: &[String], log: &Path) -> u32 {
        let out = File::create(log).expect("creating a log file");
        let err = out.try_clone().expect("cloning a log file");
        let child = Command::new(program)
            .args(args)
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            .spawn()
            .unwrap_or_else(|e| panic!("starting {name} ({}): {e}", program.display()));
        let pid = child.id();
        self.children.push((name.to_string(), child));
        pid
    }

    /// The exit status of child `name` if it has ended.
    pub fn try_wait(&mut self, name: &str) -> Option<ExitStatus> {
        let (_, child) = self.children.iter_mut().find(|(n, _)| n == name)?;
        child.try_wait().ok().flatten()
    }

    /// Stops the children, the last started first (payloads before the plant before the
    /// recorder): SIGTERM, up to `grace` to end, then SIGKILL. Returns each exit status.
    pub fn stop_all(&mut self, grace: Duration) -> Vec<(String, Option<ExitStatus>)> {
        let mut out = Vec::new();
        while let Some((name, mut c)) = self.children.pop() {
            let mut status = c.try_wait().ok().flatten();
            if status.is_none() {
                let _ = kill(Pid::from_raw(c.id() as i32), Signal::SIGTERM);
                let deadline = Instant::now() + grace;
                while status.is_none() && Instant::now() < deadline {
                    std::thread::sleep(Duration::from_millis(20));
                    status = c.try_wait().ok().flatten();
                }
            }
            if status.is_none() {
                let _ = c.kill();
                status = c.wait().ok();
            }
            out.push((name, status));
        }
        out
    }

    /// The pids of the children still held.
    pub fn pids(&self) -> Vec<u32> {
        self.children.iter().map(|(_, c)| c.id()).collect()
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        self.stop_all(Duration::from_secs(8));
    }
}

/// What `hil …` did.
pub struct Outcome {
    /// Its exit status.
    pub status: ExitStatus,
    /// What it printed on stdout.
    pub stdout: String,
    /// What it printed on stderr.
    pub stderr: String,
}

/// Runs `hil args…` to its end, at most `timeout` (the watchdog: a hang fails the test with a
/// message, and the process and its children are stopped). stdout/stderr go to files in `out`.
pub fn run_hil(args: &[String], out: &Path, timeout: Duration) -> Outcome {
    run_hil_watching(args, out, timeout, |_| {})
}

/// As [`run_hil`], calling `watch` about every 100 ms while `hil` runs (a test's fault
/// injection); `watch` gets the run's output folder.
pub fn run_hil_watching(
    args: &[String],
    out: &Path,
    timeout: Duration,
    mut watch: impl FnMut(&Path),
) -> Outcome {
    let b = bins();
    let stdout_path = out.join("hil.stdout");
    let stderr_path = out.join("hil.stderr");
    let mut guard = Guard::default();
    let so = File::create(&stdout_path).expect("stdout file");
    let se = File::create(&stderr_path).expect("stderr file");
    let child = Command::new(&b.hil)
        .args(args)
        // Under cargo, `hil run` rebuilds its sibling binaries first; these tests already
        // have them (and must not wait for the build directory lock of `cargo test`).
        .env_remove("CARGO")
        .stdin(Stdio::null())
        .stdout(so)
        .stderr(se)
        .spawn()
        .expect("starting hil");
    guard.children.push(("hil".into(), child));
    let started = Instant::now();
    let status = loop {
        if let Some(s) = guard.try_wait("hil") {
            break s;
        }
        if started.elapsed() > timeout {
            guard.stop_all(Duration::from_secs(10));
            panic!(
                "watchdog: `hil {}` still running after {:?}; its stderr ends:\n{}",
                args.join(" "),
                timeout,
                tail(&fs::read_to_string(&stderr_path).unwrap_or_default(), 30)
            );
        }
        watch(out);
        std::thread::sleep(Duration::from_millis(100));
    };
    guard.children.clear();
    Outcome {
        status,
        stdout: fs::read_to_string(&stdout_path).unwrap_or_default(),
        stderr: fs::read_to_string(&stderr_path).unwrap_or_default(),
    }
}

/// `hil run` arguments: the scenario (if any), `--speed 20`, `--out OUT`, a free base port,
/// then `extra`.
pub fn run_args(scenario: Option<&str>, out: &Path, extra: &[&str]) -> Vec<String> {
    let mut a = vec!["run".to_string()];
    if let Some(s) = scenario {
        a.push(s.into());
    }
    a.extend([
        "--speed".into(),
        SPEED.into(),
        "--out".into(),
        out.display().to_string(),
        "--base-port".into(),
        free_base_port().to_string(),
    ]);
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

/// The last `n` lines of `text`.
pub fn tail(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

/// OUT/summary.json.
pub fn summary(out: &Path) -> serde_json::Value {
    read_json(&out.join("summary.json"))
}

/// OUT/processes.json (written by `hil run` once every child started).
pub fn processes(out: &Path) -> Option<serde_json::Value> {
    let bytes = fs::read(out.join("processes.json")).ok()?;
    serde_json::from_slice(&bytes).ok()
}

/// A JSON file.
pub fn read_json(path: &Path) -> serde_json::Value {
    let bytes = fs::read(path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    serde_json::from_slice(&bytes).unwrap_or_else(|e| panic!("parsing {}: {e}", path.display()))
}

/// Every message of OUT/run.mcap.
pub fn recording(out: &Path) -> Vec<record::RecordedMessage> {
    let path = out.join("run.mcap");
    let read =
        record::read_file(&path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    read.messages
}

/// True while process `pid` exists and is not a zombie.
pub fn alive(pid: u32) -> bool {
    match fs::read_to_string(format!("/proc/{pid}/stat")) {
        // The state is the field after the parenthesised command name.
        Ok(stat) => stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().next())
            .is_some_and(|state| state != "Z" && state != "X"),
        Err(_) => false,
    }
}

/// After a `hil run`: every process it listed in processes.json is gone (waiting a little
/// for stragglers), and its namespace left no iceoryx2 file behind.
pub fn assert_run_left_nothing(out: &Path) {
    let procs = processes(out).expect("processes.json of the run");
    let pids: Vec<(String, u32)> = procs["processes"]
        .as_array()
        .expect("processes list")
        .iter()
        .map(|p| {
            (
                p["name"].as_str().unwrap_or("?").to_string(),
                p["pid"].as_u64().expect("pid") as u32,
            )
        })
        .collect();
    let deadline = Instant::now() + Duration::from_secs(10);
    while pids.iter().any(|(_, p)| alive(*p)) && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(100));
    }
    let left: Vec<_> = pids.iter().filter(|(_, p)| alive(*p)).collect();
    for (_, pid) in &left {
        let _ = kill(Pid::from_raw(*pid as i32), Signal::SIGKILL);
    }
    assert!(
        left.is_empty(),
        "processes of the run still running: {left:?}"
    );
    let ns = procs["namespace"].as_str().expect("namespace");
    assert_namespace_clean(&link::Namespace::new(ns).expect("valid namespace"));
}

/// The namespace left no iceoryx2 file (waiting a little: the last process sweeps on exit).
pub fn assert_namespace_clean(ns: &link::Namespace) {
    let deadline = Instant::now() + Duration::from_secs(5);
    let mut files = ns.resource_files();
    while !files.is_empty() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(100));
        files = ns.resource_files();
    }
    assert!(
        files.is_empty(),
        "stale iceoryx2 files of namespace {ns}: {files:?}"
    );
}

/// Per UAV, its plant state samples (log time s, position) in time order.
pub fn plant_tracks(messages: &[record::RecordedMessage]) -> BTreeMap<u32, Vec<(f64, [f64; 3])>> {
    let mut out: BTreeMap<u32, Vec<(f64, [f64; 3])>> = BTreeMap::new();
    for m in messages {
        let Some(rest) = m.topic.strip_prefix("/plant/") else {
            continue;
        };
        let Some(id) = rest.strip_suffix("/state").and_then(|s| s.parse().ok()) else {
            continue;
        };
        let v: serde_json::Value = m.json().expect("state JSON");
        let p = &v["position"];
        let pos = [0, 1, 2].map(|i| p[i].as_f64().expect("position"));
        out.entry(id)
            .or_default()
            .push((m.log_time_ns as f64 * 1e-9, pos));
    }
    out
}

/// The built-in scenario names, from the scenario crate.
pub fn builtin_names() -> Vec<String> {
    scenario::builtin_names()
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// Writes `text` to DIR/NAME and returns the path.
pub fn write_file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    fs::write(&p, text).expect("writing a test file");
    p
}

/// What a test hears on a run's uplink group: each UAV's latest status and own heartbeat entry.
pub struct Uplink {
    socket: UdpSocket,
    buf: Vec<u8>,
    /// Latest status per UAV.
    pub statuses: BTreeMap<u32, proto::uav_to_gcs::UavStatus>,
    /// Every own heartbeat entry per UAV (sim time in `gps_time_s`), in arrival order.
    pub entries: BTreeMap<u32, Vec<proto::uav_to_uav::Entry>>,
    /// Latest sim time heard.
    pub t_s: f64,
}

impl Uplink {
    /// Joins the group (as the GCS does) on loopback.
    pub fn join(group: std::net::SocketAddrV4) -> Self {
        let socket = net::multicast_receiver(group, std::net::Ipv4Addr::LOCALHOST)
            .unwrap_or_else(|e| panic!("joining the uplink group {group}: {e}"));
        socket
            .set_nonblocking(true)
            .expect("non-blocking uplink socket");
        Self {
            socket,
            buf: vec![0; net::MAX_UDP_PAYLOAD],
            statuses: BTreeMap::new(),
            entries: BTreeMap::new(),
            t_s: 0.0,
        }
    }

    /// Reads everything that arrived (decoded only: the tests check behaviour, the payloads
    /// and the recorder check signatures).
    pub fn poll(&mut self) {
        while let Ok((n, _)) = self.socket.recv_from(&mut self.buf) {
            match proto::decode(&self.buf[..n]) {
                Ok((h, proto::Message::Status(s))) => {
                    self.statuses.insert(h.sender, s);
                }
                Ok((_, proto::Message::Heartbeat(hb))) => {
                    if let Some(own) = hb.entries.first() {
                        self.t_s = self.t_s.max(own.gps_time_s);
                        self.entries.entry(own.id).or_default().push(*own);
                    }
                }
                _ => {}
            }
        }
    }

    /// True when every UAV of `ids` last reported `mode`.
    pub fn all_in(&self, ids: &[u32], mode: proto::uav_to_uav::UavMode) -> bool {
        ids.iter()
            .all(|id| self.statuses.get(id).is_some_and(|s| s.mode == mode))
    }
}

/// The `uplink` group of a run from its processes.json.
pub fn uplink_of(procs: &serde_json::Value) -> std::net::SocketAddrV4 {
    procs["uplink"]
        .as_str()
        .and_then(|s| s.parse().ok())
        .expect("uplink in processes.json")
}

/// The `downlink` group of a run from its processes.json.
pub fn downlink_of(procs: &serde_json::Value) -> std::net::SocketAddrV4 {
    procs["downlink"]
        .as_str()
        .and_then(|s| s.parse().ok())
        .expect("downlink in processes.json")
}

/// Reads `mcap` with the official Python reader (`crates/record/tests/read_with_python.py`):
/// its JSON report, or `None` (with a notice) when python3 or its `mcap` module is missing.
/// Under CI (`CI` set; `.ci/run` installs the module) a missing reader fails the test.
pub fn read_with_python(mcap: &Path) -> Option<serde_json::Value> {
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../crates/record/tests/read_with_python.py"
    );
    let out = Command::new("python3").arg(script).arg(mcap).output();
    match out {
        Ok(o) if o.status.success() => {
            Some(serde_json::from_slice(&o.stdout).expect("the Python reader's JSON report"))
        }
        Ok(o) if o.status.code() != Some(3) => panic!(
            "the Python mcap reader failed on {}: {}",
            mcap.display(),
            String::from_utf8_lossy(&o.stderr)
        ),
        _ if std::env::var_os("CI").is_some() => {
            panic!("CI is set but python3 with the `mcap` module is not found (pip install mcap)")
        }
        _ => {
            eprintln!(
                "SKIPPED the Python reader: python3 with `mcap` not found (pip install mcap)"
            );
            None
        }
    }
}

/// `hil run` with `args` (see [`run_hil_watching`]), calling `act` once with the run's
/// `processes.json` as soon as the uplink shows every UAV of `ids` on mission at sim time
/// `at_s` or later — a test's fault injection. Returns the outcome and the sim time it acted at.
pub fn run_hil_acting_on_mission(
    args: &[String],
    out: &Path,
    ids: &[u32],
    at_s: f64,
    mut act: impl FnMut(&serde_json::Value),
) -> (Outcome, Option<f64>) {
    let mut uplink: Option<Uplink> = None;
    let mut acted_at: Option<f64> = None;
    let outcome = run_hil_watching(args, out, Duration::from_secs(600), |out| {
        if acted_at.is_some() {
            return;
        }
        let Some(p) = processes(out) else {
            return;
        };
        let up = uplink.get_or_insert_with(|| Uplink::join(uplink_of(&p)));
        up.poll();
        if up.t_s >= at_s && up.all_in(ids, proto::uav_to_uav::UavMode::Mission) {
            act(&p);
            acted_at = Some(up.t_s);
        }
    });
    (outcome, acted_at)
}

/// The pid of the process `name` (e.g. "recorder", "payload-110") in a run's `processes.json`.
pub fn pid_of(procs: &serde_json::Value, name: &str) -> i32 {
    procs["processes"]
        .as_array()
        .and_then(|l| l.iter().find(|e| e["name"] == name))
        .and_then(|e| e["pid"].as_u64())
        .unwrap_or_else(|| panic!("no {name} in processes.json: {procs}")) as i32
}

/// The latest log time (sim time, s) among recorded messages; 0 for none.
pub fn latest_log_time_s(messages: &[record::RecordedMessage]) -> f64 {
    messages.iter().map(|m| m.log_time_ns).max().unwrap_or(0) as f64 / 1e9
}
