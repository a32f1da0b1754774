//! The per-swarm key.

use thiserror::Error;

/// A 32-byte swarm key. `Debug` does not print it.
#[derive(Clone, PartialEq, Eq)]
pub struct Key([u8; 32]);

/// Why a hex key could not be parsed.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum KeyError {
    /// Not 64 hex digits (after trimming surrounding whitespace).
    #[error("key must be 64 hex digits, found {found} characters")]
    WrongLength {
        /// Characters found.
        found: usize,
    },
    /// A character that is not a hex digit.
    #[error("key has a non-hex character at position {position}")]
    NotHex {
        /// Zero-based character position (after trimming).
        position: usize,
    },
}

impl Key {
    /// A key from its bytes (e.g. 32 bytes from the OS random source, read by the binary).
    pub fn from_bytes(bytes: [u8; 32]) -> Self {
        Key(bytes)
    }

    /// Parse 64 hex digits (either case; surrounding whitespace such as a trailing newline of a
    /// key file is ignored).
    pub fn parse_hex(s: &str) -> Result<Self, KeyError> {
        let s = s.trim();
        if s.len() != 64 {
            return Err(KeyError::WrongLength {
                found: s.chars().count(),
            });
        }
        let digits = s.as_bytes();
        let mut out = [0u8; 32];
        for (i, byte) in out.iter_mut().enumerate() {
            let hi = nibble(digits[2 * i]).ok_or(KeyError::NotHex { position: 2 * i })?;
            let lo = nibble(digits[2 * i + 1]).ok_or(KeyError::NotHex {
                position: 2 * i + 1,
            })?;
            *byte = hi << 4 | lo;
        }
        Ok(Key(out))
    }

    /// 64 lowercase hex digits.
    pub fn to_hex(&self) -> String {
        const HEX: &[u8; 16] = b"0123456789abcdef";
        let mut s = String::with_capacity(64);
        for b in self.0 {
            s.push(char::from(HEX[usize::from(b >> 4)]));
            s.push(char::from(HEX[usize::from(b & 15)]));
        }
        s
    }

    /// The key bytes.
    pub fn as_bytes(&self) -> &[u8; 32] {
        &self.0
    }
}

impl std::fmt::Debug for Key {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Key(..)")
    }
}

fn nibble(c: u8) -> Option<u8> {
    match c {
        b'0'..=b'9' => Some(c - b'0'),
        b'a'..=b'f' => Some(c - b'a' + 10),
        b'A'..=b'F' => Some(c - b'A' + 10),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hex_round_trip_and_errors() {
        let key = Key::from_bytes(std::array::from_fn(|i| (i * 37) as u8));
        let hex = key.to_hex();
        assert_eq!(hex.len(), 64);
        assert_eq!(
            Key::parse_hex(&format!("{}\n", hex.to_uppercase())),
            Ok(key.clone())
        );
        assert_eq!(
            Key::parse_hex("abc"),
            Err(KeyError::WrongLength { found: 3 })
        );
        let mut bad = hex.clone();
        bad.replace_range(5..6, "g");
        assert_eq!(Key::parse_hex(&bad), Err(KeyError::NotHex { position: 5 }));
        // Multi-byte characters are counted, not mis-sliced.
        assert!(Key::parse_hex(&"é".repeat(32)).is_err());
        assert_eq!(format!("{key:?}"), "Key(..)");
    }
}
