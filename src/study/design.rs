//! Designs on the unit hypercube: independent random points, Latin hypercubes and Sobol' points,
//! the same for a seed on every machine.
//!
//! A design's coordinates lie in [2^-53, 1 − 2^-53], strictly inside (0, 1), so that every
//! distribution's quantile of every coordinate is finite ([`super::Distribution::quantile`]
//! checks its parameters at both ends).
//!
//! - [`random`]: independent uniform points (plain Monte Carlo), drawn row by row;
//! - [`lhs`]: a Latin hypercube (McKay, Beckman & Conover 1979): in each dimension the `n`
//!   points fall one in each of the `n` strata `[k/n, (k+1)/n)`, in a random order, at a random
//!   place inside the stratum; dimension by dimension, a Fisher–Yates shuffle of the strata and
//!   then one jitter per point;
//! - [`sobol_scrambled`]: scrambled Sobol' points (see [`super::sobol_sequence`]), and
//!   [`sobol`], the unscrambled sequence itself (from the origin, so on the boundary; not a
//!   study design).
//!
//! **Sharding.** Generate the whole design once and split its rows: a point depends on its
//! index, the seed and the dimensions, never on how the rows are shared out. The random and
//! Sobol' designs are also prefix-stable (the first `n` points of a larger design are the design
//! of `n` points); a Latin hypercube is not (its strata depend on `n`).

use super::points::Points;
use super::rng::{Stream, UNIT_MAX, UNIT_MIN, below, generator, open_unit};
use crate::{Invalid, Result};

pub use super::sobol_sequence::{MAX_DIMENSIONS, MAX_POINTS, sobol, sobol_scrambled};

/// How the points of a study fill the unit hypercube.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Design {
    /// Independent uniform points.
    Random,
    /// A Latin hypercube: one point per stratum in every dimension.
    Lhs,
    /// Scrambled Sobol' points (at most [`MAX_DIMENSIONS`] dimensions and [`MAX_POINTS`] points).
    Sobol,
}

impl Design {
    /// Every design, in the order the names are listed in messages.
    pub const ALL: [Design; 3] = [Design::Lhs, Design::Sobol, Design::Random];

    /// The design's name as written (`random`, `lhs`, `sobol`).
    pub fn name(self) -> &'static str {
        match self {
            Design::Random => "random",
            Design::Lhs => "lhs",
            Design::Sobol => "sobol",
        }
    }

    /// The design named `text` (`random`, `lhs` or `sobol`); invalid input naming `field`
    /// otherwise.
    pub fn parse(text: &str, field: &str) -> Result<Design> {
        Design::ALL
            .into_iter()
            .find(|d| d.name() == text.trim())
            .ok_or_else(|| {
                Invalid::option(field, text, "must be one of `lhs`, `sobol`, `random`").into()
            })
    }
}

impl std::fmt::Display for Design {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// `n` points of `d` dimensions from `design` and `seed`, strictly inside (0, 1)^d. Invalid
/// when `n` or `d` is 0, or beyond a Sobol' design's limits.
pub fn unit_points(design: Design, n: usize, d: usize, seed: u64) -> Result<Points> {
    check(n, d)?;
    match design {
        Design::Random => random(n, d, seed),
        Design::Lhs => lhs(n, d, seed),
        Design::Sobol => sobol_scrambled(n, d, seed),
    }
}

/// At least one point of at least one dimension, and `n·d` values addressable.
fn check(n: usize, d: usize) -> Result<()> {
    if n == 0 {
        return Err(Invalid::option("samples", n, "must be at least 1").into());
    }
    if d == 0 {
        return Err(Invalid::option("dimensions", d, "must be at least 1").into());
    }
    if n.checked_mul(d).is_none_or(|v| v > isize::MAX as usize / 8) {
        return Err(Invalid::option(
            "samples",
            n,
            format!("{n} points of {d} dimensions do not fit in memory"),
        )
        .into());
    }
    Ok(())
}

/// `n` independent uniform points of `d` dimensions from `seed`, drawn row by row.
pub fn random(n: usize, d: usize, seed: u64) -> Result<Points> {
    check(n, d)?;
    let mut rng = generator(seed, Stream::Random);
    let values = (0..n * d).map(|_| open_unit(&mut rng)).collect();
    Ok(Points::from_values(d, values))
}

/// A Latin hypercube of `n` points in `d` dimensions from `seed`: in every dimension, point `i`
/// lies in stratum `π(i)` of a random permutation `π`, at `(π(i) + u_i)/n`, `u_i` uniform in
/// (0, 1).
pub fn lhs(n: usize, d: usize, seed: u64) -> Result<Points> {
    check(n, d)?;
    let mut rng = generator(seed, Stream::Lhs);
    let mut values = vec![0.0; n * d];
    let mut strata: Vec<usize> = Vec::with_capacity(n);
    for j in 0..d {
        strata.clear();
        strata.extend(0..n);
        for i in (1..n).rev() {
            let k = below(&mut rng, i as u64 + 1) as usize;
            strata.swap(i, k);
        }
        for (i, &s) in strata.iter().enumerate() {
            // (n − 1 + u)/n can round up and u/n fall below 2^-53: keep to the designs' range
            // (inside the point's stratum either way).
            let u = (s as f64 + open_unit(&mut rng)) / n as f64;
            values[i * d + j] = u.clamp(UNIT_MIN, UNIT_MAX);
        }
    }
    Ok(Points::from_values(d, values))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names round-trip; an unknown name is refused with the list.
    #[test]
    fn names_round_trip() {
        for d in Design::ALL {
            assert_eq!(Design::parse(d.name(), "design").unwrap(), d);
        }
        let e = Design::parse("halton", "design").unwrap_err().to_string();
        assert!(
            e.contains("design") && e.contains("halton") && e.contains("lhs"),
            "{e}"
        );
    }

    /// Empty designs are refused.
    #[test]
    fn refuses_empty() {
        assert!(unit_points(Design::Lhs, 0, 2, 1).is_err());
        assert!(unit_points(Design::Random, 3, 0, 1).is_err());
    }
}
