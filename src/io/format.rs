//! Number formatting shared by the text outputs.

use std::fmt::Write;

/// Appends `v` in the shortest decimal form that parses back to the same `f64`: plain notation
/// (`{}`) for `1e-5 ≤ |v| < 1e16` and zero, scientific (`{:e}`) otherwise so that tiny and huge
/// values stay short. Both forms round-trip exactly, so values read back from the CSV and from
/// the MCAP JSON compare equal.
pub(crate) fn push_f64(out: &mut String, v: f64) {
    let a = v.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) {
        let _ = write!(out, "{v}");
    } else {
        let _ = write!(out, "{v:e}");
    }
}

#[cfg(test)]
mod tests {
    use super::push_f64;
    use proptest::prelude::*;

    proptest! {
        /// Every finite value written parses back to the identical `f64` (bit-exact round trip).
        #[test]
        fn round_trip(bits in any::<u64>()) {
            let v = f64::from_bits(bits);
            prop_assume!(v.is_finite());
            let mut s = String::new();
            push_f64(&mut s, v);
            let back: f64 = s.parse().unwrap();
            prop_assert_eq!(back.to_bits(), v.to_bits(), "{}", s);
        }
    }

    /// Small and large magnitudes use exponent notation, ordinary ones plain notation.
    #[test]
    fn notation() {
        let f = |v: f64| {
            let mut s = String::new();
            push_f64(&mut s, v);
            s
        };
        assert_eq!(f(0.125), "0.125");
        assert_eq!(f(-3.0), "-3");
        assert_eq!(f(0.0), "0");
        assert_eq!(f(3.2e-17), "3.2e-17");
        assert_eq!(f(1e20), "1e20");
    }
}
