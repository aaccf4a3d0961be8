//! Saltelli's sampling scheme for first-order and total Sobol' indices.
//!
//! SALib is the reference for the conventions (`SALib.sample.sobol.sample` with
//! `calc_second_order=False`, formerly `saltelli.sample`): from a base design of `2·d`
//! dimensions, `A` is its first `d` columns and `B` its last `d`, and `AB_i` is `A` with column
//! `i` taken from `B`. For every base row, in this order, the rows `A`, `AB_1`, …, `AB_d`, `B`
//! — `N·(d + 2)` rows in all ([`RowKind`] names each). Saltelli, *Making best use of model
//! evaluations to compute sensitivity indices*, Comput. Phys. Commun. 145 (2002) 280–297;
//! Saltelli et al., *Variance based sensitivity analysis of model output*, Comput. Phys. Commun.
//! 181 (2010) 259–270.
//!
//! The base is any [`Design`]: scrambled Sobol' (SALib's default, at most 32 parameters since the
//! base takes `2·d` of the 64 dimensions; use a power of two for `N`, as SALib warns, to keep the
//! net balanced), a Latin hypercube or independent random points. The estimators
//! ([`analyze`]) are those of SALib's `sobol.analyze`.

use super::design::{Design, unit_points};
use super::points::Points;
use crate::{Invalid, Result};

pub use super::sobol_indices::{DEFAULT_RESAMPLES, SobolIndices, analyze};

/// What a row of a Saltelli sample is, within its base row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowKind {
    /// Matrix `A`: the first half of the base row.
    A,
    /// `AB_i`: `A` with parameter `i` (0-based) from `B`.
    AB(usize),
    /// Matrix `B`: the second half of the base row.
    B,
}

/// Rows of a Saltelli sample of `n` base rows and `d` parameters: `n·(d + 2)`.
pub fn rows(n: usize, d: usize) -> usize {
    n * (d + 2)
}

/// The base row and the kind of row `index` of a Saltelli sample of `d` parameters.
pub fn row_kind(index: usize, d: usize) -> (usize, RowKind) {
    let k = index % (d + 2);
    let kind = match k {
        0 => RowKind::A,
        k if k == d + 1 => RowKind::B,
        k => RowKind::AB(k - 1),
    };
    (index / (d + 2), kind)
}

/// The Saltelli sample of `n` base rows for `d` parameters in the unit hypercube, on a base of
/// `design` drawn from `seed`: `n·(d + 2)` rows of `d` coordinates in (0, 1), in SALib's order.
/// Map each coordinate through its parameter's quantile, evaluate the model on every row, and
/// give the outputs in the same order to [`analyze`]. Invalid when `n < 2`, `d = 0`, or (Sobol'
/// base) `2·d` above 64 dimensions or `n` above 2^31.
pub fn sample(design: Design, n: usize, d: usize, seed: u64) -> Result<Points> {
    if n < 2 {
        return Err(Invalid::option(
            "samples",
            n,
            "a Saltelli design needs at least 2 base rows (a variance)",
        )
        .into());
    }
    if d == 0 {
        return Err(Invalid::option("parameters", d, "must be at least 1").into());
    }
    if design == Design::Sobol && 2 * d > super::design::MAX_DIMENSIONS {
        return Err(Invalid::option(
            "parameters",
            d,
            format!(
                "a Saltelli design on a Sobol' base takes at most {} parameters (2·d of the \
                 {} Sobol' dimensions)",
                super::design::MAX_DIMENSIONS / 2,
                super::design::MAX_DIMENSIONS
            ),
        )
        .into());
    }
    let base = unit_points(design, n, 2 * d, seed)?;
    let mut values = Vec::with_capacity(rows(n, d) * d);
    for row in base.iter() {
        let (a, b) = row.split_at(d);
        values.extend_from_slice(a);
        for i in 0..d {
            values.extend((0..d).map(|j| if j == i { b[j] } else { a[j] }));
        }
        values.extend_from_slice(b);
    }
    Ok(Points::from_values(d, values))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The layout is SALib's: per base row A, AB_1 … AB_d, B, and AB_i differs from A in
    /// column i only, where it equals B.
    #[test]
    fn layout_is_salib_order() {
        let d = 3;
        let base = unit_points(Design::Lhs, 4, 2 * d, 9).unwrap();
        let s = sample(Design::Lhs, 4, d, 9).unwrap();
        assert_eq!(s.len(), rows(4, d));
        for (r, brow) in base.iter().enumerate() {
            let (a, b) = brow.split_at(d);
            for k in 0..d + 2 {
                let index = r * (d + 2) + k;
                let row = s.row(index);
                let expected: Vec<f64> = match row_kind(index, d) {
                    (rr, RowKind::A) if rr == r => a.to_vec(),
                    (rr, RowKind::B) if rr == r => b.to_vec(),
                    (rr, RowKind::AB(i)) if rr == r => {
                        (0..d).map(|j| if j == i { b[j] } else { a[j] }).collect()
                    }
                    other => panic!("row {index}: {other:?}"),
                };
                assert_eq!(row, &expected[..]);
            }
        }
    }

    /// Limits: a Sobol' base of 33 parameters (66 dimensions) is refused; 32 is accepted.
    #[test]
    fn sobol_base_limit() {
        let e = sample(Design::Sobol, 4, 33, 1).unwrap_err().to_string();
        assert!(e.contains("parameters") && e.contains("32"), "{e}");
        assert!(sample(Design::Sobol, 4, 32, 1).is_ok());
        assert!(sample(Design::Random, 1, 2, 1).is_err());
    }
}
