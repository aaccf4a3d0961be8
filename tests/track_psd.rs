//! Track PSDs: spot values, band variances and unit conversions against the standards' numbers
//! (`shared/reference/track.md`, `reference-values.json` block `b_ore_b176_track_psd`, copied
//! here) and against closed forms.

use std::f64::consts::PI;
use std::path::Path;

use railride::track::TrackModel;
use railride::track::psd::{self, Psd};

/// Relative difference.
fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Ω [rad/m] of a wavelength [m].
fn omega(lambda_m: f64) -> f64 {
    2.0 * PI / lambda_m
}

/// A track with PSD table `psd` (TOML body) and band `lmin`–`lmax` m.
fn track(psd: &str, lmin: f64, lmax: f64) -> TrackModel {
    let text = format!("[psd]\n{psd}\n[band]\nlambda_min_m = {lmin}\nlambda_max_m = {lmax}\n");
    TrackModel::parse(&text, Path::new("test.toml")).expect("valid track")
}

/// ORE B176 spot values S(Ω) equal reference-values.json (8 significant digits) and an
/// independent partial-fraction evaluation of the same formula to 1e-10.
#[test]
fn ore_b176_spot_values() {
    // reference-values.json, b_ore_b176_track_psd.levels.{low,high}.S_at_Omega (rounded to 8
    // significant digits by its generator, so ≤ 5e-8 relative from the exact value).
    let omegas = [0.01, 0.1, 1.0, 3.0];
    let low = [0.0007688243, 3.8118045e-05, 1.631258e-07, 3.1468091e-09];
    let high = [0.0020593508, 0.00010210191, 4.369441e-07, 8.4289531e-09];
    let (oc, or) = (0.8246, 0.0206);
    for (psd, a, table) in [
        (Psd::ore_b176_low(), 4.032e-7, low),
        (Psd::ore_b176_high(), 1.080e-6, high),
    ] {
        for (o, want) in omegas.iter().zip(table) {
            let got = psd.spatial(*o);
            assert!(rel(got, want) < 5e-8, "S({o}) = {got:e}, table {want:e}");
            // Partial fractions: A·Ωc²/(Ωc²−Ωr²)·(1/(Ω²+Ωr²) − 1/(Ω²+Ωc²)); only rounding differs.
            let pf = a * oc * oc / (oc * oc - or * or)
                * (1.0 / (o * o + or * or) - 1.0 / (o * o + oc * oc));
            assert!(
                rel(got, pf) < 1e-10,
                "S({o}) = {got:e}, partial fractions {pf:e}"
            );
        }
    }
}

/// ORE B176 total variance: the closed form `AπΩc/(2Ωr(Ωr+Ωc))` equals reference-values.json, and
/// the numerical band integral equals the closed-form band integral.
#[test]
fn ore_b176_variances() {
    // reference-values.json: variance_total_m2 (8 significant digits).
    for (a, want) in [(4.032e-7, 2.9995563e-05), (1.080e-6, 8.0345259e-05)] {
        let (oc, or) = (psd::ORE_OMEGA_C, psd::ORE_OMEGA_R);
        let closed = a * PI * oc / (2.0 * or * (or + oc));
        assert!(rel(closed, want) < 5e-8, "{closed:e} vs {want:e}");
        let total = psd::ore_b176_band_variance(a, oc, or, 0.0, f64::INFINITY);
        assert!(rel(total, closed) < 1e-12);
        // Numerical quadrature (Gauss–Legendre in ln Ω) against the antiderivative, 1e-10.
        let p = Psd::ore_b176(a);
        for (l1, l2) in [
            (3.0, 25.0),
            (25.0, 70.0),
            (1.0, 80.0),
            (3.0, 150.0),
            (1.0, 150.0),
        ] {
            let num = p.band_variance(omega(l2), omega(l1));
            let exact = psd::ore_b176_band_variance(a, oc, or, omega(l2), omega(l1));
            assert!(rel(num, exact) < 1e-10, "{l1}–{l2} m: {num:e} vs {exact:e}");
        }
    }
}

/// ORE B176 band rms equal track.md / reference-values.json (6 significant digits, scipy quad).
#[test]
fn ore_b176_band_rms() {
    // reference-values.json band_rms_mm: 3–25, 25–70, 1–80, 3–150 m.
    let bands = [(3.0, 25.0), (25.0, 70.0), (1.0, 80.0), (3.0, 150.0)];
    let low = [0.984273, 1.65072, 2.07396, 2.86333];
    let high = [1.6109, 2.70163, 3.39431, 4.68622];
    for (p, table) in [(Psd::ore_b176_low(), low), (Psd::ore_b176_high(), high)] {
        for ((l1, l2), want) in bands.iter().zip(table) {
            let rms_mm = p.band_variance(omega(*l2), omega(*l1)).sqrt() * 1e3;
            // Rounded to 6 significant digits: ≤ 5e-6 relative.
            assert!(
                rel(rms_mm, want) < 5e-6,
                "{l1}–{l2} m: {rms_mm} vs {want} mm"
            );
        }
    }
}

