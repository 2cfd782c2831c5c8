//! Membership functions with MATLAB's exact definitions.
//!
//! Each formula follows the Fuzzy Logic Toolbox (`trimf.m`, `smf.m`, ... and the C evaluator
//! behind `evalfis`), including its edge cases: a triangle with `a == b` is a right shoulder
//! that is 1 at `x == a`; `smf`/`zmf` with `a >= b` are steps at the midpoint; `gbellmf` at its
//! centre with `b <= 0`. Powers are written as `powf(2.0)` like the toolbox's `pow(.., 2.0)` so
//! that the numbers match operation for operation.

/// One parameterised membership function. Parameters are in MATLAB's order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MembershipFunction {
    /// Triangle `[a b c]`, `a <= b <= c`.
    Trimf { a: f64, b: f64, c: f64 },
    /// Trapezoid `[a b c d]`, `a <= b <= c <= d`.
    Trapmf { a: f64, b: f64, c: f64, d: f64 },
    /// Gaussian `[sigma c]`, `sigma != 0`.
    Gaussmf { sigma: f64, c: f64 },
    /// Two-sided Gaussian `[sigma1 c1 sigma2 c2]`: left flank below `c1`, right flank above `c2`.
    Gauss2mf {
        sigma1: f64,
        c1: f64,
        sigma2: f64,
        c2: f64,
    },
    /// Generalised bell `[a b c]`: `1 / (1 + |(x-c)/a|^(2b))`, `a != 0`.
    Gbellmf { a: f64, b: f64, c: f64 },
    /// Sigmoid `[a c]`: `1 / (1 + exp(-a (x-c)))`.
    Sigmf { a: f64, c: f64 },
    /// Absolute difference of two sigmoids `[a1 c1 a2 c2]`.
    Dsigmf { a1: f64, c1: f64, a2: f64, c2: f64 },
    /// Product of two sigmoids `[a1 c1 a2 c2]`.
    Psigmf { a1: f64, c1: f64, a2: f64, c2: f64 },
    /// Z-shaped spline `[a b]`: 1 below `a`, 0 above `b`.
    Zmf { a: f64, b: f64 },
    /// S-shaped spline `[a b]`: 0 below `a`, 1 above `b`.
    Smf { a: f64, b: f64 },
    /// Pi-shaped `[a b c d]`: `smf([a b]) * zmf([c d])`.
    Pimf { a: f64, b: f64, c: f64, d: f64 },
}

impl MembershipFunction {
    /// The type names accepted by [`Self::from_name`], as MATLAB spells them.
    pub const TYPE_NAMES: [&'static str; 11] = [
        "trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf", "zmf",
        "smf", "pimf",
    ];

    /// Builds a function from MATLAB's type name and parameter vector, checking the parameter
    /// count and the conditions under which MATLAB refuses to evaluate it. The error is a plain
    /// message; the caller adds the file and key.
    pub fn from_name(kind: &str, p: &[f64]) -> Result<Self, String> {
        let want = match kind {
            "trimf" | "gbellmf" => 3,
            "trapmf" | "gauss2mf" | "dsigmf" | "psigmf" | "pimf" => 4,
            "gaussmf" | "sigmf" | "zmf" | "smf" => 2,
            _ => {
                return Err(format!(
                    "unknown membership function `{kind}` (expected one of {})",
                    Self::TYPE_NAMES.join(", ")
                ));
            }
        };
        if p.len() != want {
            return Err(format!("`{kind}` takes {want} parameters, got {}", p.len()));
        }
        if let Some(bad) = p.iter().find(|v| !v.is_finite()) {
            return Err(format!("parameter {bad} is not a finite number"));
        }
        let mf = match kind {
            "trimf" => Self::Trimf {
                a: p[0],
                b: p[1],
                c: p[2],
            },
            "trapmf" => Self::Trapmf {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            },
            "gaussmf" => Self::Gaussmf {
                sigma: p[0],
                c: p[1],
            },
            "gauss2mf" => Self::Gauss2mf {
                sigma1: p[0],
                c1: p[1],
                sigma2: p[2],
                c2: p[3],
            },
            "gbellmf" => Self::Gbellmf {
                a: p[0],
                b: p[1],
                c: p[2],
            },
            "sigmf" => Self::Sigmf { a: p[0], c: p[1] },
            "dsigmf" => Self::Dsigmf {
                a1: p[0],
                c1: p[1],
                a2: p[2],
                c2: p[3],
            },
            "psigmf" => Self::Psigmf {
                a1: p[0],
                c1: p[1],
                a2: p[2],
                c2: p[3],
            },
            "zmf" => Self::Zmf { a: p[0], b: p[1] },
            "smf" => Self::Smf { a: p[0], b: p[1] },
            _ => Self::Pimf {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            },
        };
        mf.check()?;
        Ok(mf)
    }

