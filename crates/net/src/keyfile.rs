//! Swarm key files: 64 hex digits, written with mode 0600.

use std::fs;
use std::io::Write;
use std::os::unix::fs::{OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};

use proto::Key;
use thiserror::Error;

/// Why a key file could not be read or written.
#[derive(Debug, Error)]
pub enum KeyFileError {
    /// The file could not be read or written.
    #[error("key file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The file does not hold a key.
    #[error("key file {path}: {reason}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// Others can read the file: the key is no secret any more.
    #[error("key file {path}: mode {mode:o} lets others read it; run `chmod 600 {path}`")]
    Exposed {
        /// The file.
        path: PathBuf,
        /// Its mode bits.
        mode: u32,
    },
    /// The OS random source failed.
    #[error("no random bytes for a key: {0}")]
    Random(String),
}

/// A new random key from the OS's random source.
pub fn generate_key() -> Result<Key, KeyFileError> {
    let mut bytes = [0u8; 32];
    getrandom::fill(&mut bytes).map_err(|e| KeyFileError::Random(e.to_string()))?;
    Ok(Key::from_bytes(bytes))
}

/// Writes `key` to a new file at `path` with mode 0600 (an existing file is not overwritten).
pub fn write_key(path: &Path, key: &Key) -> Result<(), KeyFileError> {
    let io = |source| KeyFileError::Io {
        path: path.to_owned(),
        source,
    };
    let mut file = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .mode(0o600)
        .open(path)
        .map_err(io)?;
    writeln!(file, "{}", key.to_hex()).map_err(io)
}

/// Reads a key file; refuses one that group or others can read.
pub fn read_key(path: &Path) -> Result<Key, KeyFileError> {
    let io = |source| KeyFileError::Io {
        path: path.to_owned(),
        source,
    };
    let mode = fs::metadata(path).map_err(io)?.permissions().mode() & 0o777;
    if mode & 0o077 != 0 {
        return Err(KeyFileError::Exposed {
            path: path.to_owned(),
            mode,
        });
    }
    let text = fs::read_to_string(path).map_err(io)?;
    Key::parse_hex(text.trim()).map_err(|e| KeyFileError::Invalid {
        path: path.to_owned(),
        reason: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_key_reads_back_and_is_private() {
        let dir = std::env::temp_dir().join(format!("swarm-hil-key-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("swarm.key");
        let _ = fs::remove_file(&path);
        let key = generate_key().unwrap();
        write_key(&path, &key).unwrap();
        assert_eq!(
            fs::metadata(&path).unwrap().permissions().mode() & 0o777,
            0o600
        );
        assert_eq!(read_key(&path).unwrap().to_hex(), key.to_hex());
        assert!(
            write_key(&path, &key).is_err(),
            "an existing key is never overwritten"
        );
        fs::set_permissions(&path, fs::Permissions::from_mode(0o644)).unwrap();
        assert!(matches!(read_key(&path), Err(KeyFileError::Exposed { .. })));
        fs::remove_dir_all(&dir).unwrap();
    }
}
