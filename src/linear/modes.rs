//! System modes of `M q̈ + C q̇ + K q + K_qz z = 0`, `C_z ż + K_zz z + K_qzᵀ q = 0` from the
//! first-order state matrix (built by [`StateSpace`], the one place it is formed), with the
//! time-domain damping `C + C_h` (so loss factors appear as the viscous ratio `η/2`).
//!
//! Eigenvalues `λ` of `A` by the real Schur form; for each complex pair (`Im λ > 0`) the mode
//! shape `x` is the null vector of `λ²M + λC + K − K_qz (K_zz + λC_z)⁻¹ K_qzᵀ` (the internal
//! states condensed), found by inverse iteration. Where several eigenvalues coincide (to 1e-7
//! relative; e.g. the two bogie-pitch modes of a symmetric coach), the iteration of each later
//! one is kept mass-orthogonal (`x̄ᵀ M y = 0`) to the shapes already found in the cluster, so
//! that a degenerate eigenspace gets independent, mass-orthogonal shapes. The natural frequency
//! is `|λ|/2π`, the damping ratio `−Re λ/|λ|`. The class is the class of the coordinates holding
//! most of the mode's kinetic energy `Re(x̄ᵢ (M x)ᵢ)`. Real eigenvalues (overdamped motions and
//! the internal states' relaxations) are not listed.

use nalgebra::{Complex, DMatrix, DVector};

use crate::integrate::state_space::StateSpace;
use crate::model::system::{Coordinate, LinearSystem, ModeClass};

/// Relative distance below which two eigenvalues are treated as one degenerate cluster.
pub const DEGENERATE_TOLERANCE: f64 = 1e-7;

/// One system mode.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemMode {
    /// Undamped natural frequency `|λ|/2π`, Hz.
    pub frequency_hz: f64,
    /// Damping ratio `−Re λ / |λ|`.
    pub damping_ratio: f64,
    /// Where the mode's kinetic energy sits (typed).
    pub class: ModeClass,
    /// `class.label()`, with the bodies it moves where the class has several, e.g. `carbody
    /// bending 1 (symmetric)`, `bogie bounce (in phase)`, `bogie pitch (rear)`, `wheelset (3)`.
    pub label: String,
    /// Share of the kinetic energy in the coordinates of `class` (0–1).
    pub share: f64,
    /// Mode shape in the system coordinates (complex, normalised to unit largest entry).
    pub shape: DVector<Complex<f64>>,
}

/// The real Schur form of the state matrix `a`. A model with a light body on a very stiff or
/// heavily damped element (a 10-kg item on overdamped mounts) has eigenvalues over many orders
/// of magnitude and rows of very different size, on which the unbalanced QR iteration may not
/// converge; then the matrix is balanced first (a diagonal similarity `D⁻¹AD` with powers of
/// two, Parlett–Reinsch: the eigenvalues are exactly those of `a`), as LAPACK's `dgeev` does by
/// default. The unbalanced form stays the first try, so that models that converged before
/// keep their eigenvalues bit for bit.
fn state_schur(a: DMatrix<f64>) -> Result<nalgebra::Schur<f64, nalgebra::Dyn>, crate::Error> {
    if let Some(s) = nalgebra::Schur::try_new(a.clone(), 1e-14, 100_000) {
        return Ok(s);
    }
    let n = a.nrows();
    let spread = {
        let abs: Vec<f64> = a.iter().map(|v| v.abs()).filter(|v| *v > 0.0).collect();
        let (lo, hi) = abs.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        (hi / lo).log10()
    };
    let mut balanced = a;
    let _ = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut balanced);
    for eps in [1e-14, 1e-13, 1e-12] {
        if let Some(s) = nalgebra::Schur::try_new(balanced.clone(), eps, 1_000_000) {
            return Ok(s);
        }
    }
    Err(crate::Error::Numerical {
        what: format!(
            "the state matrix's eigenvalues did not converge ({n} states, entries over {spread:.0} orders of magnitude): \
         a very light body on a very stiff or heavily damped element (equipment mounts, bump stops, contact springs) makes the model too stiff; \
         check those elements' mass, stiffness and damping"
        ),
    })
}

