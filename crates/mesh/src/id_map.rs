//! Hash maps keyed by UAV id with a cheap multiplicative hash.
//!
//! SipHash (the std default) resists hash flooding by untrusted keys; ids here come from
//! authenticated heartbeats and the table is capped, and fusion hashes every received entry, so a
//! Fibonacci hash of the `u32` is used instead (several times faster, also in debug builds).

use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

/// Hasher for `u32` ids: multiply by 2^64 / φ, keep the high bits well mixed.
#[derive(Clone, Copy, Debug, Default)]
pub struct IdHasher(u64);

impl Hasher for IdHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        // Only reached for keys other than integers; fold the bytes in.
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }

    fn write_u32(&mut self, id: u32) {
        self.write_u64(u64::from(id));
    }

    fn write_u64(&mut self, v: u64) {
        let h = (self.0 ^ v).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        // hashbrown takes the top 7 bits as tag and the low bits as index: mix both.
        self.0 = h ^ (h >> 32);
    }
}

/// Map from UAV id.
pub type IdMap<V> = HashMap<u32, V, BuildHasherDefault<IdHasher>>;
/// Set of UAV ids.
pub type IdSet = HashSet<u32, BuildHasherDefault<IdHasher>>;
