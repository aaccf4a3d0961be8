//! The distributions of a Monte-Carlo study's parameters, written as the command line takes
//! them: `normal(mu,sigma)`, `uniform(a,b)`, `lognormal(mu,sigma)`, `triangular(a,c,b)`.
//!
//! A study draws a parameter as `quantile(u)` of a design's coordinate `u` in (0, 1)
//! (inverse-transform sampling), so a Latin hypercube or a Sobol' design keeps its
//! stratification in the parameters.

use super::normal::inverse_normal;
use super::rng::{UNIT_MAX, UNIT_MIN};
use crate::{Invalid, Result};

/// The probability distribution of one parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Normal with mean `mu` and standard deviation `sigma > 0`.
    Normal {
        /// Mean, in the parameter's unit.
        mu: f64,
        /// Standard deviation (> 0), in the parameter's unit.
        sigma: f64,
    },
    /// Uniform on `[a, b]`, `a < b`.
    Uniform {
        /// Lower end, in the parameter's unit.
        a: f64,
        /// Upper end, in the parameter's unit.
        b: f64,
    },
    /// Log-normal: `exp(N)` with `N` normal of mean `mu` and standard deviation `sigma > 0` —
    /// `mu` and `sigma` are those of the underlying normal (of the logarithm), not of the value:
    /// the median is `e^mu`, and `lognormal(0, 0.35)` spans about a factor of two either side
    /// between P2.5 and P97.5 (`e^{±1.96·0.35}` = 0.50 and 1.99).
    Lognormal {
        /// Mean of `ln(value)`, the value in the parameter's (SI) unit; `e^mu` is the median.
        mu: f64,
        /// Standard deviation of the logarithm (> 0), dimensionless.
        sigma: f64,
    },
    /// Triangular on `[a, b]` with mode `c`, `a ≤ c ≤ b`, `a < b`.
    Triangular {
        /// Lower end (minimum), in the parameter's unit.
        a: f64,
        /// Mode, in the parameter's unit.
        c: f64,
        /// Upper end (maximum), in the parameter's unit.
        b: f64,
    },
}

/// How the distributions are written, for messages.
const FORMS: &str =
    "must be `normal(mu,sigma)`, `uniform(a,b)`, `lognormal(mu,sigma)` or `triangular(a,c,b)`";

/// The smallest and largest unit values a design gives (2^-53 and 1 − 2^-53): the quantiles
/// there must be finite.
const U_EXTREMES: [f64; 2] = [UNIT_MIN, UNIT_MAX];