/// The system modes, sorted by frequency. `classes` gives the class of each coordinate.
pub fn system_modes(
    sys: &LinearSystem,
    classes: &[ModeClass],
) -> Result<Vec<SystemMode>, crate::Error> {
    let n = sys.dof();
    if n == 0 {
        return Ok(Vec::new());
    }
    let ss = StateSpace::new(sys, &[]).map_err(|_| crate::Error::Numerical {
        what: "mass matrix not positive definite".into(),
    })?;
    let schur = state_schur(ss.a)?;
    let eig = schur.complex_eigenvalues();
    let mass = sys.mass.map(|v| Complex::new(v, 0.0));
    let mut found: Vec<(Complex<f64>, DVector<Complex<f64>>)> = Vec::new();
    let mut modes = Vec::new();
    for lam in eig.iter() {
        if lam.im <= 1e-9 * lam.norm().max(1e-30) {
            continue;
        }
        let cluster: Vec<&DVector<Complex<f64>>> = found
            .iter()
            .filter(|(l, _)| (l - lam).norm() <= DEGENERATE_TOLERANCE * lam.norm())
            .map(|(_, x)| x)
            .collect();
        let x = null_vector(sys, *lam, &mass, &cluster)?;
        let mx = &mass * &x;
        let energy: Vec<f64> = (0..n).map(|i| (x[i].conj() * mx[i]).re).collect();
        let total: f64 = energy.iter().sum();
        let mut best: (Option<&ModeClass>, f64) = (None, f64::MIN);
        for class in classes {
            let e: f64 = (0..n)
                .filter(|&i| &classes[i] == class)
                .map(|i| energy[i])
                .sum();
            if e > best.1 {
                best = (Some(class), e);
            }
        }
        let class = best.0.cloned().unwrap_or(ModeClass::CarbodyBounce);
        let freq = lam.norm() / (2.0 * std::f64::consts::PI);
        found.push((*lam, x.clone()));
        modes.push(SystemMode {
            frequency_hz: freq,
            damping_ratio: -lam.re / lam.norm(),
            label: class.label(),
            class,
            share: if total > 0.0 { best.1 / total } else { 0.0 },
            shape: x,
        });
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    localise_degenerate_pairs(sys, classes, &mut modes);
    for m in &mut modes {
        m.label = body_label(sys, classes, m);
    }
    number_repeated_labels(&mut modes);
    Ok(modes)
}

/// Labels that still repeat (two system modes dominated by one carbody mode, e.g. a bar's
/// mode veering with a bending mode) get their order among them: `carbody bending 3
/// (symmetric) [1 of 2]`, so that every row of a listing names one mode.
fn number_repeated_labels(modes: &mut [SystemMode]) {
    let labels: Vec<String> = modes.iter().map(|m| m.label.clone()).collect();
    for (k, m) in modes.iter_mut().enumerate() {
        let n = labels.iter().filter(|l| **l == labels[k]).count();
        if n > 1 {
            let i = labels[..k].iter().filter(|l| **l == labels[k]).count() + 1;
            m.label = format!("{} [{i} of {n}]", labels[k]);
        }
    }
}

/// The body a coordinate belongs to among several of one class (`bogie` 0/1, `wheelset` i),
/// with its name in a label: `front`/`rear`, or the wheelset's 1-based number.
fn body_of(c: &Coordinate) -> Option<(usize, String)> {
    match c {
        Coordinate::BogieBounce { bogie } | Coordinate::BogiePitch { bogie } => Some((
            *bogie,
            if *bogie == 0 { "front" } else { "rear" }.to_string(),
        )),
        Coordinate::WheelsetBounce { wheelset } => Some((*wheelset, (wheelset + 1).to_string())),
        _ => None,
    }
}

/// Share of a class's kinetic energy above which a mode is named after one body alone.
const ONE_BODY_SHARE: f64 = 0.9;
/// Share of a class's kinetic energy a body must hold to be named in a mixed mode.
const NAMED_BODY_SHARE: f64 = 0.05;

/// The mode's label with the bodies it moves, where its class has several (the two bogies,
/// the wheelsets): `bogie bounce (front)` when one body holds at least [`ONE_BODY_SHARE`] of
/// the class's kinetic energy, `bogie bounce (in phase)` / `(anti-phase)` for two, and for
/// more the bodies with their relative sign, `wheelset (1+ 2−)`. Other classes keep
/// `class.label()`.
fn body_label(sys: &LinearSystem, classes: &[ModeClass], m: &SystemMode) -> String {
    let label = m.class.label();
    let mx = sys.mass.map(|v| Complex::new(v, 0.0)) * &m.shape;
    // (body, name, energy, the body's largest displacement of the class)
    let mut bodies: Vec<(usize, String, f64, Complex<f64>)> = Vec::new();
    for (i, c) in sys.coordinates.iter().enumerate() {
        if classes[i] != m.class {
            continue;
        }
        let Some((b, name)) = body_of(c) else {
            return label;
        };
        let e = (m.shape[i].conj() * mx[i]).re.max(0.0);
        match bodies.iter_mut().find(|x| x.0 == b) {
            Some(x) => {
                x.2 += e;
                if m.shape[i].norm() > x.3.norm() {
                    x.3 = m.shape[i];
                }
            }
            None => bodies.push((b, name, e, m.shape[i])),
        }
    }
    let total: f64 = bodies.iter().map(|b| b.2).sum();
    if bodies.len() < 2 || total <= 0.0 {
        return label;
    }
    bodies.sort_by_key(|b| b.0);
    if let Some(one) = bodies.iter().find(|b| b.2 >= ONE_BODY_SHARE * total) {
        return format!("{label} ({})", one.1);
    }
    let named: Vec<_> = bodies
        .iter()
        .filter(|b| b.2 >= NAMED_BODY_SHARE * total)
        .collect();
    let same = |a: Complex<f64>, b: Complex<f64>| (a * b.conj()).re >= 0.0;
    if named.len() == 2 && bodies.len() == 2 {
        let phase = if same(named[0].3, named[1].3) {
            "in phase"
        } else {
            "anti-phase"
        };
        return format!("{label} ({phase})");
    }
    let reference = named[0].3;
    let parts: Vec<String> = named
        .iter()
        .map(|b| format!("{}{}", b.1, if same(b.3, reference) { "+" } else { "−" }))
        .collect();
    format!("{label} ({})", parts.join(" "))
}

/// Two modes of one degenerate eigenvalue (to [`DEGENERATE_TOLERANCE`]) and one class whose
/// coordinates are one per body on two bodies (the two bogies' pitch of a symmetric coach):
/// any basis of the eigenspace is exact, so the one with each mode on one body is taken — the
/// motion a hammer test on one bogie excites — instead of the inverse iteration's arbitrary
/// mixture. `v₁ = x₁[r]·x₂ − x₂[r]·x₁` has no motion of the second body (`r` its coordinate),
/// `v₂` is the part of the other shape mass-orthogonal to it.
fn localise_degenerate_pairs(sys: &LinearSystem, classes: &[ModeClass], modes: &mut [SystemMode]) {
    let mass = sys.mass.map(|v| Complex::new(v, 0.0));
    for k in 1..modes.len() {
        let (a, b) = (&modes[k - 1], &modes[k]);
        if a.class != b.class
            || (a.frequency_hz - b.frequency_hz).abs() > DEGENERATE_TOLERANCE * b.frequency_hz
        {
            continue;
        }
        let coords: Vec<usize> = (0..sys.coordinates.len())
            .filter(|&i| classes[i] == a.class)
            .collect();
        let [p, r] = coords[..] else { continue };
        if body_of(&sys.coordinates[p]).is_none() {
            continue;
        }
        let (x1, x2) = (&a.shape, &b.shape);
        let v1 = x2 * x1[r] - x1 * x2[r];
        let m11 = (&mass * &v1).dotc(&v1);
        if m11.norm().is_nan() || m11.norm() <= 0.0 {
            continue;
        }
        let other = if x1[r].norm() >= x2[r].norm() { x1 } else { x2 };
        let v2 = other - &v1 * ((&mass * &v1).dotc(other) / m11);
        let (v1, v2) = (normalised(v1), normalised(v2));
        let (v1, v2) = if v1[p].norm() >= v2[p].norm() {
            (v1, v2)
        } else {
            (v2, v1)
        };
        modes[k - 1].shape = v1;
        modes[k].shape = v2;
    }
}

/// `x` scaled so that its largest entry is real, positive and 1 (as [`null_vector`] leaves it).
fn normalised(x: DVector<Complex<f64>>) -> DVector<Complex<f64>> {
    let big = x
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()));
    match big {
        Some(v) if v.norm() > 0.0 => x.map(|e| e * (v.conj() / (v.norm() * v.norm()))),
        _ => x,
    }
}

