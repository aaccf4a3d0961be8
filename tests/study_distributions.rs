//! Parameter distributions (`railride::study::Distribution`): quantiles against tabulated
//! values and against closed-form CDFs, means and standard deviations against numerical
//! integration, and the text form — its errors name the field, the value and the rule, and no
//! text makes it panic.

use proptest::prelude::*;
use railride::study::{Distribution, inverse_normal};

/// The standard normal density.
fn phi(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

/// `Φ(z)` for `z ≤ 0` by Simpson's rule on `∫_0^L φ(z − t) dt`, `L` = 12 (the integrand below
/// e^-72 of its peak beyond), 240 000 intervals (h = 5e-5: the rule's relative error, about
/// h⁴·|z|⁴/180 for the e^{−|z|t} decay of the tail, stays below 1e-14 for |z| ≤ 10).
fn lower_tail(z: f64) -> f64 {
    assert!(z <= 0.0);
    let (n, l) = (240_000, 12.0);
    let h = l / n as f64;
    let mut s = phi(z) + phi(z - l);
    for i in 1..n {
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * phi(z - i as f64 * h);
    }
    s * h / 3.0
}

/// Tabulated quantiles (scipy's `norm.ppf`, which agree with Wichura's table to all printed
/// digits), to 1e-9 absolute as asked of the algorithm; AS 241 does better, the tolerance is
/// the one promised.
#[test]
fn normal_quantiles_match_tables() {
    let table = [
        (0.5, 0.0),
        (0.75, 0.674_489_750_196_081_7),
        (0.9, 1.281_551_565_544_600_4),
        (0.95, 1.644_853_626_951_472_2),
        (0.975, 1.959_963_984_540_054),
        (0.99, 2.326_347_874_040_840_8),
        (0.999, 3.090_232_306_167_813),
        (1e-10, -6.361_340_902_404_056),
        (1e-20, -9.262_340_089_798_408),
    ];
    for (p, z) in table {
        assert!((inverse_normal(p) - z).abs() < 1e-9, "p = {p}");
        assert!(
            (inverse_normal(1.0 - p) + z).abs() < 1e-9 || p < 1e-9,
            "1 - {p}"
        );
    }
}

/// `Φ(Φ⁻¹(p)) = p` with `Φ` integrated independently (`lower_tail`), relative error below 1e-11
/// in p (the integration's own accuracy is ~1e-14; AS 241's ~1e-16) across all three ranges
/// of the algorithm: the centre, the intermediate tail (r ≤ 5) and the far tail (p < e^-25).
#[test]
fn normal_quantile_inverts_the_cdf() {
    for p in [
        1e-30, 1e-15, 1e-11, 1e-6, 1e-3, 0.02, 0.074_99, 0.075_01, 0.2, 0.4, 0.5,
    ] {
        let z = inverse_normal(p);
        let back = lower_tail(z);
        assert!(
            ((back - p) / p).abs() < 1e-11,
            "p = {p}: z = {z}, Φ(z) = {back}"
        );
    }
}

/// The other distributions' quantiles against their closed-form CDFs: `F(Q(u)) = u` to 1e-13
/// (rounding of a few operations on O(1) numbers), and the lognormal through `ln`.
#[test]
fn quantiles_invert_closed_form_cdfs() {
    let (a, c, b) = (2.0, 3.0, 7.0);
    let tri = Distribution::Triangular { a, c, b };
    let tri_cdf = |x: f64| {
        if x <= c {
            (x - a).powi(2) / ((b - a) * (c - a))
        } else {
            1.0 - (b - x).powi(2) / ((b - a) * (b - c))
        }
    };
    let uni = Distribution::Uniform { a: -1.0, b: 3.0 };
    let logn = Distribution::Lognormal {
        mu: 1.5,
        sigma: 0.4,
    };
    for k in 1..100 {
        let u = k as f64 / 100.0;
        assert!(
            (tri_cdf(tri.quantile(u)) - u).abs() < 1e-13,
            "triangular {u}"
        );
        assert!(
            ((uni.quantile(u) + 1.0) / 4.0 - u).abs() < 1e-15,
            "uniform {u}"
        );
        let z = (logn.quantile(u).ln() - 1.5) / 0.4;
        assert!((z - inverse_normal(u)).abs() < 1e-12, "lognormal {u}");
    }
    // Degenerate modes at either end: a right-angled triangle.
    let left = Distribution::Triangular {
        a: 0.0,
        c: 0.0,
        b: 1.0,
    };
    assert!((left.quantile(0.75) - 0.5).abs() < 1e-15);
    let right = Distribution::Triangular {
        a: 0.0,
        c: 1.0,
        b: 1.0,
    };
    assert!((right.quantile(0.25) - 0.5).abs() < 1e-15);
    assert_eq!(logn.percentile(50.0), 1.5f64.exp());
}

/// `mean()` and `std()` against `∫ Q(u) du` and `∫ Q(u)² du` by the midpoint rule on 2^20
/// points: relative agreement 1e-4 (the rule misses the tails beyond u < 2^-21, where an
/// unbounded quantile still carries ~1e-5 of the second moment).
#[test]
fn means_and_spreads_match_integrals() {
    let cases = [
        Distribution::Normal {
            mu: 3.0,
            sigma: 0.5,
        },
        Distribution::Lognormal {
            mu: 0.2,
            sigma: 0.3,
        },
        Distribution::Uniform { a: 1.0, b: 4.0 },
        Distribution::Triangular {
            a: -1.0,
            c: 0.5,
            b: 4.0,
        },
    ];
    let n = 1 << 20;
    for d in cases {
        let (mut m1, mut m2) = (0.0, 0.0);
        for i in 0..n {
            let q = d.quantile((i as f64 + 0.5) / n as f64);
            m1 += q;
            m2 += q * q;
        }
        let (m1, m2) = (m1 / n as f64, m2 / n as f64);
        let std = (m2 - m1 * m1).sqrt();
        assert!(
            (m1 - d.mean()).abs() < 1e-4 * d.mean().abs(),
            "{d}: mean {m1}"
        );
        assert!((std - d.std()).abs() < 1e-4 * d.std(), "{d}: std {std}");
    }
}

/// The written forms parse to what they say, with spaces allowed, and `Display` writes them
/// back.
#[test]
fn parses_the_written_forms() {
    let cases = [
        (
            "normal(1.5,0.2)",
            Distribution::Normal {
                mu: 1.5,
                sigma: 0.2,
            },
        ),
        (
            " uniform( -1 , 2e3 ) ",
            Distribution::Uniform { a: -1.0, b: 2000.0 },
        ),
        (
            "lognormal(0,0.35)",
            Distribution::Lognormal {
                mu: 0.0,
                sigma: 0.35,
            },
        ),
        (
            "triangular(1,1,3)",
            Distribution::Triangular {
                a: 1.0,
                c: 1.0,
                b: 3.0,
            },
        ),
    ];
    for (text, want) in cases {
        let got = Distribution::parse(text, "sample").unwrap();
        assert_eq!(got, want, "{text}");
        assert_eq!(
            Distribution::parse(&got.to_string(), "sample").unwrap(),
            got
        );
    }
}

/// Each broken rule gives invalid input (exit status 2) naming the field, the text and the rule.
#[test]
fn errors_name_field_value_and_rule() {
    let cases = [
        (
            "normal(1)",
            "`normal` takes 2 parameters (mu, sigma), 1 given",
        ),
        ("normal(1,0)", "sigma = 0 must be > 0"),
        ("lognormal(1,-2)", "sigma = -2 must be > 0"),
        ("uniform(2,1)", "must have a < b: a = 2, b = 1"),
        ("uniform(1,1)", "must have a < b"),
        (
            "triangular(0,5,3)",
            "must have a <= c <= b and a < b: a = 0, c = 5, b = 3",
        ),
        ("normal(x,1)", "mu = `x` must be a finite number"),
        ("normal(inf,1)", "mu = `inf` must be a finite number"),
        ("normal(1,NaN)", "sigma = `NaN` must be a finite number"),
        ("gamma(1,2)", "unknown distribution `gamma`"),
        ("normal 1 2", "must be `normal(mu,sigma)`"),
        ("lognormal(800,1)", "its values must be finite numbers"),
        ("uniform(-1e308,1e308)", "its values must be finite numbers"),
    ];
    for (text, rule) in cases {
        let e = Distribution::parse(text, "sample[carbody.mass_kg]").unwrap_err();
        assert!(e.is_invalid_input(), "{text}");
        let msg = e.to_string();
        assert!(msg.contains("`sample[carbody.mass_kg]`"), "{msg}");
        assert!(msg.contains(text.trim()), "{msg}");
        assert!(msg.contains(rule), "{text}: {msg}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    /// No text makes the parser panic: arbitrary strings, and strings shaped like a call with
    /// arbitrary insides.
    #[test]
    fn parse_never_panics(text in ".*", name in "[a-z]{0,12}", inner in "[-+0-9.,eE ()a-z]{0,24}") {
        let _ = Distribution::parse(&text, "sample");
        let _ = Distribution::parse(&format!("{name}({inner})"), "sample");
        let _ = Distribution::parse(&format!("{name}({inner}"), "sample");
    }

    /// Every valid distribution written by `Display` parses back to itself, and its quantiles
    /// at the designs' extreme unit values are finite.
    #[test]
    fn display_round_trips(x in -1e6f64..1e6, w in 1e-6f64..1e3, f in 0.0f64..=1.0, kind in 0usize..4) {
        let d = match kind {
            0 => Distribution::Normal { mu: x, sigma: w },
            1 => Distribution::Lognormal { mu: x / 1e5, sigma: w / 1e3 },
            2 => Distribution::Uniform { a: x, b: x + w },
            _ => Distribution::Triangular { a: x, c: x + f * w, b: x + w },
        };
        let back = Distribution::parse(&d.to_string(), "sample");
        prop_assert_eq!(back.ok(), Some(d));
        prop_assert!(d.quantile(1e-16).is_finite() && d.quantile(1.0 - 1e-16).is_finite());
    }
}
