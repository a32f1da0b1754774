//! Run namespaces: every run (and every test) gets its own iceoryx2 file prefix, so two runs on one
//! machine never see each other's services, and the files of one run can be listed and removed.

use std::collections::BTreeSet;
use std::fmt;
use std::hash::{BuildHasher, Hasher};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::atomic::{AtomicU64, Ordering};

use iceoryx2::config::Config;
use iceoryx2::prelude::{CallbackProgression, FileName, Node, NodeState, SemanticString};

use crate::error::{CleanupError, NamespaceError};
use crate::shm::Svc;

/// Every iceoryx2 file of a namespace starts with `iox2_hil_<namespace>_`: the `iox2_` start keeps
/// `ls /dev/shm/iox2_*` working, and `hil_` can never begin iceoryx2's default file names (they
/// continue with digits or hex), so namespaces can be recovered from file names after a crash.
const FILE_PREFIX: &str = "iox2_hil_";

/// Where POSIX shared memory objects live on Linux.
const SHM_DIR: &str = "/dev/shm";

/// The namespace of one run, e.g. `hil-4242-9f3a01c2`. Services are
/// `<namespace>/uav/<id>/state` and `<namespace>/uav/<id>/cmd`, and every iceoryx2 file of the run
/// is named `iox2_hil_<namespace>_...` in `/dev/shm` and `/tmp/iceoryx2/`.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Namespace(String);

impl Namespace {
    /// Longest accepted name: iceoryx2 puts event sockets at
    /// `/tmp/iceoryx2/<prefix><39-digit id>.event`, and a Unix socket path has at most 107 bytes.
    pub const MAX_LEN: usize = 32;

    /// A namespace from a name of 1..=[`Self::MAX_LEN`] ASCII letters, digits and `-`, not
    /// starting with `-`.
    pub fn new(name: &str) -> Result<Self, NamespaceError> {
        let len = name.chars().count();
        if len == 0 || len > Self::MAX_LEN {
            return Err(NamespaceError::Length {
                len,
                max: Self::MAX_LEN,
            });
        }
        let ok_chars = name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-');
        if !ok_chars || name.starts_with('-') {
            return Err(NamespaceError::Characters(name.to_owned()));
        }
        Ok(Self(name.to_owned()))
    }

    /// A fresh namespace `hil-<pid>-<8 hex digits>`, different on every call.
    pub fn unique() -> Self {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        // RandomState is seeded from the OS once per thread and stepped per instance; mixing in
        // the time and a counter makes two calls, threads or processes differ.
        let mut h = std::collections::hash_map::RandomState::new().build_hasher();
        h.write_u64(COUNTER.fetch_add(1, Ordering::Relaxed));
        h.write_u32(std::process::id());
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        h.write_u128(nanos);
        let bits = h.finish();
        Self(format!(
            "hil-{}-{:08x}",
            std::process::id(),
            (bits ^ (bits >> 32)) as u32
        ))
    }

    /// The name.
    pub fn as_str(&self) -> &str {
        &self.0
    }

    /// True for a [`Namespace::unique`] name whose creating process still runs.
    fn owner_alive(&self) -> bool {
        self.0
            .strip_prefix("hil-")
            .and_then(|rest| rest.split('-').next())
            .and_then(|pid| pid.parse::<u32>().ok())
            .is_some_and(|pid| std::path::Path::new(&format!("/proc/{pid}")).exists())
    }

    /// The iceoryx2 service name of UAV `id`'s state samples (publish-subscribe and event).
    pub fn state_service(&self, id: u32) -> String {
        format!("{}/uav/{id}/state", self.0)
    }

    /// The iceoryx2 service name of UAV `id`'s velocity commands (publish-subscribe and event).
    pub fn cmd_service(&self, id: u32) -> String {
        format!("{}/uav/{id}/cmd", self.0)
    }

    /// The prefix of every iceoryx2 file of this namespace.
    pub fn file_prefix(&self) -> String {
        format!("{FILE_PREFIX}{}_", self.0)
    }

