//! The simulator's one hash and one seeded generator, written out here so that their output never
//! changes with a dependency's version or the platform: results, fingerprints, recording ids and
//! generated terrain are compared across builds and machines.
//!
//! - [`Fnv1a`]: FNV-1a, 64 bit (offset basis 0xcbf29ce484222325, prime 0x100000001b3), over
//!   bytes. The result hash of a run ([`crate::metrics::ResultHasher`]) feeds it the bits of the
//!   logged numbers; sweeps hash their inputs with it, recordings their scenario.
//! - [`SplitMix64`] (Steele, Lea & Flood 2014): a tiny, fast, well-mixed 64-bit generator, the
//!   noise of the roughness generator and the seeds of a sweep's samples.
//!
//! ```
//! use sim::stable::{Fnv1a, SplitMix64};
//! let mut h = Fnv1a::new();
//! h.write(b"a");
//! assert_eq!(h.value(), 0xaf63_dc4c_8601_ec8c); // the published test vector
//! let mut rng = SplitMix64(7);
//! assert_ne!(rng.next_u64(), rng.next_u64());
//! ```

/// FNV-1a 64 over a stream of bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fnv1a(u64);

impl Fnv1a {
    pub const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
    pub const PRIME: u64 = 0x0000_0100_0000_01b3;

    pub const fn new() -> Self {
        Self(Self::OFFSET_BASIS)
    }

    /// Add bytes in order.
    pub fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }

    pub fn value(&self) -> u64 {
        self.0
    }

    /// The hash as 16 lower-case hex digits.
    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

impl Default for Fnv1a {
    fn default() -> Self {
        Self::new()
    }
}

/// SplitMix64: each output is the state, advanced by [`SplitMix64::GAMMA`], through a
/// bijective mixer.
#[derive(Debug, Clone)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The state's increment (the golden ratio's 64-bit fraction).
    pub const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(Self::GAMMA);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// The first output of a generator seeded with `seed`: a well-mixed function of it.
    pub fn first(seed: u64) -> u64 {
        Self(seed).next_u64()
    }

    /// Uniform in the open interval (0, 1): 53 random bits, offset by half a step.
    pub fn uniform_open(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal sample (Box–Muller, one of the pair: simpler, and speed is no issue).
    pub fn gaussian(&mut self) -> f64 {
        let u1 = self.uniform_open();
        let u2 = self.uniform_open();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_the_reference_stream() {
        // The reference implementation's first outputs for seed 1234567.
        let mut rng = SplitMix64(1_234_567);
        let got: Vec<u64> = (0..3).map(|_| rng.next_u64()).collect();
        assert_eq!(
            got,
            [
                6_457_827_717_110_365_317,
                3_203_168_211_198_807_973,
                9_817_491_932_198_370_423
            ]
        );
        assert_eq!(SplitMix64::first(1_234_567), got[0]);
    }
}
