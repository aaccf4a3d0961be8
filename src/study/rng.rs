//! The random streams of the studies: ChaCha12 keyed by the seed, one stream per use.
//!
//! ChaCha (`rand_chacha`) is a specified cipher whose output is the same on every machine and
//! in every version of the crate; the integers and floats drawn from it here are computed by
//! this file (not by `rand`'s distributions, whose values may change between versions), so a
//! study's draws depend on nothing but its seed. Each use of a seed — a random design, a Latin
//! hypercube, a Sobol' scramble, the bootstrap — reads its own ChaCha stream, so that the same
//! seed given to two of them does not give correlated numbers.

use rand_chacha::ChaCha12Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

/// The ChaCha stream of each use of a seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stream {
    /// Independent uniform points ([`super::design::random`]).
    Random = 1,
    /// Latin hypercube permutations and jitter ([`super::design::lhs`]).
    Lhs = 2,
    /// Sobol' scrambling matrices and shifts ([`super::sobol_sequence::sobol_scrambled`]).
    Scramble = 3,
    /// Bootstrap resamples of the Sobol' indices ([`super::sobol_indices::analyze`]).
    Bootstrap = 4,
}

/// The generator of `stream` for `seed`: ChaCha12 keyed by the seed's little-endian bytes.
pub(crate) fn generator(seed: u64, stream: Stream) -> ChaCha12Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    let mut rng = ChaCha12Rng::from_seed(key);
    rng.set_stream(stream as u64);
    rng
}

/// The smallest unit value a design gives, 2^-53.
pub(crate) const UNIT_MIN: f64 = 1.0 / (1u64 << 53) as f64;
/// The largest unit value a design gives, 1 − 2^-53.
pub(crate) const UNIT_MAX: f64 = 1.0 - UNIT_MIN;

/// A uniform number in [2^-53, 1 − 2^-53], inside the open interval (0, 1) (so every quantile
/// is finite): the centre of one of 2^52 equal cells, from the top 52 bits of the next `u64`.
pub(crate) fn open_unit(rng: &mut ChaCha12Rng) -> f64 {
    unit_from_bits(rng.next_u64())
}

/// `(⌊x / 2^12⌋ + ½)·2^-52`: exact in an `f64` (53 significant bits), so the largest is
/// 1 − 2^-53, not rounded up to 1 (as the top 53 bits plus a half would be).
fn unit_from_bits(x: u64) -> f64 {
    ((x >> 12) as f64 + 0.5) * (1.0 / (1u64 << 52) as f64)
}

/// A uniform integer in `0..n` (`n ≥ 1`), without bias: rejection of the incomplete last
/// block of `u64` values (Lemire's multiply-and-shift, exact).
pub(crate) fn below(rng: &mut ChaCha12Rng, n: u64) -> u64 {
    debug_assert!(n >= 1);
    let threshold = n.wrapping_neg() % n;
    loop {
        let product = u128::from(rng.next_u64()) * u128::from(n);
        if (product as u64) >= threshold {
            return (product >> 64) as u64;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Streams of one seed differ, and a generator is reproducible.
    #[test]
    fn streams_differ_and_repeat() {
        let a = generator(7, Stream::Random).next_u64();
        let b = generator(7, Stream::Lhs).next_u64();
        assert_ne!(a, b);
        assert_eq!(a, generator(7, Stream::Random).next_u64());
    }

    /// `below` is uniform: 60 000 draws in 0..6 give each face within 5 standard deviations
    /// of 10 000 (sd = √(60000·(1/6)·(5/6)) ≈ 91), and never 6.
    #[test]
    fn below_is_uniform() {
        let mut rng = generator(1, Stream::Bootstrap);
        let mut counts = [0usize; 6];
        for _ in 0..60_000 {
            counts[below(&mut rng, 6) as usize] += 1;
        }
        for c in counts {
            assert!((c as f64 - 10_000.0).abs() < 5.0 * 91.3, "{counts:?}");
        }
    }

    /// The extreme bits map to exactly 2^-53 and 1 − 2^-53; draws stay inside.
    #[test]
    fn open_unit_is_open() {
        assert_eq!(unit_from_bits(0), UNIT_MIN);
        assert_eq!(unit_from_bits(u64::MAX), UNIT_MAX);
        const { assert!(UNIT_MAX < 1.0) };
        let mut rng = generator(3, Stream::Random);
        for _ in 0..10_000 {
            let u = open_unit(&mut rng);
            assert!((UNIT_MIN..=UNIT_MAX).contains(&u));
        }
    }
}
