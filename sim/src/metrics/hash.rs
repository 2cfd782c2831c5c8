//! A hash of the logged numbers, so two runs can be compared exactly.
//!
//! FNV-1a, 64 bit ([`crate::stable::Fnv1a`]), over the eight little-endian bytes of
//! `f64::to_bits` of every logged value, row by row, column by column.
//! Every NaN is hashed as `f64::NAN`: the CSV cannot carry a NaN's payload, and the hash must be
//! recomputable from the file. Printed as 16 lower-case hex digits.

use crate::stable::Fnv1a;

/// FNV-1a 64 over the bits of a stream of f64 values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ResultHasher {
    state: Fnv1a,
    values: u64,
}

impl Default for ResultHasher {
    fn default() -> Self {
        Self::new()
    }
}

impl ResultHasher {
    pub fn new() -> Self {
        Self {
            state: Fnv1a::new(),
            values: 0,
        }
    }

    /// Add one value.
    pub fn update(&mut self, value: f64) {
        let bits = if value.is_nan() {
            f64::NAN.to_bits()
        } else {
            value.to_bits()
        };
        self.state.write(&bits.to_le_bytes());
        self.values += 1;
    }

    /// Add values in order.
    pub fn update_all(&mut self, values: &[f64]) {
        values.iter().for_each(|&v| self.update(v));
    }

    /// How many values went in.
    pub fn values(&self) -> u64 {
        self.values
    }

    pub fn value(&self) -> u64 {
        self.state.value()
    }

    /// The hash as 16 hex digits.
    pub fn hex(&self) -> String {
        self.state.hex()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hash(values: &[f64]) -> ResultHasher {
        let mut h = ResultHasher::new();
        h.update_all(values);
        h
    }

    #[test]
    fn equal_rows_hash_equal() {
        let row = [0.0, 1.5, -2.25e-7, 9.81, f64::INFINITY];
        assert_eq!(hash(&row), hash(&row));
        assert_eq!(hash(&row).hex().len(), 16);
    }

    #[test]
    fn one_ulp_changes_the_hash() {
        let row: [f64; 4] = [0.0, 1.5, -2.25e-7, 9.81];
        let mut bumped = row;
        bumped[3] = f64::from_bits(bumped[3].to_bits() + 1);
        assert_ne!(hash(&row).value(), hash(&bumped).value());
        // Signed zeros are different numbers in the log.
        assert_ne!(hash(&[0.0]).value(), hash(&[-0.0]).value());
        // Order matters.
        assert_ne!(hash(&[1.0, 2.0]).value(), hash(&[2.0, 1.0]).value());
    }

    #[test]
    fn nan_payloads_hash_alike() {
        let other_nan = f64::from_bits(f64::NAN.to_bits() | 1);
        assert!(other_nan.is_nan());
        assert_eq!(hash(&[other_nan]), hash(&[f64::NAN]));
    }

    #[test]
    fn matches_the_published_fnv1a_vector() {
        // FNV-1a 64 of the empty input is the offset basis; of the single byte 'a' it is
        // 0xaf63dc4c8601ec8c (the reference test vectors).
        assert_eq!(ResultHasher::new().hex(), "cbf29ce484222325");
        let mut h = Fnv1a::new();
        h.write(b"a");
        assert_eq!(h.value(), 0xaf63_dc4c_8601_ec8c);
    }
}
