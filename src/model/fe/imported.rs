//! The imported carbody: rigid modes, elastic-mode selection, the normalisation check, bars
//! coupled in modal space with residual flexibility, and the rows `w(x)`, `θ(x)`.
//!
//! **Rigid modes.** A free–free FE model has six rigid modes in an arbitrary basis. On a line in
//! the vertical plane of symmetry their `u_z` is `a_k + b_k·x`; the mobility of the line,
//! `Σ_k (a_k + b_k x)²`, equals `1/m + (x − x_G)²/I` for a rigid body of mass `m` and pitch
//! inertia `I` about `x_G` — so `m`, `x_G` and `I` follow from the file, and are replaced by the
//! two exact rigid modes `1/√m` and `(x − x_G)/√I` (the same subspace on the line, so the same
//! response). **Normalisation check**: `m` from the rigid modes must equal the FE model's mass
//! `mass_kg` within 2 % — a file not normalised to unit modal mass fails it.
//!
//! **Bars.** The bars' strain energy `½·k_θ·(θ(x2) − θ(x1))²`, `k_θ = count·k_eff·e²`, couples
//! the kept modes through `g_i = θ_i(x2) − θ_i(x1)`. Truncation makes this coupling too stiff:
//! the modes left out would have deformed under the bars' moment pair. Their static
//! (residual) flexibility `d_r = Σ_{dropped} g_i²/ω_i²` (rad per N·m; the static correction of
//! the truncated modal model for this load, Craig & Kurdila, *Fundamentals of Structural
//! Dynamics*, §14.4) is put in series: `1/k_θ' = 1/k_θ + d_r`. The dropped modes are the file's
//! elastic modes not kept (a file with many modes gives the static correction to its last mode).
//! The bar system's mass lumps at the anchor sections. The coupled modal problem
//! `(diag(ω²) + k_θ' g gᵀ) q = λ (I + Σ m_a r_a r_aᵀ) q` is solved once; its modes are the
//! carbody's coordinates.

use nalgebra::{DMatrix, DVector};

use super::bar_beam::BarBeamCoupling;
use super::classify::{LINE_SAMPLES, MASS_CHECK_TOLERANCE, beam_like, line_share};
use super::{LineModes, LineSpline};
use crate::error::{Error, Invalid};
use crate::model::params::{BarParams, ModalDamping};
use crate::model::structure::{CarbodyModeKind, classify_shape, modal_damping};
use crate::numeric::eigen::generalized_symmetric;

/// Options of the import (from `[carbody.fe_modes]`).
#[derive(Debug, Clone, PartialEq)]
pub struct ImportOptions {
    /// Carbody length, m.
    pub length_m: f64,
    /// Total mass of the FE model, kg (checks the normalisation).
    pub mass_kg: f64,
    /// Number of elastic modes kept (`None`: all below the cut-off).
    pub modes: Option<usize>,
    /// Highest elastic mode kept, Hz.
    pub mode_cutoff_hz: f64,
    /// Modes below this frequency are rigid, Hz.
    pub rigid_below_hz: f64,
    /// Correct the bars' coupling for the flexibility of the modes not kept.
    pub residual_flexibility: bool,
    /// Modal damping of the elastic modes.
    pub damping: ModalDamping,
    /// The static response to the bars' moment pair, for the exact static correction.
    pub static_response: Option<StaticResponse>,
}

/// The FE model's static deflection `w` (m) along the line under a self-equilibrated pair of
/// moments `±moment_n_m` about `y` at the anchor sections (either sense): an attachment mode. `Δθ_s = θ_s(x2) − θ_s(x1)` per unit moment is the carbody's full static
/// rotational flexibility between the anchors.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticResponse {
    /// The file, as named in errors.
    pub source: String,
    /// Stations, m.
    pub x_m: Vec<f64>,
    /// Static deflection at the stations, m.
    pub w_m: Vec<f64>,
    /// Moment at each section, N·m.
    pub moment_n_m: f64,
}