    /// MATLAB's type name.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Trimf { .. } => "trimf",
            Self::Trapmf { .. } => "trapmf",
            Self::Gaussmf { .. } => "gaussmf",
            Self::Gauss2mf { .. } => "gauss2mf",
            Self::Gbellmf { .. } => "gbellmf",
            Self::Sigmf { .. } => "sigmf",
            Self::Dsigmf { .. } => "dsigmf",
            Self::Psigmf { .. } => "psigmf",
            Self::Zmf { .. } => "zmf",
            Self::Smf { .. } => "smf",
            Self::Pimf { .. } => "pimf",
        }
    }

    /// The parameter vector in MATLAB's order.
    pub fn params(&self) -> Vec<f64> {
        match *self {
            Self::Trimf { a, b, c } | Self::Gbellmf { a, b, c } => vec![a, b, c],
            Self::Trapmf { a, b, c, d } | Self::Pimf { a, b, c, d } => vec![a, b, c, d],
            Self::Gaussmf { sigma, c } => vec![sigma, c],
            Self::Gauss2mf {
                sigma1,
                c1,
                sigma2,
                c2,
            } => vec![sigma1, c1, sigma2, c2],
            Self::Sigmf { a, c } => vec![a, c],
            Self::Dsigmf { a1, c1, a2, c2 } | Self::Psigmf { a1, c1, a2, c2 } => {
                vec![a1, c1, a2, c2]
            }
            Self::Zmf { a, b } | Self::Smf { a, b } => vec![a, b],
        }
    }

    /// The conditions under which MATLAB raises "Illegal parameters".
    fn check(&self) -> Result<(), String> {
        let problem = match *self {
            Self::Trimf { a, b, c } => {
                (!(a <= b && b <= c)).then(|| format!("trimf needs a <= b <= c, got [{a} {b} {c}]"))
            }
            Self::Trapmf { a, b, c, d } => (!(a <= b && b <= c && c <= d))
                .then(|| format!("trapmf needs a <= b <= c <= d, got [{a} {b} {c} {d}]")),
            Self::Gaussmf { sigma, .. } => {
                (sigma == 0.0).then(|| "gaussmf needs sigma != 0".to_string())
            }
            Self::Gauss2mf { sigma1, sigma2, .. } => (sigma1 == 0.0 || sigma2 == 0.0)
                .then(|| "gauss2mf needs sigma1 != 0 and sigma2 != 0".to_string()),
            Self::Gbellmf { a, .. } => (a == 0.0).then(|| "gbellmf needs a != 0".to_string()),
            _ => None,
        };
        problem.map_or(Ok(()), Err)
    }

    /// The degree of membership of `x`.
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            Self::Trimf { a, b, c } => trimf(x, a, b, c),
            Self::Trapmf { a, b, c, d } => trapmf(x, a, b, c, d),
            Self::Gaussmf { sigma, c } => gaussmf(x, sigma, c),
            Self::Gauss2mf {
                sigma1,
                c1,
                sigma2,
                c2,
            } => gauss2mf(x, sigma1, c1, sigma2, c2),
            Self::Gbellmf { a, b, c } => gbellmf(x, a, b, c),
            Self::Sigmf { a, c } => sigmf(x, a, c),
            Self::Dsigmf { a1, c1, a2, c2 } => (sigmf(x, a1, c1) - sigmf(x, a2, c2)).abs(),
            Self::Psigmf { a1, c1, a2, c2 } => sigmf(x, a1, c1) * sigmf(x, a2, c2),
            Self::Zmf { a, b } => zmf(x, a, b),
            Self::Smf { a, b } => smf(x, a, b),
            Self::Pimf { a, b, c, d } => smf(x, a, b) * zmf(x, c, d),
        }
    }
}