/// The condensed quadratic matrix `λ²M + λC + K − K_qz (K_zz + λC_z)⁻¹ K_qzᵀ` at `s`.
fn quadratic(sys: &LinearSystem, s: Complex<f64>) -> Result<DMatrix<Complex<f64>>, crate::Error> {
    let c = |m: &DMatrix<f64>| m.map(|v| Complex::new(v, 0.0));
    let mut q = c(&sys.mass) * (s * s) + c(&sys.damping_time) * s + c(&sys.stiffness);
    if sys.internal_states() > 0 {
        let st = &sys.internal;
        let w = c(&st.stiffness) + c(&st.damping) * s;
        let kqz = c(&st.coupling);
        let w_inv = w.try_inverse().ok_or_else(|| crate::Error::Numerical {
            what: "internal-state matrix singular".into(),
        })?;
        q -= &kqz * w_inv * kqz.transpose();
    }
    Ok(q)
}

/// Null vector of the condensed quadratic matrix at `λ` by inverse iteration from a slightly
/// shifted `λ`, kept mass-orthogonal to the shapes `previous` of the same degenerate cluster.
fn null_vector(
    sys: &LinearSystem,
    lam: Complex<f64>,
    mass: &DMatrix<Complex<f64>>,
    previous: &[&DVector<Complex<f64>>],
) -> Result<DVector<Complex<f64>>, crate::Error> {
    let n = sys.dof();
    let s = lam * (1.0 + 1e-9);
    let lu = quadratic(sys, s)?.lu();
    let failed = || crate::Error::Numerical {
        what: "mode shape inverse iteration failed".into(),
    };
    let mut x = DVector::from_fn(n, |i, _| {
        Complex::new(1.0 + 0.1 * i as f64, 0.05 * i as f64)
    });
    let project = |x: &mut DVector<Complex<f64>>| {
        for p in previous {
            let mp = mass * *p;
            let num = mp.dotc(x);
            let den = mp.dotc(p);
            *x -= *p * (num / den);
        }
    };
    project(&mut x);
    let iterations = if previous.is_empty() { 3 } else { 6 };
    for _ in 0..iterations {
        let Some(mut y) = lu.solve(&x) else {
            return Err(failed());
        };
        project(&mut y);
        let big = y.iter().map(|v| v.norm()).fold(0.0, f64::max);
        if !(big.is_finite() && big > 0.0) {
            return Err(failed());
        }
        x = y.map(|v| v / big);
    }
    // Normalise: the largest entry real and positive.
    let (imax, _) =
        x.iter().enumerate().fold(
            (0, 0.0),
            |acc, (i, v)| if v.norm() > acc.1 { (i, v.norm()) } else { acc },
        );
    let ph = x[imax].conj() / x[imax].norm();
    Ok(x.map(|v| v * ph))
}