/// A mode moves the line when its rms `w` times `√m` exceeds this (a torsional or lateral mode
/// of a symmetric carbody has `w ≈ 0` on the centre line and does not couple).
pub const LINE_PARTICIPATION_MIN: f64 = 1e-3;

/// The imported carbody's retained modes (with bars coupled, when given).
#[derive(Debug, Clone)]
pub struct ImportedModes {
    /// `w` of each retained mode along the line (stations × modes), 1/√kg; rows are `w(x)`,
    /// slopes `θ(x)`.
    pub spline: LineSpline,
    /// Natural frequencies, Hz (0 for the rigid modes).
    pub frequencies_hz: Vec<f64>,
    /// What each mode is.
    pub kinds: Vec<CarbodyModeKind>,
    /// Modal damping ratios (0 for the rigid modes).
    pub damping_ratios: Vec<f64>,
    /// Hysteretic stiffness in modal coordinates.
    pub hysteretic: DMatrix<f64>,
    /// Total mass (FE model and bar system), kg.
    pub mass_kg: f64,
    /// Mass from the file's rigid modes (the normalisation check), kg.
    pub file_mass_kg: f64,
    /// Centre of mass, m.
    pub cg_m: f64,
    /// Pitch inertia about the centre of mass, kg·m².
    pub pitch_inertia_kg_m2: f64,
    /// Elastic modes of the file kept before coupling.
    pub elastic_kept: usize,
    /// Elastic modes of the file that move the line but were not kept (their static flexibility
    /// is the residual).
    pub elastic_residual: usize,
    /// Elastic modes of the file that do not move the line (dropped).
    pub uncoupled: usize,
    /// Residual rotational flexibility between the anchors `d_r`, rad/(N·m) (0 without bars).
    pub residual_flexibility_rad_n_m: f64,
    /// Length, m.
    pub length_m: f64,
}

impl ImportedModes {
    /// Coefficients of the carbody displacement `w(x)` (m) on the modal coordinates.
    pub fn displacement_row(&self, x: f64) -> DVector<f64> {
        DVector::from_vec(self.spline.value(x))
    }

    /// Coefficients of the section rotation `θ(x)` (rad) on the modal coordinates.
    pub fn rotation_row(&self, x: f64) -> DVector<f64> {
        DVector::from_vec(self.spline.slope(x))
    }
}