fn indicator(condition: bool) -> f64 {
    if condition { 1.0 } else { 0.0 }
}

/// Degenerate triangles are shoulders (or a single spike): MATLAB puts the 1 at `x == b`.
pub fn trimf(x: f64, a: f64, b: f64, c: f64) -> f64 {
    if a == b && b == c {
        return indicator(x == a);
    }
    if a == b {
        return (c - x) / (c - b) * indicator(b <= x) * indicator(x <= c);
    }
    if b == c {
        return (x - a) / (b - a) * indicator(a <= x) * indicator(x <= b);
    }
    ((x - a) / (b - a)).min((c - x) / (c - b)).max(0.0)
}

pub fn trapmf(x: f64, a: f64, b: f64, c: f64, d: f64) -> f64 {
    let rising = if b <= x {
        1.0
    } else if x < a {
        0.0
    } else if a != b {
        (x - a) / (b - a)
    } else {
        0.0
    };
    let falling = if x <= c {
        1.0
    } else if d < x {
        0.0
    } else if c != d {
        (d - x) / (d - c)
    } else {
        0.0
    };
    rising.min(falling)
}

pub fn gaussmf(x: f64, sigma: f64, c: f64) -> f64 {
    let t = (x - c) / sigma;
    (-t * t / 2.0).exp()
}

pub fn gauss2mf(x: f64, sigma1: f64, c1: f64, sigma2: f64, c2: f64) -> f64 {
    let left = if x >= c1 {
        1.0
    } else {
        (-((x - c1) / sigma1).powf(2.0) / 2.0).exp()
    };
    let right = if x <= c2 {
        1.0
    } else {
        (-((x - c2) / sigma2).powf(2.0) / 2.0).exp()
    };
    left * right
}

/// At the centre `tmp == 0`: MATLAB defines 0^0 as giving 0.5 and 0^(negative) as giving 0.
pub fn gbellmf(x: f64, a: f64, b: f64, c: f64) -> f64 {
    let tmp = ((x - c) / a).powf(2.0);
    if tmp == 0.0 && b == 0.0 {
        0.5
    } else if tmp == 0.0 && b < 0.0 {
        0.0
    } else {
        1.0 / (1.0 + tmp.powf(b))
    }
}

pub fn sigmf(x: f64, a: f64, c: f64) -> f64 {
    1.0 / (1.0 + (-a * (x - c)).exp())
}

/// With `a >= b` MATLAB makes it a step: 1 from the midpoint on.
pub fn smf(x: f64, a: f64, b: f64) -> f64 {
    if a >= b {
        return indicator(x >= (a + b) / 2.0);
    }
    if x <= a {
        0.0
    } else if x <= (a + b) / 2.0 {
        2.0 * ((x - a) / (b - a)).powf(2.0)
    } else if x <= b {
        1.0 - 2.0 * ((b - x) / (b - a)).powf(2.0)
    } else {
        1.0
    }
}

