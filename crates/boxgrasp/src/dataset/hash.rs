//! The stable hashes of datasets: FNV-1a over bytes, finished by SplitMix64. Written here, not
//! taken from `std` (whose `RandomState` is seeded per process) or a crate whose output may
//! change between versions: object seeds, shard assignment and resume digests must come out the
//! same on every machine, every run and every boxgrasp version.

/// FNV-1a, 64 bits (Fowler, Noll, Vo), over `bytes`.
pub(crate) fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &byte in bytes {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

/// SplitMix64's output function (Steele, Lea, Flood 2014): mixes every input bit into every
/// output bit, so that nearby FNV values (IDs differing in their last byte) land far apart.
pub(crate) fn splitmix64(x: u64) -> u64 {
    let mut z = x;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The planner's seed of object `id` in a run seeded with `seed`: it depends on the ID and the
/// run's seed only, never on the object's place in the manifest or its shard, so that a run in
/// shards plans exactly the poses a single run plans.
///
/// ```
/// use boxgrasp::dataset::object_seed;
/// assert_eq!(object_seed(0, "mug.stl"), object_seed(0, "mug.stl"));
/// assert_ne!(object_seed(0, "mug.stl"), object_seed(1, "mug.stl"));
/// assert_ne!(object_seed(0, "mug.stl"), object_seed(0, "cup.stl"));
/// ```
pub fn object_seed(seed: u64, id: &str) -> u64 {
    splitmix64(fnv1a64(id.as_bytes()) ^ splitmix64(seed.wrapping_add(0x9e37_79b9_7f4a_7c15)))
}

/// A digest as written in the files: 16 lowercase hex digits.
pub(crate) fn hex_digest(bytes: &[u8]) -> String {
    format!("{:016x}", fnv1a64(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hashes_are_the_published_functions() {
        // The reference values of the FNV test suite.
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        // The first output of SplitMix64 seeded with 0.
        assert_eq!(splitmix64(0x9e37_79b9_7f4a_7c15), 0xe220_a839_7b1d_cdaf);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
        // SplitMix64 seeded with 1234567: its first output.
        assert_eq!(
            splitmix64(1_234_567u64.wrapping_add(0x9e37_79b9_7f4a_7c15)),
            6_457_827_717_110_365_317
        );
        assert_eq!(hex_digest(b""), "cbf29ce484222325");
    }
}