/// FRA classes 1–6: band rms over 3–25 m and 25–70 m equal track.md §2 (to its 0.01 mm), and the
/// closed-form band integral `kA·[−1/Ω − atan(Ω/Ωc)/Ωc]`.
#[test]
fn fra_band_rms() {
    // track.md §2 table, mm.
    let rms_3_25 = [8.54, 7.83, 6.41, 5.69, 3.55, 1.43];
    let rms_25_70 = [14.49, 13.29, 10.87, 9.65, 6.03, 2.42];
    let rms_full = [37.57, 34.45, 28.19, 25.03, 15.63, 6.29];
    for class in 1..=6 {
        let p = Psd::fra_class(class).unwrap();
        let a = psd::FRA_A_V_CM2[class - 1];
        let oc = psd::FRA_OMEGA_C;
        let anti = |o: f64| psd::FRA_K * a * 1e-4 * (-1.0 / o - (o / oc).atan() / oc);
        for ((l1, l2), table) in [(3.0, 25.0), (25.0, 70.0), (1.524, 304.8)]
            .iter()
            .zip([rms_3_25, rms_25_70, rms_full])
        {
            let var = p.band_variance(omega(*l2), omega(*l1));
            let exact = anti(omega(*l1)) - anti(omega(*l2));
            assert!(
                rel(var, exact) < 1e-10,
                "class {class} {l1}–{l2}: {var:e} vs {exact:e}"
            );
            let rms_mm = var.sqrt() * 1e3;
            // Table to 0.01 mm: half a unit plus a hair for the table's own rounding.
            let want = table[class - 1];
            assert!(
                (rms_mm - want).abs() < 0.0051,
                "class {class} {l1}–{l2}: {rms_mm} vs {want}"
            );
        }
    }
    assert!(Psd::fra_class(0).is_none() && Psd::fra_class(7).is_none());
}

/// TB/T 3352: spot value S(0.1 /m) = 0.4577 mm²/(1/m) = 7.285e-8 m²/(rad/m), segments joining
/// within 0.4 % at the breakpoints, and band rms as track.md §3.
#[test]
fn tbt3352_values() {
    let p = Psd::Tbt3352;
    // track.md §3: 4 significant digits.
    assert!(rel(p.spatial_per_cycle(0.1) * 1e6, 0.4577) < 1.1e-4);
    assert!(rel(p.spatial(2.0 * PI * 0.1), 7.285e-8) < 1e-4);
    for (n, _, _) in &psd::TBT3352_SEGMENTS[..3] {
        let below = p.spatial_per_cycle(n * (1.0 - 1e-12));
        let above = p.spatial_per_cycle(n * (1.0 + 1e-12));
        assert!(
            rel(above, below) < 4e-3,
            "join at {n}: {below:e} vs {above:e}"
        );
    }
    // track.md §3: 0.286 mm (3–25 m), 0.362 mm (25–70 m), 1.220 mm (2–200 m), to 0.001 mm.
    for ((l1, l2), want) in [
        ((3.0, 25.0), 0.286),
        ((25.0, 70.0), 0.362),
        ((2.0, 200.0), 1.220),
    ] {
        let rms_mm = p.band_variance(omega(l2), omega(l1)).sqrt() * 1e3;
        assert!(
            (rms_mm - want).abs() < 0.0006,
            "{l1}–{l2} m: {rms_mm} vs {want}"
        );
    }
}