    /// The iceoryx2 configuration of this namespace: iceoryx2's defaults with this namespace's
    /// file prefix. Defaults rather than a machine's `iceoryx2.toml`, so that every process of
    /// a run agrees on the settings whatever the user's files say.
    pub fn iceoryx2_config(&self) -> Config {
        let mut config = Config::default();
        // The name was validated, so the prefix is a valid file name; fall back to the default
        // prefix rather than panic if iceoryx2 ever tightens its rules.
        if let Ok(prefix) = FileName::new(self.file_prefix().as_bytes()) {
            config.global.prefix = prefix;
        }
        config
    }

    /// Every file iceoryx2 keeps for this namespace (in `/dev/shm` and under the iceoryx2 root
    /// directory, usually `/tmp/iceoryx2`). Empty when the namespace left nothing behind.
    pub fn resource_files(&self) -> Vec<PathBuf> {
        let prefix = self.file_prefix();
        let mut out = Vec::new();
        for dir in resource_dirs() {
            walk(&dir, &mut |path| {
                if file_name_of(path).is_some_and(|n| n.starts_with(&prefix)) {
                    out.push(path.to_path_buf());
                }
            });
        }
        out.sort();
        out
    }

    /// Takes every permission but the owner's from this namespace's files that have more.
    /// iceoryx2 creates its per-prefix node counter (`*.global_mgmt`) readable and writable by
    /// everyone, so that any user's process can count nodes; a run's processes are all one
    /// user's, and another user's process must not be able to write into a run's files.
    pub(crate) fn make_private(&self) {
        use std::os::unix::fs::PermissionsExt;
        for path in self.resource_files() {
            let Ok(meta) = std::fs::metadata(&path) else {
                continue;
            };
            let mode = meta.permissions().mode();
            if mode & 0o077 != 0 {
                // Not ours (another user's file of the same name) fails: nothing to do then.
                let _ =
                    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(mode & 0o700));
            }
        }
    }

    /// Removes the resources of dead nodes of this namespace (processes that crashed or were
    /// killed) and, when no node of it is left, every remaining file of the namespace. Returns the
    /// number of dead nodes cleaned up.
    pub fn cleanup_dead_nodes(&self) -> Result<usize, CleanupError> {
        let config = self.iceoryx2_config();
        let mut dead = Vec::new();
        let mut others = 0usize;
        let listed = Node::<Svc>::list(&config, |state| {
            match state {
                NodeState::Dead(view) => dead.push(view),
                _ => others += 1,
            }
            CallbackProgression::Continue
        });
        listed.map_err(|e| CleanupError::List {
            namespace: self.0.clone(),
            reason: format!("{e:?}"),
        })?;
        let mut cleaned = 0;
        for view in dead {
            match view.try_remove_stale_resources() {
                Ok(()) => cleaned += 1,
                // Another process is cleaning it or we lack permission: not ours to force.
                Err(e) => {
                    others += 1;
                    tracing::warn!(namespace = %self, "dead iceoryx2 node not cleaned: {e:?}");
                }
            }
        }
        if others == 0 {
            self.remove_leftovers()?;
        }
        Ok(cleaned)
    }

    /// Removes every file of this namespace. Only called when no node of the namespace exists:
    /// what is left then is iceoryx2's persistent per-prefix node counter (`*.global_mgmt`, which
    /// iceoryx2 never removes by itself) and remains of nodes whose cleanup was interrupted.
    pub(crate) fn remove_leftovers(&self) -> Result<(), CleanupError> {
        for path in self.resource_files() {
            match std::fs::remove_file(&path) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(source) => return Err(CleanupError::Io { path, source }),
            }
            // A node keeps its files in a directory named by its id; drop it once empty.
            if let Some(parent) = path.parent()
                && parent.parent().is_some_and(|p| p.ends_with("nodes"))
            {
                let _ = std::fs::remove_dir(parent);
            }
        }
        Ok(())
    }

    /// Cleans up after this process's last node of the namespace is gone: if no node of the
    /// namespace is left anywhere, remove the leftovers. Best effort, errors are logged only.
    pub(crate) fn collect_garbage(&self) {
        let config = self.iceoryx2_config();
        let mut nodes = 0usize;
        if Node::<Svc>::list(&config, |_| {
            nodes += 1;
            CallbackProgression::Continue
        })
        .is_err()
        {
            return;
        }
        if nodes == 0
            && let Err(e) = self.remove_leftovers()
        {
            tracing::debug!(namespace = %self, "leftover iceoryx2 files not removed: {e}");
        }
    }
}