/// With `a >= b` MATLAB makes it a step: 1 up to the midpoint.
pub fn zmf(x: f64, a: f64, b: f64) -> f64 {
    if a >= b {
        return indicator(x <= (a + b) / 2.0);
    }
    if x <= a {
        1.0
    } else if x <= (a + b) / 2.0 {
        1.0 - 2.0 * ((x - a) / (b - a)).powf(2.0)
    } else if x <= b {
        2.0 * ((b - x) / (b - a)).powf(2.0)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    fn mf(kind: &str, p: &[f64]) -> MembershipFunction {
        MembershipFunction::from_name(kind, p).expect("valid test parameters")
    }

    #[test]
    fn trimf_slopes_peak_and_feet() {
        let t = mf("trimf", &[0.0, 2.0, 6.0]);
        assert_eq!(t.eval(-1.0), 0.0);
        assert_eq!(t.eval(0.0), 0.0);
        assert!(close(t.eval(1.0), 0.5)); // (1-0)/(2-0)
        assert_eq!(t.eval(2.0), 1.0);
        assert!(close(t.eval(5.0), 0.25)); // (6-5)/(6-2)
        assert_eq!(t.eval(6.0), 0.0);
        assert_eq!(t.eval(7.0), 0.0);
    }

    #[test]
    fn trimf_degenerate_shoulders_follow_matlab() {
        // a == b: a right shoulder that is 1 at x == a, 0 below it.
        let left = mf("trimf", &[0.0, 0.0, 1.0]);
        assert_eq!(left.eval(0.0), 1.0);
        assert_eq!(left.eval(-0.1), 0.0);
        assert!(close(left.eval(0.25), 0.75));
        assert_eq!(left.eval(1.0), 0.0);
        // b == c: a left shoulder that is 1 at x == c.
        let right = mf("trimf", &[0.0, 1.0, 1.0]);
        assert_eq!(right.eval(1.0), 1.0);
        assert!(close(right.eval(0.25), 0.25));
        assert_eq!(right.eval(1.5), 0.0);
        // a == b == c: a spike.
        let spike = mf("trimf", &[2.0, 2.0, 2.0]);
        assert_eq!(spike.eval(2.0), 1.0);
        assert_eq!(spike.eval(2.0001), 0.0);
    }

    #[test]
    fn trapmf_plateau_and_flanks() {
        let t = mf("trapmf", &[0.0, 1.0, 3.0, 5.0]);
        assert_eq!(t.eval(-0.5), 0.0);
        assert!(close(t.eval(0.5), 0.5));
        assert_eq!(t.eval(1.0), 1.0);
        assert_eq!(t.eval(2.0), 1.0);
        assert!(close(t.eval(4.5), 0.25)); // (5-4.5)/(5-3)
        assert_eq!(t.eval(5.0), 0.0);
        // Vertical flanks (a == b, c == d) are a rectangle including both edges.
        let r = mf("trapmf", &[1.0, 1.0, 2.0, 2.0]);
        assert_eq!(r.eval(1.0), 1.0);
        assert_eq!(r.eval(2.0), 1.0);
        assert_eq!(r.eval(0.999), 0.0);
        assert_eq!(r.eval(2.001), 0.0);
    }

    #[test]
    fn gaussmf_and_gauss2mf() {
        let g = mf("gaussmf", &[2.0, 1.0]);
        assert_eq!(g.eval(1.0), 1.0);
        // One sigma away: exp(-1/2).
        assert!(close(g.eval(3.0), (-0.5f64).exp()));
        assert!(close(g.eval(-1.0), (-0.5f64).exp()));
        let g2 = mf("gauss2mf", &[1.0, 0.0, 2.0, 3.0]);
        assert_eq!(g2.eval(0.0), 1.0);
        assert_eq!(g2.eval(1.5), 1.0); // between the centres: flat top
        assert_eq!(g2.eval(3.0), 1.0);
        assert!(close(g2.eval(-1.0), (-0.5f64).exp())); // left sigma 1
        assert!(close(g2.eval(5.0), (-0.5f64).exp())); // right sigma 2
        // Centres the wrong way round: both flanks act and the top falls below 1.
        let g3 = mf("gauss2mf", &[1.0, 1.0, 1.0, 0.0]);
        let half = 0.5f64;
        assert!(close(g3.eval(0.5), (-half * half / 2.0).exp().powi(2)));
    }

    #[test]
    fn gbellmf_values_and_centre_edge_cases() {
        let g = mf("gbellmf", &[2.0, 3.0, 1.0]);
        assert_eq!(g.eval(1.0), 1.0);
        assert!(close(g.eval(3.0), 0.5)); // |(3-1)/2| = 1 -> 1/(1+1)
        assert!(close(g.eval(5.0), 1.0 / (1.0 + 64.0))); // 2^(2*3) = 64
        assert_eq!(mf("gbellmf", &[1.0, 0.0, 0.0]).eval(0.0), 0.5);
        assert_eq!(mf("gbellmf", &[1.0, -1.0, 0.0]).eval(0.0), 0.0);
    }

    #[test]
    fn sigmoids() {
        let s = mf("sigmf", &[2.0, 1.0]);
        assert!(close(s.eval(1.0), 0.5));
        assert!(close(s.eval(2.0), 1.0 / (1.0 + (-2.0f64).exp())));
        let d = mf("dsigmf", &[5.0, 2.0, 5.0, 7.0]);
        let expected = (sigmf(4.0, 5.0, 2.0) - sigmf(4.0, 5.0, 7.0)).abs();
        assert!(close(d.eval(4.0), expected));
        let p = mf("psigmf", &[2.0, 3.0, -5.0, 8.0]);
        assert!(close(p.eval(3.0), 0.5 * sigmf(3.0, -5.0, 8.0)));
    }

    #[test]
    fn smf_zmf_spline_formulas() {
        // [a b] = [1 3]: midpoint 2.
        let s = mf("smf", &[1.0, 3.0]);
        assert_eq!(s.eval(1.0), 0.0);
        assert!(close(s.eval(1.5), 0.125)); // 2*((1.5-1)/2)^2 = 2*0.0625
        assert!(close(s.eval(2.0), 0.5));
        assert!(close(s.eval(2.5), 0.875)); // 1 - 2*((3-2.5)/2)^2
        assert_eq!(s.eval(3.0), 1.0);
        assert_eq!(s.eval(4.0), 1.0);
        let z = mf("zmf", &[1.0, 3.0]);
        assert_eq!(z.eval(0.0), 1.0);
        assert!(close(z.eval(1.5), 0.875));
        assert!(close(z.eval(2.0), 0.5));
        assert!(close(z.eval(2.5), 0.125));
        assert_eq!(z.eval(3.0), 0.0);
    }

    #[test]
    fn smf_zmf_with_a_not_below_b_are_steps_at_the_midpoint() {
        let s = mf("smf", &[3.0, 1.0]);
        assert_eq!(s.eval(1.999), 0.0);
        assert_eq!(s.eval(2.0), 1.0);
        let z = mf("zmf", &[2.0, 2.0]);
        assert_eq!(z.eval(2.0), 1.0);
        assert_eq!(z.eval(2.001), 0.0);
    }

    #[test]
    fn pimf_is_smf_times_zmf() {
        let p = mf("pimf", &[0.0, 2.0, 4.0, 8.0]);
        assert_eq!(p.eval(3.0), 1.0);
        assert!(close(p.eval(1.0), 0.5)); // smf midpoint, zmf still 1
        assert!(close(p.eval(7.0), 2.0 * (1.0f64 / 4.0).powi(2))); // zmf's lower half: 0.125
        assert_eq!(p.eval(9.0), 0.0);
    }

    #[test]
    fn bad_parameters_are_refused_with_a_reason() {
        let err = |k: &str, p: &[f64]| MembershipFunction::from_name(k, p).unwrap_err();
        assert!(err("trimf", &[0.0, 2.0, 1.0]).contains("a <= b <= c"));
        assert!(err("trimf", &[0.0, 1.0]).contains("takes 3 parameters, got 2"));
        assert!(err("trapmf", &[0.0, 3.0, 2.0, 4.0]).contains("a <= b <= c <= d"));
        assert!(err("gaussmf", &[0.0, 1.0]).contains("sigma"));
        assert!(err("gbellmf", &[0.0, 1.0, 1.0]).contains("a != 0"));
        assert!(err("sigmf", &[f64::NAN, 1.0]).contains("finite"));
        assert!(err("bellmf", &[1.0]).contains("unknown membership function `bellmf`"));
    }

    #[test]
    fn params_round_trip_through_the_name() {
        for (kind, p) in [
            ("trimf", vec![0.0, 1.0, 2.0]),
            ("trapmf", vec![0.0, 1.0, 2.0, 3.0]),
            ("gaussmf", vec![0.5, 1.0]),
            ("gauss2mf", vec![0.5, 1.0, 0.7, 2.0]),
            ("gbellmf", vec![1.0, 2.0, 3.0]),
            ("sigmf", vec![1.0, 2.0]),
            ("dsigmf", vec![1.0, 2.0, 3.0, 4.0]),
            ("psigmf", vec![1.0, 2.0, -3.0, 4.0]),
            ("zmf", vec![1.0, 2.0]),
            ("smf", vec![1.0, 2.0]),
            ("pimf", vec![1.0, 2.0, 3.0, 4.0]),
        ] {
            let f = mf(kind, &p);
            assert_eq!(f.name(), kind);
            assert_eq!(f.params(), p);
        }
    }
}