/// Unit conversions: per cycle/m `S_n = 2π S(2πn)`, time `G(f) = 2π S(2πf/v)/v` and
/// `G(ω) = S(ω/v)/v` keep the variance, and match the time-domain shaping filter of ORE B176.
#[test]
fn unit_conversions_keep_variance() {
    let t = track("type = \"ore-b176\"\nlevel = \"low\"", 1.0, 150.0);
    let p = t.psd().unwrap().clone();
    let var_omega = t.band_variance_m2().unwrap();
    // Per cycle/m over n = 1/λ: same variance (trapezoid on a fine log grid, 1e-6).
    let integrate = |f: &dyn Fn(f64) -> f64, a: f64, b: f64| {
        let m = 20000;
        let (la, lb) = (a.ln(), b.ln());
        let h = (lb - la) / m as f64;
        (0..=m)
            .map(|i| {
                let x = (la + i as f64 * h).exp();
                let w = if i == 0 || i == m { 0.5 } else { 1.0 };
                w * f(x) * x * h
            })
            .sum::<f64>()
    };
    let var_n = integrate(&|n| p.spatial_per_cycle(n), 1.0 / 150.0, 1.0);
    assert!(rel(var_n, var_omega) < 1e-6, "{var_n:e} vs {var_omega:e}");
    for v in [20.0, 55.6, 83.3] {
        let var_f = integrate(&|f| t.psd_time(f, v).unwrap(), v / 150.0, v / 1.0);
        assert!(
            rel(var_f, var_omega) < 1e-6,
            "v = {v}: {var_f:e} vs {var_omega:e}"
        );
        let var_w = integrate(
            &|w| p.time_per_rad_s(w, v),
            2.0 * PI * v / 150.0,
            2.0 * PI * v,
        );
        assert!(rel(var_w, var_omega) < 1e-6, "v = {v}: {var_w:e}");
        // Shaping filter in time (track.md §4c): |H_t(iω)|² = A V³ Ωc²/((ω²+V²Ωr²)(ω²+V²Ωc²))
        // per rad/s, G(f) = 2π·|H_t|².
        let (a, oc, or) = (psd::ORE_A_V_LOW, psd::ORE_OMEGA_C, psd::ORE_OMEGA_R);
        for f in [0.6, 1.0, 10.0, 50.0] {
            let w: f64 = 2.0 * PI * f;
            let h2 =
                a * v.powi(3) * oc * oc / ((w * w + v * v * or * or) * (w * w + v * v * oc * oc));
            assert!(rel(p.time_per_hz(f, v), 2.0 * PI * h2) < 1e-12);
            assert!(rel(p.time_per_rad_s(w, v), h2) < 1e-12);
        }
    }
    // 300 km/h: λ = 1 m ↔ 83.3 Hz, 150 m ↔ 0.556 Hz (track.md): band-limited outside.
    let v = 300.0 / 3.6;
    assert!(t.psd_time(v / 1.0 * 0.999, v).unwrap() > 0.0);
    assert_eq!(t.psd_time(v / 1.0 * 1.001, v), Some(0.0));
    assert!(t.psd_time(v / 150.0 * 1.001, v).unwrap() > 0.0);
    assert_eq!(t.psd_time(v / 150.0 * 0.999, v), Some(0.0));
}

/// Band limiting: psd_spatial is S inside [2π/λmax, 2π/λmin] and 0 outside.
#[test]
fn psd_spatial_is_band_limited() {
    let t = track("type = \"fra\"\nclass = 4", 1.524, 150.0);
    let p = Psd::fra_class(4).unwrap();
    for o in [omega(150.0), 0.1, 1.0, omega(1.524)] {
        assert_eq!(t.psd_spatial(o), Some(p.spatial(o)));
    }
    for o in [omega(150.0) * 0.99, omega(1.524) * 1.01, -1.0, 0.0] {
        assert_eq!(t.psd_spatial(o), Some(0.0));
    }
}

/// Tabulated PSD: log–log interpolation reproduces a power law exactly between points, in both
/// unit systems (cycle/m values convert by S_Ω = S_n/2π at Ω = 2πn).
#[test]
fn tabulated_log_log() {
    // S = 1e-8·Ω⁻³ sampled at 3 points: log–log interpolation is exact for a power law.
    let oms = [0.04, 0.4, 7.0];
    let vals: Vec<f64> = oms.iter().map(|o: &f64| 1e-8 * o.powi(-3)).collect();
    let t = track(
        &format!("type = \"tabulated\"\nomega_rad_per_m = {oms:?}\ns_m2_per_rad_per_m = {vals:?}"),
        1.0,
        150.0,
    );
    for o in [0.05, 0.3, 1.7, 6.0] {
        assert!(rel(t.psd_spatial(o).unwrap(), 1e-8 * o.powi(-3)) < 1e-12);
    }
    let ns: Vec<f64> = oms.iter().map(|o| o / (2.0 * PI)).collect();
    let vn: Vec<f64> = vals.iter().map(|v| v * 2.0 * PI).collect();
    let t2 = track(
        &format!("type = \"tabulated\"\nn_cycle_per_m = {ns:?}\ns_m2_per_cycle_per_m = {vn:?}"),
        1.0,
        150.0,
    );
    for o in [0.05, 0.3, 1.7, 6.0] {
        assert!(rel(t2.psd_spatial(o).unwrap(), 1e-8 * o.powi(-3)) < 1e-12);
    }
    // Closed form ∫ 1e-8 Ω⁻³ dΩ over the band.
    let (a, b) = (omega(150.0), omega(1.0));
    let exact = 1e-8 * 0.5 * (a.powi(-2) - b.powi(-2));
    assert!(rel(t.band_variance_m2().unwrap(), exact) < 1e-10);
}