impl fmt::Display for Namespace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl FromStr for Namespace {
    type Err = NamespaceError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::new(s)
    }
}

/// Removes the stale iceoryx2 resources of every dead node of every hil namespace on this
/// machine (a crashed or killed run), and the leftover files of namespaces that no longer have
/// any node. Returns how many dead nodes were cleaned. `hil run` calls this before it starts.
///
/// A namespace of a run that is still alive ([`Namespace::unique`]'s `hil-<pid>-…` with that
/// process running) is left alone: a node it is creating at this moment can look dead to the
/// sweep, which would remove its services under it (seen: two payloads of a run that never
/// received a sample).
pub fn cleanup_dead_nodes() -> Result<usize, CleanupError> {
    let mut total = 0;
    for ns in namespaces_on_disk() {
        if !ns.owner_alive() {
            total += ns.cleanup_dead_nodes()?;
        }
    }
    Ok(total)
}

/// Every hil namespace that has a file on this machine.
pub fn namespaces_on_disk() -> Vec<Namespace> {
    let mut found = BTreeSet::new();
    for dir in resource_dirs() {
        walk(&dir, &mut |path| {
            if let Some(rest) = file_name_of(path).and_then(|n| n.strip_prefix(FILE_PREFIX))
                && let Some((name, _)) = rest.split_once('_')
                && let Ok(ns) = Namespace::new(name)
            {
                found.insert(ns);
            }
        });
    }
    found.into_iter().collect()
}

fn resource_dirs() -> Vec<PathBuf> {
    let root = Config::default().global.root_path().as_str().to_owned();
    vec![PathBuf::from(SHM_DIR), PathBuf::from(root)]
}

fn file_name_of(path: &Path) -> Option<&str> {
    path.file_name().and_then(|n| n.to_str())
}

/// Calls `f` on every file below `dir` (two levels deep is all iceoryx2 uses; four for margin).
fn walk(dir: &Path, f: &mut dyn FnMut(&Path)) {
    fn go(dir: &Path, depth: u32, f: &mut dyn FnMut(&Path)) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            match entry.file_type() {
                Ok(t) if t.is_dir() && depth < 4 => go(&path, depth + 1, f),
                Ok(t) if !t.is_dir() => f(&path),
                _ => {}
            }
        }
    }
    go(dir, 0, f);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_generated_and_plain_names() {
        let ns = Namespace::unique();
        assert_eq!(Namespace::new(ns.as_str()).unwrap(), ns);
        assert_eq!(Namespace::new("run-1").unwrap().as_str(), "run-1");
        assert_ne!(Namespace::unique(), Namespace::unique());
    }

    #[test]
    fn refuses_bad_names() {
        assert!(matches!(
            Namespace::new(""),
            Err(NamespaceError::Length { .. })
        ));
        assert!(matches!(
            Namespace::new(&"a".repeat(33)),
            Err(NamespaceError::Length { .. })
        ));
        for bad in ["a_b", "a/b", "-a", "a b", "é"] {
            assert!(Namespace::new(bad).is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn service_names_fit_iceoryx2() {
        let ns = Namespace::new(&"x".repeat(Namespace::MAX_LEN)).unwrap();
        let name = ns.state_service(u32::MAX);
        assert!(iceoryx2::prelude::ServiceName::new(&name).is_ok(), "{name}");
        assert_eq!(ns.cmd_service(7), format!("{}/uav/7/cmd", ns.as_str()));
    }
}
