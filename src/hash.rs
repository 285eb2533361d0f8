//! A fast hash for the compiler's tables keyed by its own values (a plan
//! by its op and the arm's state; an encoded segment by what it encodes).
//! Std's SipHash is built to resist keys chosen to collide; these keys are
//! counts and the inverse kinematics' angles, looked up once per executed
//! op, and SipHash's cost was a tenth of a large compile. A collision only
//! costs time, never a wrong answer: the tables compare whole keys.

use std::hash::{BuildHasherDefault, Hasher};

/// A `HashMap` with [`FastHasher`].
pub(crate) type FastMap<K, V> = std::collections::HashMap<K, V, BuildHasherDefault<FastHasher>>;

/// Each 64-bit word of the key is multiplied by a constant of its own
/// position and the products summed: the multiplications do not wait on
/// one another, as a chain of them (FxHash's) does. A final mix spreads
/// every bit of the sum over the bits the table uses.
#[derive(Default)]
pub(crate) struct FastHasher {
    sum: u64,
    words: usize,
}

/// Odd constants, one per word position (a key longer than this reuses
/// them; the compiler's keys are shorter).
const FACTORS: [u64; 32] = factors();

/// SplitMix64's sequence, each made odd.
const fn factors() -> [u64; 32] {
    let mut out = [0; 32];
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut i = 0;
    while i < out.len() {
        x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        out[i] = (z ^ (z >> 31)) | 1;
        i += 1;
    }
    out
}

impl FastHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        // The full 128-bit product, its halves folded: every bit of the
        // word reaches the low half too (a plain 64-bit product would let
        // a word's top bit reach only the top bit).
        let f = FACTORS[self.words % FACTORS.len()];
        let p = u128::from(word ^ f.rotate_left(32)) * u128::from(f);
        self.sum = self.sum.wrapping_add(p as u64 ^ (p >> 64) as u64);
        self.words += 1;
    }
}

impl Hasher for FastHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut words = bytes.chunks_exact(8);
        for w in &mut words {
            self.add(u64::from_le_bytes(w.try_into().expect("eight bytes")));
        }
        let rest = words.remainder();
        if !rest.is_empty() {
            let mut last = [0u8; 8];
            last[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(last));
        }
    }

    #[inline]
    fn write_u8(&mut self, n: u8) {
        self.add(u64::from(n));
    }

    #[inline]
    fn write_u32(&mut self, n: u32) {
        self.add(u64::from(n));
    }

    #[inline]
    fn write_u64(&mut self, n: u64) {
        self.add(n);
    }

    #[inline]
    fn write_usize(&mut self, n: usize) {
        self.add(n as u64);
    }

    #[inline]
    fn finish(&self) -> u64 {
        // MurmurHash3's finaliser, of the sum and the key's length (a zero
        // word adds nothing to the sum).
        let mut h = self.sum ^ (self.words as u64).wrapping_mul(FACTORS[0]);
        h ^= h >> 33;
        h = h.wrapping_mul(0xFF51_AFD7_ED55_8CCD);
        h ^= h >> 33;
        h = h.wrapping_mul(0xC4CE_B9FE_1A85_EC53);
        h ^ (h >> 33)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::hash::{BuildHasher, BuildHasherDefault};

    #[test]
    fn keys_that_differ_anywhere_hash_apart() {
        let hash = |k: &([u64; 5], [i64; 6], Option<crate::kin::Config>)| {
            BuildHasherDefault::<FastHasher>::default().hash_one(k)
        };
        let base = ([1, 2, 3, 4, 5], [6, 7, 8, 9, 10, 11], Some(crate::kin::Config { elbow_up: true, flipped: false }));
        let mut seen = std::collections::HashSet::new();
        seen.insert(hash(&base));
        for i in 0..5 {
            for bit in [0, 1, 31, 52, 62, 63] {
                let mut k = base;
                k.0[i] ^= 1 << bit;
                assert!(seen.insert(hash(&k)), "word {i}, bit {bit}");
            }
        }
        for i in 0..6 {
            let mut k = base;
            k.1[i] += 1;
            assert!(seen.insert(hash(&k)));
        }
        assert!(seen.insert(hash(&(base.0, base.1, None))));
        assert!(seen.insert(hash(&(base.0, base.1, Some(crate::kin::Config { elbow_up: false, flipped: false })))));
    }

    #[test]
    fn the_bits_a_table_uses_are_spread_as_a_random_hash_spreads_them() {
        // Keys as the planner's are: angles by their bits, small counts.
        let hashes: Vec<u64> = (0..1u32 << 16)
            .map(|i| {
                let links = [f64::from(i % 256) * 0.01, f64::from(i / 256) * -0.02, 0.5, 1.0, 0.0].map(f64::to_bits);
                let counts = [i64::from(i % 7), i64::from(i % 256), i64::from(i / 256), 0, -40, 12];
                BuildHasherDefault::<FastHasher>::default().hash_one((links, counts, None::<crate::kin::Config>))
            })
            .collect();
        // 2^16 keys into 2^16 buckets: a random hash fills 63% of them.
        let low: std::collections::HashSet<u64> = hashes.iter().map(|h| h & 0xFFFF).collect();
        assert!(low.len() > 39_000, "{}", low.len());
        let top: std::collections::HashSet<u64> = hashes.iter().map(|h| h >> 57).collect();
        assert_eq!(top.len(), 128);
    }
}
