//! What a `hil run` of N UAVs asks of this machine, checked before any process starts, so a
//! swarm too large for it is refused with the limit it would break instead of failing halfway
//! (hundreds of processes started, then "too many open files" in the plant).
//!
//! The figures are measured on the crossing patrol and Case 4 (release build, BENCHMARKS.md):
//! the plant holds about 24 file descriptors per UAV (its shared-memory services and events),
//! the recorder 2 per UAV (one TCP link each), a payload process 35 descriptors, 5 threads and
//! 7 MB resident.

use anyhow::{Result, bail};
use nix::sys::resource::{Resource, getrlimit};

/// File descriptors of the plant process per UAV, and its own.
pub const PLANT_FDS_PER_UAV: u64 = 24;
/// See [`PLANT_FDS_PER_UAV`].
pub const PLANT_FDS_BASE: u64 = 16;
/// Threads of one payload process.
pub const PAYLOAD_THREADS: u64 = 5;
/// Threads of the plant, the recorder (one more per link) and the GCS together, besides the
/// recorder's two per UAV.
pub const SUPPORT_THREADS: u64 = 40;
/// Resident memory of one payload process, bytes (measured 7 MB; 8 with room).
pub const PAYLOAD_BYTES: u64 = 8 << 20;
/// Resident memory of the plant, the recorder and the GCS together, bytes.
pub const SUPPORT_BYTES: u64 = 64 << 20;

/// What the machine offers: open files per process, tasks of this user, available memory.
#[derive(Clone, Copy, Debug)]
pub struct Machine {
    /// The soft `RLIMIT_NOFILE` (children inherit it).
    pub open_files: u64,
    /// The soft `RLIMIT_NPROC` (threads count), `None` when unlimited.
    pub tasks: Option<u64>,
    /// `MemAvailable` of `/proc/meminfo`, bytes (`None` when it cannot be read).
    pub memory_bytes: Option<u64>,
}

impl Machine {
    /// This machine, now.
    pub fn here() -> Result<Self> {
        let (open_files, _) = getrlimit(Resource::RLIMIT_NOFILE)?;
        let (tasks, _) = getrlimit(Resource::RLIMIT_NPROC)?;
        Ok(Self {
            open_files,
            tasks: (tasks != nix::libc::RLIM_INFINITY).then_some(tasks),
            memory_bytes: mem_available(),
        })
    }
}

/// Refuses a run of `uavs` UAVs, `local_payloads` of them with a payload process on this
/// machine, that `machine` cannot hold; the error says which limit and how to change it.
pub fn check(uavs: u64, local_payloads: u64, machine: &Machine) -> Result<()> {
    let plant_fds = PLANT_FDS_BASE + PLANT_FDS_PER_UAV * uavs;
    if plant_fds > machine.open_files {
        bail!(
            "{uavs} UAVs need about {plant_fds} open files in the plant process ({PLANT_FDS_PER_UAV} per UAV), but the limit is {} (`ulimit -n`): raise it or run fewer UAVs",
            machine.open_files
        );
    }
    let tasks = SUPPORT_THREADS + 2 * uavs + PAYLOAD_THREADS * local_payloads;
    if let Some(limit) = machine.tasks
        && tasks > limit
    {
        bail!(
            "{local_payloads} payload processes and {uavs} UAVs need about {tasks} threads, but this user may run {limit} (`ulimit -u`): raise it or run fewer UAVs"
        );
    }
    let bytes = SUPPORT_BYTES + PAYLOAD_BYTES * local_payloads;
    if let Some(available) = machine.memory_bytes
        && bytes > available
    {
        bail!(
            "{local_payloads} payload processes need about {} MB of memory ({} MB each), but {} MB are available: run fewer UAVs here, or some on boards (--external-uav)",
            bytes >> 20,
            PAYLOAD_BYTES >> 20,
            available >> 20
        );
    }
    Ok(())
}

fn mem_available() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROOMY: Machine = Machine {
        open_files: 20_000,
        tasks: Some(96_000),
        memory_bytes: Some(24 << 30),
    };

    #[test]
    fn the_crossing_patrol_fits_and_each_limit_refuses_with_its_name() {
        check(8, 8, &ROOMY).unwrap();
        let files = check(1_000, 0, &ROOMY).unwrap_err().to_string();
        assert!(
            files.contains("24016 open files") && files.contains("ulimit -n"),
            "{files}"
        );
        let few_tasks = Machine {
            tasks: Some(100),
            ..ROOMY
        };
        let tasks = check(20, 20, &few_tasks).unwrap_err().to_string();
        assert!(
            tasks.contains("180 threads") && tasks.contains("ulimit -u"),
            "{tasks}"
        );
        let many_files = Machine {
            open_files: 1 << 20,
            ..ROOMY
        };
        check(700, 700, &many_files).unwrap();
        let small = Machine {
            open_files: 1 << 20,
            memory_bytes: Some(1 << 30),
            ..ROOMY
        };
        let memory = check(200, 200, &small).unwrap_err().to_string();
        assert!(
            memory.contains("1664 MB") && memory.contains("1024 MB are available"),
            "{memory}"
        );
        check(200, 0, &small).unwrap();
    }
}