impl Distribution {
    /// The distribution written `text` (spaces around the name and the numbers allowed), for
    /// the option `field`. Invalid input, naming the field, the text and the rule, when the form
    /// or the name is unknown, a parameter is missing or not a finite number, `sigma ≤ 0`,
    /// `a ≥ b`, the mode outside `[a, b]`, or the values would overflow.
    pub fn parse(text: &str, field: &str) -> Result<Distribution> {
        let invalid = |rule: String| -> crate::Error { Invalid::option(field, text, rule).into() };
        let t = text.trim();
        let (name, inner) = match (t.find('('), t.strip_suffix(')')) {
            (Some(open), Some(body)) => (t[..open].trim(), &body[open + 1..]),
            _ => return Err(invalid(FORMS.to_string())),
        };
        let (names, arity): (&[&str], usize) = match name {
            "normal" | "lognormal" => (&["mu", "sigma"], 2),
            "uniform" => (&["a", "b"], 2),
            "triangular" => (&["a", "c", "b"], 3),
            _ => return Err(invalid(format!("unknown distribution `{name}`: {FORMS}"))),
        };
        let parts: Vec<&str> = inner.split(',').map(str::trim).collect();
        if parts.len() != arity {
            return Err(invalid(format!(
                "`{name}` takes {arity} parameters ({}), {} given",
                names.join(", "),
                parts.len()
            )));
        }
        let mut x = [0.0; 3];
        for (k, part) in parts.iter().enumerate() {
            x[k] = match part.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => {
                    return Err(invalid(format!(
                        "{} = `{part}` must be a finite number",
                        names[k]
                    )));
                }
            };
        }
        let dist = match name {
            "normal" => Distribution::Normal {
                mu: x[0],
                sigma: x[1],
            },
            "lognormal" => Distribution::Lognormal {
                mu: x[0],
                sigma: x[1],
            },
            "uniform" => Distribution::Uniform { a: x[0], b: x[1] },
            _ => Distribution::Triangular {
                a: x[0],
                c: x[1],
                b: x[2],
            },
        };
        dist.check().map_err(invalid)?;
        Ok(dist)
    }

    /// The rules on the parameters, as a message when one is broken.
    fn check(&self) -> std::result::Result<(), String> {
        match *self {
            Distribution::Normal { sigma, .. } | Distribution::Lognormal { sigma, .. }
                if sigma <= 0.0 =>
            {
                return Err(format!("sigma = {sigma} must be > 0"));
            }
            Distribution::Uniform { a, b } if a >= b => {
                return Err(format!("must have a < b: a = {a}, b = {b}"));
            }
            Distribution::Triangular { a, c, b } if !(a < b && a <= c && c <= b) => {
                return Err(format!(
                    "must have a <= c <= b and a < b: a = {a}, c = {c}, b = {b}"
                ));
            }
            _ => {}
        }
        let [lo, hi] = U_EXTREMES.map(|u| self.quantile(u));
        if !(lo.is_finite() && hi.is_finite() && self.mean().is_finite() && self.std().is_finite())
        {
            return Err(format!(
                "its values must be finite numbers: the quantiles at 2^-53 and 1 − 2^-53 are \
                 {lo:e} and {hi:e}, the mean {:e}, the standard deviation {:e}",
                self.mean(),
                self.std()
            ));
        }
        Ok(())
    }

    /// The value below which a fraction `u` of the distribution lies (the inverse CDF), for `u`
    /// in (0, 1); a design's coordinate gives a draw. The normal quantile is Wichura's AS 241
    /// (relative accuracy about 1e-16).
    pub fn quantile(&self, u: f64) -> f64 {
        match *self {
            Distribution::Normal { mu, sigma } => mu + sigma * inverse_normal(u),
            Distribution::Lognormal { mu, sigma } => (mu + sigma * inverse_normal(u)).exp(),
            Distribution::Uniform { a, b } => a + u * (b - a),
            Distribution::Triangular { a, c, b } => {
                let width = b - a;
                if u * width < c - a {
                    a + (u * width * (c - a)).sqrt()
                } else {
                    b - ((1.0 - u) * width * (b - c)).sqrt()
                }
            }
        }
    }

    /// The `p`-th percentile, `p` in per cent (0 < p < 100): `quantile(p / 100)`.
    pub fn percentile(&self, p: f64) -> f64 {
        self.quantile(p / 100.0)
    }

    /// The mean, in the parameter's unit.
    pub fn mean(&self) -> f64 {
        match *self {
            Distribution::Normal { mu, .. } => mu,
            Distribution::Lognormal { mu, sigma } => (mu + 0.5 * sigma * sigma).exp(),
            Distribution::Uniform { a, b } => 0.5 * (a + b),
            Distribution::Triangular { a, c, b } => (a + b + c) / 3.0,
        }
    }

    /// The standard deviation, in the parameter's unit.
    pub fn std(&self) -> f64 {
        match *self {
            Distribution::Normal { sigma, .. } => sigma,
            Distribution::Lognormal { mu, sigma } => {
                let s2 = sigma * sigma;
                s2.exp_m1().sqrt() * (mu + 0.5 * s2).exp()
            }
            Distribution::Uniform { a, b } => (b - a) / 12f64.sqrt(),
            Distribution::Triangular { a, c, b } => {
                ((a * a + b * b + c * c - a * b - a * c - b * c) / 18.0).sqrt()
            }
        }
    }
}

/// Written as [`Distribution::parse`] reads it, numbers in Rust's shortest round-trip form.
impl std::fmt::Display for Distribution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Distribution::Normal { mu, sigma } => write!(f, "normal({mu:?},{sigma:?})"),
            Distribution::Lognormal { mu, sigma } => write!(f, "lognormal({mu:?},{sigma:?})"),
            Distribution::Uniform { a, b } => write!(f, "uniform({a:?},{b:?})"),
            Distribution::Triangular { a, c, b } => write!(f, "triangular({a:?},{c:?},{b:?})"),
        }
    }
}
