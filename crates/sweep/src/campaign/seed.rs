//! Seeds: run k's seed is a hash of the campaign seed and k, never a draw from a shared stream,
//! so any job, shard or machine generates run k alone and gets the same scenario.

/// SplitMix64's finaliser: a bijective, well-mixing hash of a u64.
pub(crate) fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of run `k` of a campaign seeded `campaign_seed` (also the generated scenario's
/// `seed`).
pub fn run_seed(campaign_seed: u64, k: u64) -> u64 {
    mix(mix(campaign_seed) ^ mix(k ^ 0x5EED_5EED_5EED_5EED))
}

/// The seed of the generator's ChaCha8 stream for a run, apart from the scenario's own seed
/// (so the simulation's draws and the generator's are not the same stream).
pub(crate) fn generator_seed(run_seed: u64) -> u64 {
    mix(run_seed ^ 0x47E7_0000_0000_0001)
}
