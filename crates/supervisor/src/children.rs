//! The processes of a run: started with their logs in files, watched, stopped.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use nix::sys::signal::{Signal, kill};
use nix::unistd::Pid;

/// What a process is in the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// The plant (motion model, air, bridge).
    Plant,
    /// The recorder.
    Recorder,
    /// The payload of one UAV.
    Payload(u32),
    /// The ground control station.
    Gcs,
}

/// One child process.
pub struct Proc {
    /// Its role.
    pub role: Role,
    /// A name for messages and file names.
    pub name: String,
    child: Child,
    log: PathBuf,
    /// Its exit status once it ended.
    pub exit: Option<ExitStatus>,
    /// We asked it to stop (so its end is expected).
    pub stopping: bool,
}

impl Proc {
    /// Starts `program args…` with stdout and stderr into `logs/<name>.log`.
    pub fn spawn(
        role: Role,
        name: String,
        program: &Path,
        args: &[String],
        logs: &Path,
    ) -> Result<Self> {
        let log = logs.join(format!("{name}.log"));
        let out = File::create(&log).with_context(|| format!("creating {}", log.display()))?;
        let err = out.try_clone()?;
        let mut command = Command::new(program);
        command
            .args(args)
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            // Its own process group: a Ctrl-C on the terminal reaches only `hil run`, which then
            // stops the children in order (payloads and GCS first, the recorder last).
            .process_group(0);
        #[allow(unsafe_code)]
        // SAFETY: only an async-signal-safe prctl runs between fork and exec. It makes the kernel
        // stop the child if `hil run` dies without cleaning up (e.g. SIGKILL).
        unsafe {
            command.pre_exec(|| {
                nix::sys::prctl::set_pdeathsig(Signal::SIGTERM).map_err(std::io::Error::from)
            });
        }
        let child = command
            .spawn()
            .with_context(|| format!("starting {} ({})", name, program.display()))?;
        Ok(Self {
            role,
            name,
            child,
            log,
            exit: None,
            stopping: false,
        })
    }

    /// The OS process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Checks whether it ended; returns its status the first time it is seen ended.
    pub fn poll(&mut self) -> Option<ExitStatus> {
        if self.exit.is_some() {
            return None;
        }
        match self.child.try_wait() {
            Ok(Some(status)) => {
                self.exit = Some(status);
                Some(status)
            }
            _ => None,
        }
    }

    /// Kills it at once (SIGKILL), as a crash would.
    pub fn kill(&mut self) {
        if self.exit.is_none() {
            let _ = self.child.kill();
        }
    }

    /// Asks it to stop (SIGTERM).
    pub fn terminate(&mut self) {
        self.stopping = true;
        if self.exit.is_none() {
            let _ = kill(Pid::from_raw(self.child.id() as i32), Signal::SIGTERM);
        }
    }

    /// Waits up to `grace` for it to end, then kills it. True if it had to be killed.
    pub fn wait_or_kill(&mut self, grace: Duration) -> bool {
        let deadline = Instant::now() + grace;
        while self.exit.is_none() && Instant::now() < deadline {
            if self.poll().is_none() {
                std::thread::sleep(Duration::from_millis(20));
            }
        }
        if self.exit.is_none() {
            tracing::warn!(name = %self.name, "did not stop in time: killing it");
            let _ = self.child.kill();
            self.exit = self.child.wait().ok();
            return true;
        }
        false
    }

    /// The last `lines` lines of its log.
    pub fn log_tail(&self, lines: usize) -> String {
        let Ok(mut f) = File::open(&self.log) else {
            return String::new();
        };
        let len = f.metadata().map_or(0, |m| m.len());
        let _ = f.seek(SeekFrom::Start(len.saturating_sub(8192)));
        let mut text = String::new();
        let _ = f.read_to_string(&mut text);
        let all: Vec<&str> = text.lines().collect();
        all[all.len().saturating_sub(lines)..].join("\n")
    }
}
