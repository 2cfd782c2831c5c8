//! The one way an input is checked: every problem collected as a [`Problem`] with its key path,
//! none returned early, so whoever wrote the file sees all of them at once. The chassis
//! description, the hydraulic cylinder's spec and the controllers' configurations are all
//! checked through [`Checks`].
//!
//! ```
//! use chassis_model::Checks;
//!
//! let mut c = Checks::under("controller");
//! c.positive("pid.max_rate_m_s", 0.0);
//! c.finite("target", f64::NAN);
//! let keys: Vec<String> = c.into_problems().into_iter().map(|p| p.key).collect();
//! assert_eq!(keys, ["controller.pid.max_rate_m_s", "controller.target"]);
//! ```

use crate::error::Problem;

/// The largest magnitude of any number in a description, in its SI unit. The largest real
/// values are the oil's and the lines' bulk moduli, about 1.5e9 Pa; a value far beyond is a slip
/// of the exponent (`1e308` for `0.308`), and would reach the physics engine as an infinity.
pub const MAX_MAGNITUDE: f64 = 1e12;

/// The problems found so far, in the order found, each key under an optional prefix (the
/// table the checked value sits in: `controller`, `scenario.controller`).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Checks {
    prefix: String,
    problems: Vec<Problem>,
}

impl Checks {
    /// Checks whose keys are written as given.
    pub fn new() -> Self {
        Self::default()
    }

    /// Checks whose keys are written under `prefix` (`prefix.key`; as given when it is empty).
    pub fn under(prefix: &str) -> Self {
        Self {
            prefix: prefix.to_owned(),
            problems: Vec::new(),
        }
    }

    /// The full key path of `key`.
    pub fn key(&self, key: &str) -> String {
        if self.prefix.is_empty() {
            key.to_owned()
        } else {
            format!("{}.{key}", self.prefix)
        }
    }

    /// A problem at `key`.
    pub fn fail(&mut self, key: &str, message: impl Into<String>) {
        let key = self.key(key);
        self.problems.push(Problem::new(key, message));
    }

    /// Problems found elsewhere, their keys already complete.
    pub fn extend(&mut self, problems: impl IntoIterator<Item = Problem>) {
        self.problems.extend(problems);
    }

    /// Whether `v` is a finite number of a size this machine has (below [`MAX_MAGNITUDE`]); a
    /// problem at `key` when not.
    pub fn finite(&mut self, key: &str, v: f64) -> bool {
        if !v.is_finite() {
            self.fail(key, format!("must be a finite number, found {v}"));
            false
        } else if v.abs() > MAX_MAGNITUDE {
            self.fail(
                key,
                format!(
                    "{v:e} is no size of this machine (every value is below {MAX_MAGNITUDE:e} in \
                     SI units)"
                ),
            );
            false
        } else {
            true
        }
    }

    /// `v` finite and above zero.
    pub fn positive(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v <= 0.0 {
            self.fail(key, format!("must be positive, found {v}"));
        }
    }

    /// `v` finite and not below zero.
    pub fn non_negative(&mut self, key: &str, v: f64) {
        if self.finite(key, v) && v < 0.0 {
            self.fail(key, format!("must not be negative, found {v}"));
        }
    }

    /// Every element finite, each named `key[i]`.
    pub fn finite_all(&mut self, key: &str, v: &[f64]) {
        for (i, x) in v.iter().enumerate() {
            self.finite(&format!("{key}[{i}]"), *x);
        }
    }

    /// Whether nothing has been found.
    pub fn is_empty(&self) -> bool {
        self.problems.is_empty()
    }

    /// What has been found, in the order found.
    pub fn problems(&self) -> &[Problem] {
        &self.problems
    }

    /// What has been found, in the order found.
    pub fn into_problems(self) -> Vec<Problem> {
        self.problems
    }

    /// `Ok` when nothing was found, else every problem.
    pub fn into_result(self) -> Result<(), Vec<Problem>> {
        if self.problems.is_empty() {
            Ok(())
        } else {
            Err(self.problems)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_problem_is_kept_with_its_key_in_the_order_found() {
        let mut c = Checks::new();
        c.positive("wheel.radius_m", -1.0);
        c.non_negative("wheel.radial_damping_n_s_m", 1.0);
        c.finite_all("geometry.rear_pivot_m", &[0.0, f64::INFINITY]);
        c.finite("hydraulics.bore_m", 1e308);
        let keys: Vec<&str> = c.problems().iter().map(|p| p.key.as_str()).collect();
        assert_eq!(
            keys,
            [
                "wheel.radius_m",
                "geometry.rear_pivot_m[1]",
                "hydraulics.bore_m"
            ]
        );
        assert!(c.problems()[2].message.contains("no size of this machine"));
        assert!(c.into_result().is_err());
        assert_eq!(Checks::under("controller").into_result(), Ok(()));
    }
}
