//! A fast hash for the compiler's tables keyed by its own values (a plan
//! by its op and the arm's state; an encoded segment by what it encodes).
//! Std's SipHash is built to resist keys chosen to collide; these keys are
//! counts and the inverse kinematics' angles, looked up once per executed
//! op, and SipHash's cost was a tenth of a large compile. A collision only
//! costs time, never a wrong answer: the tables compare whole keys.

use std::hash::{BuildHasherDefault, Hasher};

/// A `HashMap` with [`FastHasher`].
pub(crate) type FastMap<K, V> = std::collections::HashMap<K, V, BuildHasherDefault<FastHasher>>;

/// FxHash's multiply-rotate over 64-bit words, with a final mix so every
/// bit of the key reaches the bits the table uses.
#[derive(Default)]
pub(crate) struct FastHasher(u64);

impl FastHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(5) ^ word).wrapping_mul(0x9E37_79B9_7F4A_7C15);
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
        let mut last = [0u8; 8];
        last[..rest.len()].copy_from_slice(rest);
        // The length too, so that trailing zero bytes count.
        self.add(u64::from_le_bytes(last) ^ ((bytes.len() as u64) << 56));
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
        // MurmurHash3's finaliser.
        let mut h = self.0;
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
        let hash =
            |k: &([u64; 5], [i64; 6], Option<(bool, bool)>)| BuildHasherDefault::<FastHasher>::default().hash_one(k);
        let base = ([1, 2, 3, 4, 5], [6, 7, 8, 9, 10, 11], Some((true, false)));
        let mut seen = std::collections::HashSet::new();
        seen.insert(hash(&base));
        for i in 0..5 {
            let mut k = base;
            k.0[i] ^= 1 << 63;
            assert!(seen.insert(hash(&k)));
        }
        for i in 0..6 {
            let mut k = base;
            k.1[i] += 1;
            assert!(seen.insert(hash(&k)));
        }
        assert!(seen.insert(hash(&(base.0, base.1, None))));
        assert!(seen.insert(hash(&(base.0, base.1, Some((false, false))))));
    }
}
