//! Sobol' points from the Joe–Kuo direction numbers, in Gray-code order, plain or scrambled.
//!
//! **Construction** (Bratley & Fox, ACM TOMS 14 (1988) 88–100; Joe & Kuo 2008). In dimension
//! `j` the direction numbers are `v_k = m_k · 2^(31−k)` for the initial `m_1 … m_s` of
//! [`super::sobol_directions`], and for `k > s` the recurrence of the primitive polynomial,
//! `v_k = v_{k−s} ⊕ (v_{k−s} >> s) ⊕ a_1 v_{k−1} ⊕ … ⊕ a_{s−1} v_{k−s+1}`. Point 0 is the origin;
//! point `i` is point `i − 1` XOR `v_c`, `c` the position of the lowest zero bit of `i − 1`
//! (Antonov & Saleev's Gray-code order). Integers are 31 bits, as SALib's `sobol_sequence`
//! (scipy uses 30 by default, Joe and Kuo's `sobol.cc` 32): the points below 2^31 are the same
//! in all three, exactly.
//!
//! **Which point comes first.** [`sobol`] returns the sequence from point 0, the origin, as
//! scipy's `qmc.Sobol(scramble=False)` and SALib's `sobol_sequence.sample` do (and as Joe and
//! Kuo print it): the first `2^m` points are then a balanced (t, m, s)-net, which dropping the
//! origin would break (Owen 2020, *On dropping the first Sobol' point*). The origin maps to the
//! −∞ quantile of an unbounded distribution, so studies use [`sobol_scrambled`], whose points
//! are never on a cell boundary — as SALib's `sobol.sample` does by default (`scramble=True`,
//! `skip_values=0`), which replaced the older `saltelli.sample` that skipped the first `2^k`
//! points instead.
//!
//! **Scrambling** (Matoušek 1998; Owen 2003): a random linear matrix scramble and digital shift
//! (LMS + shift, as scipy's `qmc.Sobol(scramble=True)`), per dimension: a lower-triangular
//! binary matrix `L` with unit diagonal applied to the digits of every direction number (digit 1
//! the most significant), and a random 31-bit shift `e` XORed into every point. Each output digit
//! depends on the input digits up to its own, so every elementary interval keeps its count: the
//! points stay a (t, m, s)-net, and each point is uniform on (0, 1). Scrambled values are the
//! centres of their 2^-31 cells, `(k + ½)/2^31`, strictly inside (0, 1).

use super::points::Points;
use super::rng::{Stream, generator};
use super::sobol_directions::DIRECTIONS;
use crate::{Invalid, Result};
use rand_chacha::rand_core::Rng;

/// Most dimensions of a Sobol' design (the direction numbers embedded).
pub const MAX_DIMENSIONS: usize = 64;
/// Bits of the Sobol' integers.
pub const BITS: usize = 31;
/// Most points of a Sobol' design: 2^31 (the period of 31-bit integers).
pub const MAX_POINTS: usize = 1 << BITS;

/// 2^-31, the step of the Sobol' integers.
const SCALE: f64 = 1.0 / (1u64 << BITS) as f64;

/// The direction numbers `v_1 … v_31` of dimension `dim` (0-based).
fn directions(dim: usize) -> [u32; BITS] {
    let mut v = [0u32; BITS];
    if dim == 0 {
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = 1 << (BITS - 1 - k);
        }
        return v;
    }
    let (_, s, a, m) = DIRECTIONS[dim - 1];
    let s = s as usize;
    for k in 0..BITS {
        v[k] = if k < s {
            m[k] << (BITS - 1 - k)
        } else {
            let mut x = v[k - s] ^ (v[k - s] >> s);
            for l in 1..s {
                if (a >> (s - 1 - l)) & 1 == 1 {
                    x ^= v[k - l];
                }
            }
            x
        };
    }
    v
}

/// The limits of a Sobol' design: `1 ≤ d ≤ 64`, `n ≤ 2^31`.
fn check(n: usize, d: usize) -> Result<()> {
    if d == 0 || d > MAX_DIMENSIONS {
        return Err(Invalid::option(
            "dimensions",
            d,
            format!(
                "a Sobol' design has 1 to {MAX_DIMENSIONS} dimensions (the Joe–Kuo direction \
                 numbers embedded); a Saltelli design of d parameters takes 2·d"
            ),
        )
        .into());
    }
    if n > MAX_POINTS {
        return Err(Invalid::option(
            "samples",
            n,
            format!("a Sobol' design has at most 2^{BITS} = {MAX_POINTS} points"),
        )
        .into());
    }
    Ok(())
}