/// Builds the imported carbody from the line modes, with the bars if any.
pub fn build(
    line: &LineModes,
    o: &ImportOptions,
    bars: Option<&BarParams>,
    field: &str,
) -> Result<ImportedModes, Error> {
    let bad = |value: String, rule: String| -> Error {
        Invalid::new(line.source.as_str(), field, value, rule).into()
    };
    let spline = LineSpline::new(line.x_m.clone(), line.w.clone());
    let nm = line.frequencies_hz.len();
    let rigid: Vec<usize> = (0..nm)
        .filter(|&i| line.frequencies_hz[i] < o.rigid_below_hz)
        .collect();
    // Rigid-body properties from the rigid modes' line motion (least-squares line per mode).
    let xs = &line.x_m;
    let n = xs.len() as f64;
    let xm = xs.iter().sum::<f64>() / n;
    let sxx: f64 = xs.iter().map(|x| (x - xm).powi(2)).sum();
    let (mut a2, mut ab, mut b2, mut misfit, mut scale) = (0.0, 0.0, 0.0, 0.0_f64, 0.0_f64);
    for &i in &rigid {
        let col = line.w.column(i);
        let mean = col.iter().sum::<f64>() / n;
        let b = xs
            .iter()
            .zip(col.iter())
            .map(|(x, w)| (x - xm) * w)
            .sum::<f64>()
            / sxx;
        let a = mean - b * xm;
        for (x, w) in xs.iter().zip(col.iter()) {
            misfit = misfit.max((w - a - b * x).abs());
            scale = scale.max(w.abs());
        }
        a2 += a * a;
        ab += a * b;
        b2 += b * b;
    }
    if rigid.len() < 2 || b2 <= 0.0 {
        return Err(bad(
            format!("{} rigid modes below {} Hz", rigid.len(), o.rigid_below_hz),
            "the file must hold the free–free model's rigid modes (bounce and pitch move the line)"
                .into(),
        ));
    }
    if misfit > 1e-3 * scale {
        return Err(bad(
            format!("misfit {:.2e} of {:.2e}", misfit, scale),
            format!(
                "the modes below rigid_below_hz = {} Hz are not rigid (their u_z is not linear along the line)",
                o.rigid_below_hz
            ),
        ));
    }
    // Σ(a + b x)² = A + B x + C x²: x_G = −B/2C, 1/m = A − B²/4C, 1/I = C.
    let x_g = -ab / b2;
    let inv_m = a2 - ab * ab / b2;
    let file_mass = 1.0 / inv_m;
    let inertia = 1.0 / b2;
    if inv_m <= 0.0
        || inv_m.is_nan()
        || ((file_mass - o.mass_kg) / o.mass_kg).abs() > MASS_CHECK_TOLERANCE
    {
        return Err(bad(
            format!(
                "rigid modes imply {file_mass:.6e} kg, mass_kg = {} kg",
                o.mass_kg
            ),
            format!(
                "the modes are not normalised to unit modal mass (φᵀMφ = 1, in the file's units with mass_unit_kg): the rigid modes' mass must equal mass_kg within {} %",
                100.0 * MASS_CHECK_TOLERANCE
            ),
        ));
    }
    // Elastic modes that move the line, by frequency.
    let mut elastic: Vec<usize> = (0..nm)
        .filter(|&i| line.frequencies_hz[i] >= o.rigid_below_hz)
        .collect();
    elastic.sort_by(|&a, &b| line.frequencies_hz[a].total_cmp(&line.frequencies_hz[b]));
    let moves = |i: usize| {
        let c = line.w.column(i);
        (c.norm_squared() / n).sqrt() * o.mass_kg.sqrt() > LINE_PARTICIPATION_MIN
    };
    let coupled: Vec<usize> = elastic.iter().copied().filter(|&i| moves(i)).collect();
    let uncoupled = elastic.len() - coupled.len();
    let limit = o.modes.unwrap_or(usize::MAX);
    let kept: Vec<usize> = coupled
        .iter()
        .copied()
        .filter(|&i| line.frequencies_hz[i] <= o.mode_cutoff_hz)
        .take(limit)
        .collect();
    if let Some(want) = o.modes.filter(|&w| w > kept.len()) {
        return Err(bad(
            format!("{want}"),
            format!(
                "the file has only {} elastic modes moving the line below {} Hz",
                kept.len(),
                o.mode_cutoff_hz
            ),
        ));
    }
    if kept.len() > super::MAX_KEPT_MODES {
        return Err(bad(
            format!("{} elastic modes kept", kept.len()),
            format!(
                "at most {} elastic modes may be kept (the model's limit: its eigenproblem is dense): set `modes` or lower `mode_cutoff_hz`",
                super::MAX_KEPT_MODES
            ),
        ));
    }
    let residual: Vec<usize> = coupled
        .iter()
        .copied()
        .filter(|i| !kept.contains(i))
        .collect();
    // Coordinates before coupling: exact rigid modes, then the kept elastic modes.
    let nk = 2 + kept.len();
    let mut values = DMatrix::zeros(xs.len(), nk);
    for (s, &x) in xs.iter().enumerate() {
        values[(s, 0)] = inv_m.sqrt();
        values[(s, 1)] = (x - x_g) / inertia.sqrt();
    }
    let mut t = DMatrix::zeros(nm, nk);
    for (j, &i) in kept.iter().enumerate() {
        t[(i, 2 + j)] = 1.0;
    }
    let elastic_part = spline.combine(&t);
    for s in 0..xs.len() {
        for j in 2..nk {
            values[(s, j)] = elastic_part.values[(s, j)];
        }
    }
    let mut second = elastic_part.second.clone();
    second.column_mut(0).fill(0.0);
    second.column_mut(1).fill(0.0);
    let base = LineSpline {
        x: xs.clone(),
        values,
        second,
    };
    let omega2: Vec<f64> = std::iter::repeat_n(0.0, 2)
        .chain(
            kept.iter()
                .map(|&i| (std::f64::consts::TAU * line.frequencies_hz[i]).powi(2)),
        )
        .collect();
    let mut k = DMatrix::from_diagonal(&DVector::from_vec(omega2));
    let mut m = DMatrix::identity(nk, nk);
    let mut kh = DMatrix::zeros(nk, nk);
    let mut d_r = 0.0;
    if let Some(b) = bars {
        let g = DVector::from_vec(base.slope(b.x2_m)) - DVector::from_vec(base.slope(b.x1_m));
        if o.residual_flexibility {
            d_r = match &o.static_response {
                // Exact static correction: the full static flexibility less the kept modes' part.
                Some(st) => {
                    let sp = LineSpline::new(
                        st.x_m.clone(),
                        DMatrix::from_column_slice(st.x_m.len(), 1, &st.w_m),
                    );
                    // The pair's sense does not matter: the flexibility is |Δθ|/|M|.
                    let full = ((sp.slope(b.x2_m)[0] - sp.slope(b.x1_m)[0]) / st.moment_n_m).abs();
                    let kept_part: f64 = (2..nk).map(|j| g[j] * g[j] / k[(j, j)]).sum();
                    if full < kept_part * (1.0 - 1e-3) {
                        return Err(Invalid::new(
                            st.source.as_str(),
                            "carbody.fe_modes.static_file",
                            format!("Δθ/M = {full:.4e} rad/(N·m), kept modes {kept_part:.4e}"),
                            "the static response must be the deflection under a self-equilibrated pair of moments ±static_moment_n_m at the bar anchors x1, x2: its flexibility cannot be below the kept modes' own",
                        )
                        .into());
                    }
                    (full - kept_part).max(0.0)
                }
                None => {
                    let full = spline.slope(b.x2_m);
                    let front = spline.slope(b.x1_m);
                    residual
                        .iter()
                        .map(|&i| {
                            let gi = full[i] - front[i];
                            gi * gi / (std::f64::consts::TAU * line.frequencies_hz[i]).powi(2)
                        })
                        .sum()
                }
            };
        }
        let k_theta = f64::from(b.count) * b.effective_stiffness_n_m * b.offset_m * b.offset_m;
        let k_eff = 1.0 / (1.0 / k_theta + d_r);
        if !k_eff.is_finite() {
            return Err(bad(
                "rigid bars on rigid anchors".into(),
                "an imported carbody needs a finite bar coupling: give the bar size and anchor_stiffness_n_m, or keep fewer modes than the file holds (residual flexibility)".into(),
            ));
        }
        let ggt = &g * g.transpose();
        k += &ggt * k_eff;
        kh += &ggt * (k_eff * b.loss_factor);
        for x in [b.x1_m, b.x2_m] {
            let r = DVector::from_vec(base.value(x));
            m += (&r * r.transpose()) * b.anchor_mass_kg;
        }
    }
    let bar_beam = bars.and_then(|b| {
        b.beam
            .map(|bb| BarBeamCoupling::add(&base, b, &bb, &mut k, &mut kh, &mut m))
    });
    let follow = |v: DVector<f64>| match &bar_beam {
        Some(c) => c.follow(&base, &v),
        None => v,
    };
    let (lam, vec) = generalized_symmetric(&k, &m).ok_or_else(|| crate::Error::Numerical {
        what: "imported carbody eigenproblem (mass matrix not positive definite)".into(),
    })?;
    // Exact rigid modes of the coupled body (translation and rotation about its centre of mass),
    // as in the beam model; elastic modes from the eigenproblem.
    let total_mass = 1.0 / inv_m
        + bars
            .map(|b| {
                2.0 * b.anchor_mass_kg + b.beam.map_or(0.0, |bb| BarBeamCoupling::mass(b, &bb))
            })
            .unwrap_or(0.0);
    let tr = {
        let mut v = DVector::zeros(nk);
        v[0] = 1.0 / inv_m.sqrt();
        follow(v)
    };
    let rot = |x0: f64| {
        let mut v = DVector::zeros(nk);
        v[0] = (x_g - x0) / inv_m.sqrt();
        v[1] = inertia.sqrt();
        follow(v)
    };
    let mt = &m * &tr;
    let mass_t = tr.dot(&mt);
    // tᵀ M r(x0) is linear in x0: zero at the centre of mass.
    let (r0, r1) = (rot(0.0), rot(1.0));
    let (c0, c1) = (mt.dot(&r0), mt.dot(&r1));
    let cg = c0 / (c0 - c1);
    let r = rot(cg);
    let inertia_c = r.dot(&(&m * &r));
    let mut columns = vec![&tr / mass_t.sqrt(), &r / inertia_c.sqrt()];
    let mut freqs = vec![0.0, 0.0];
    for (i, &l) in lam.iter().enumerate().skip(2) {
        columns.push(vec.column(i).into_owned());
        freqs.push(l.max(0.0).sqrt() / std::f64::consts::TAU);
    }
    let mut kinds = vec![CarbodyModeKind::Bounce, CarbodyModeKind::Pitch];
    let (mut n_bend, mut n_local, mut n_bar) = (0, 0, 0);
    let line_density = file_mass / o.length_m;
    for col in columns.iter_mut().skip(2) {
        let bar_share = bar_beam
            .as_ref()
            .map_or(0.0, |c| col.dot(&(&c.m_bar * &*col)));
        let w = |x: f64| -> f64 {
            let row = base.value(x);
            row.iter().zip(col.iter()).map(|(a, b)| a * b).sum()
        };
        let samples: Vec<f64> = (0..=LINE_SAMPLES)
            .map(|s| w(o.length_m * s as f64 / LINE_SAMPLES as f64))
            .collect();
        let anchors: f64 = bars
            .map(|b| b.anchor_mass_kg * (w(b.x1_m).powi(2) + w(b.x2_m).powi(2)))
            .unwrap_or(0.0);
        let share = line_share(&samples, o.length_m, line_density) + anchors;
        let (flip, symmetric) = classify_shape(&samples);
        if flip {
            *col *= -1.0;
        }
        if bar_share > 0.5 {
            n_bar += 1;
            kinds.push(CarbodyModeKind::Bar { number: n_bar });
        } else if beam_like(share) {
            n_bend += 1;
            kinds.push(CarbodyModeKind::Bending {
                number: n_bend,
                symmetric,
            });
        } else {
            n_local += 1;
            kinds.push(CarbodyModeKind::Local { number: n_local });
        }
    }
    let shapes = DMatrix::from_columns(&columns);
    let damping_ratios = modal_damping(&kinds, &o.damping);
    Ok(ImportedModes {
        spline: base.combine(&shapes.rows(0, nk).into_owned()),
        frequencies_hz: freqs,
        kinds,
        damping_ratios,
        hysteretic: shapes.transpose() * kh * &shapes,
        mass_kg: total_mass,
        file_mass_kg: file_mass,
        cg_m: cg,
        pitch_inertia_kg_m2: inertia_c,
        elastic_kept: kept.len(),
        elastic_residual: residual.len(),
        uncoupled,
        residual_flexibility_rad_n_m: d_r,
        length_m: o.length_m,
    })
}