/// The first `n` points of the `d`-dimensional Sobol' sequence from point 0 (the origin),
/// unscrambled, each coordinate `k/2^31` — the values scipy, SALib and Joe and Kuo's `sobol.cc`
/// print. Invalid when `d` is 0 or above [`MAX_DIMENSIONS`] or `n` above [`MAX_POINTS`].
pub fn sobol(n: usize, d: usize) -> Result<Points> {
    check(n, d)?;
    let v: Vec<[u32; BITS]> = (0..d).map(directions).collect();
    Ok(walk(n, &v, &vec![0; d], 0.0))
}

/// The first `n` points of the `d`-dimensional Sobol' sequence scrambled by a linear matrix
/// scramble and digital shift drawn from `seed` (see the module docs), each coordinate the centre
/// `(k + ½)/2^31` of its cell. The same limits as [`sobol`].
pub fn sobol_scrambled(n: usize, d: usize, seed: u64) -> Result<Points> {
    check(n, d)?;
    let mut rng = generator(seed, Stream::Scramble);
    let mut v: Vec<[u32; BITS]> = (0..d).map(directions).collect();
    let mut shift = vec![0u32; d];
    for (vj, ej) in v.iter_mut().zip(shift.iter_mut()) {
        let rows = lower_triangular(&mut rng);
        for vk in vj.iter_mut() {
            *vk = apply(&rows, *vk);
        }
        *ej = rng.next_u32() >> (32 - BITS);
    }
    Ok(walk(n, &v, &shift, 0.5))
}

/// A random lower-triangular binary matrix with unit diagonal, in digit order: row `r` (digit
/// `r + 1`, bit `30 − r`) has its own bit and random bits at the more significant positions.
fn lower_triangular(rng: &mut impl Rng) -> [u32; BITS] {
    let mut rows = [0u32; BITS];
    for (r, row) in rows.iter_mut().enumerate() {
        let p = BITS - 1 - r;
        let above = ((1u32 << BITS) - 1) & !((1u32 << (p + 1)) - 1);
        *row = (1 << p) | (rng.next_u32() & above);
    }
    rows
}

/// `L·x` over GF(2), digit by digit.
fn apply(rows: &[u32; BITS], x: u32) -> u32 {
    rows.iter().enumerate().fold(0, |y, (r, row)| {
        y | (((row & x).count_ones() & 1) << (BITS - 1 - r))
    })
}

/// `n` points in Gray-code order from `start`, each integer `k` written `(k + offset)·2^-31`.
fn walk(n: usize, v: &[[u32; BITS]], start: &[u32], offset: f64) -> Points {
    let d = v.len();
    let mut x = start.to_vec();
    let mut values = Vec::with_capacity(n * d);
    for i in 0..n {
        if i > 0 {
            let c = (i - 1).trailing_ones() as usize;
            for (xj, vj) in x.iter_mut().zip(v) {
                *xj ^= vj[c];
            }
        }
        values.extend(x.iter().map(|&k| (f64::from(k) + offset) * SCALE));
    }
    Points::from_values(d, values)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table is well formed: dimensions in order, `m_k` odd and below `2^k`, `s` the
    /// number of `m`, `a` of `s − 1` bits.
    #[test]
    fn table_is_well_formed() {
        for (i, &(d, s, a, m)) in DIRECTIONS.iter().enumerate() {
            assert_eq!(d, i + 2);
            assert_eq!(m.len(), s as usize);
            assert!(a < 1 << (s - 1), "dimension {d}");
            for (k, &mk) in m.iter().enumerate() {
                assert!(
                    mk % 2 == 1 && mk < 1 << (k + 1),
                    "dimension {d}, m_{}",
                    k + 1
                );
            }
        }
    }

    /// A scramble keeps the digits' count: `L` is invertible, so distinct inputs stay distinct
    /// (checked on the 2^12 integers with the top 12 bits set), and `L·0 = 0`.
    #[test]
    fn scramble_is_a_bijection_on_digits() {
        let mut rng = generator(5, Stream::Scramble);
        let rows = lower_triangular(&mut rng);
        assert_eq!(apply(&rows, 0), 0);
        let mut seen: Vec<u32> = (0u32..1 << 12).map(|k| apply(&rows, k << 19)).collect();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), 1 << 12);
    }

    /// Above the limits: a clear refusal naming the field.
    #[test]
    fn refuses_beyond_limits() {
        let e = sobol(4, 65).unwrap_err().to_string();
        assert!(e.contains("dimensions") && e.contains("65"), "{e}");
        let e = sobol(MAX_POINTS + 1, 2).unwrap_err().to_string();
        assert!(e.contains("samples") && e.contains("2147483649"), "{e}");
        assert!(sobol(4, 0).is_err());
    }
}
