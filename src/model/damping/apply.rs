//! Applying system-mode damping to the assembled system, and each source's share per mode.

use nalgebra::{DMatrix, DVector};

use super::spec::{ElementDamping, NamedMode, SystemDampingParams};
use crate::error::{Invalid, Result};
use crate::model::assembly::{Assembled, CarbodyRep};
use crate::model::elements::Nonlinear;
use crate::model::system::{Coordinate, ModeClass};
use crate::numeric::eigen::generalized_symmetric;

/// The modal damping ratio each source gives one undamped system mode (`φᵀCφ/(2ω)` for a
/// viscous matrix, `φᵀK_hφ/(2ω²)` for a hysteretic one).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DampingSources {
    /// The carbody's free–free modal damping (`carbody.modal_damping*`).
    pub carbody_structural: f64,
    /// The carbody's own loss factors (the bars' loss factor, an imported structure's).
    pub carbody_loss_factors: f64,
    /// Viscous dampers of the force elements (supports, suspensions, mounts).
    pub dampers: f64,
    /// Loss factors of the force elements.
    pub loss_factors: f64,
}

impl DampingSources {
    /// The sum of the shares.
    pub fn total(&self) -> f64 {
        self.carbody_structural + self.carbody_loss_factors + self.dampers + self.loss_factors
    }
}

/// One undamped system mode with its damping, source by source.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeDamping {
    /// 1-based index among the undamped system modes in order of frequency.
    pub index: usize,
    /// Undamped natural frequency, Hz.
    pub frequency_hz: f64,
    /// Where its kinetic energy sits.
    pub class: ModeClass,
    /// `class.label()`.
    pub label: String,
    /// 1-based order among the modes of its class.
    pub order: usize,
    /// Whether its carbody motion is symmetric about mid-length.
    pub symmetric: bool,
    /// The measured ratio when the file names this mode.
    pub measured_ratio: Option<f64>,
    /// The shares of the elements as modelled (before the policy).
    pub modelled: DampingSources,
    /// The shares the elements keep in the model as run (after the policy).
    pub counted: DampingSources,
    /// The ratio `C_s` adds.
    pub system: f64,
}

impl ModeDamping {
    /// The mode's damping ratio in the model as run (`counted` + `system`; the modal value,
    /// couplings between modes through the elements left out).
    pub fn total(&self) -> f64 {
        self.counted.total() + self.system
    }
}

/// What system-mode damping did to a vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemDampingReport {
    /// The declared policy (`None` when the model has no element dissipation and none was
    /// declared).
    pub elements: Option<ElementDamping>,
    /// Ratio of the modes not named.
    pub default: f64,
    /// Every undamped mode with a positive frequency, by frequency.
    pub modes: Vec<ModeDamping>,
}

/// The undamped modes, each with its class, 1-based order within the class, and whether its
/// carbody motion is symmetric about mid-length.
struct Basis {
    values: Vec<f64>,
    vectors: DMatrix<f64>,
    classes: Vec<ModeClass>,
    orders: Vec<usize>,
    symmetric: Vec<bool>,
}

/// The family labels: every mode dominated by the carbody (not by bars, bogies, wheelsets or
/// equipment) whose carbody motion is symmetric (antisymmetric) about mid-length, in order of
/// frequency — what a sensor at mid-length sees as the N-th symmetric mode, whatever the mix of
/// bounce and bending.
pub const SYMMETRIC_FAMILY: &str = "carbody symmetric";
/// See [`SYMMETRIC_FAMILY`].
pub const ANTISYMMETRIC_FAMILY: &str = "carbody antisymmetric";

/// Whether the carbody displacement `w(x)` of mode `phi` is closer to `w(L − x)` than to
/// `−w(L − x)` (21 points along the carbody).
fn symmetric_motion(
    a: &Assembled,
    carbody: &CarbodyRep,
    phi: nalgebra::DVectorView<'_, f64>,
) -> bool {
    let l = carbody.length_m();
    let first = a
        .system
        .coordinates
        .iter()
        .position(|c| {
            matches!(
                c,
                Coordinate::CarbodyMode { .. } | Coordinate::CarbodyBounce
            )
        })
        .unwrap_or(0);
    let nc = carbody.dof();
    let block = phi.rows(first, nc);
    let w = |x: f64| carbody.row(x).dot(&block);
    let (mut plus, mut minus) = (0.0, 0.0);
    for j in 0..=10 {
        let x = l * j as f64 / 20.0;
        let (a, b) = (w(x), w(l - x));
        plus += (a + b) * (a + b);
        minus += (a - b) * (a - b);
    }
    minus < plus
}

fn basis(a: &Assembled, carbody: &CarbodyRep) -> Result<Basis> {
    let sys = &a.system;
    let (values, vectors) = generalized_symmetric(&sys.stiffness, &sys.mass).ok_or_else(|| {
        crate::Error::Numerical {
            what: "system eigenproblem (mass matrix not positive definite)".into(),
        }
    })?;
    let n = sys.dof();
    let mut classes = Vec::with_capacity(n);
    let mut orders = Vec::with_capacity(n);
    let mut symmetric = Vec::with_capacity(n);
    for k in 0..n {
        symmetric.push(symmetric_motion(a, carbody, vectors.column(k)));
        // The class holding most of the kinetic energy φ_i (M φ)_i, as for the damped modes.
        let phi = vectors.column(k);
        let mphi = &sys.mass * phi;
        let mut best: (Option<&ModeClass>, f64) = (None, f64::MIN);
        for class in &a.classes {
            let e: f64 = (0..n)
                .filter(|&i| &a.classes[i] == class)
                .map(|i| phi[i] * mphi[i])
                .sum();
            if e > best.1 {
                best = (Some(class), e);
            }
        }
        let class = best.0.cloned().unwrap_or(ModeClass::CarbodyBounce);
        let order = 1 + classes.iter().filter(|c| **c == class).count();
        classes.push(class);
        orders.push(order);
    }
    Ok(Basis {
        values,
        vectors,
        classes,
        orders,
        symmetric,
    })
}

/// The carbody's own viscous and hysteretic matrices in the system coordinates.
fn carbody_parts(a: &Assembled, carbody: &CarbodyRep) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = a.system.dof();
    let mut c = DMatrix::zeros(n, n);
    let mut kh = DMatrix::zeros(n, n);
    if let Some((frequencies_hz, ratios, _, hysteretic)) = carbody.modal() {
        // The carbody's modal coordinates are registered first (assembly docs).
        let first = a
            .system
            .coordinates
            .iter()
            .position(|c| matches!(c, Coordinate::CarbodyMode { .. }))
            .unwrap_or(0);
        for i in 0..frequencies_hz.len() {
            let w = 2.0 * std::f64::consts::PI * frequencies_hz[i];
            c[(first + i, first + i)] = 2.0 * ratios[i] * w;
        }
        let m = hysteretic.nrows();
        kh.view_mut((first, first), (m, m)).copy_from(hysteretic);
    }
    (c, kh)
}

fn shares(
    phi: nalgebra::DVectorView<'_, f64>,
    lam: f64,
    parts: [&DMatrix<f64>; 4],
) -> DampingSources {
    let w = lam.sqrt();
    let q = |m: &DMatrix<f64>| phi.dot(&(m * phi));
    DampingSources {
        carbody_structural: q(parts[0]) / (2.0 * w),
        carbody_loss_factors: q(parts[1]) / (2.0 * lam),
        dampers: q(parts[2]) / (2.0 * w),
        loss_factors: q(parts[3]) / (2.0 * lam),
    }
}

fn percent(v: f64) -> String {
    format!("{:.4} %", 100.0 * v)
}

/// Finds the undamped mode each named entry means (0-based), with the errors for names that
/// match none.
fn resolve_names(p: &SystemDampingParams, b: &Basis) -> Result<Vec<usize>> {
    let positive: Vec<usize> = (0..b.values.len()).filter(|&k| b.values[k] > 0.0).collect();
    let mut chosen: Vec<usize> = Vec::with_capacity(p.modes.len());
    for (i, m) in p.modes.iter().enumerate() {
        let at = format!("{}.mode[{i}]", p.field);
        let k = match m {
            NamedMode::Class { label, order, .. } => {
                let family = |k: usize, symmetric: bool| {
                    b.classes[k].is_carbody() && b.symmetric[k] == symmetric
                };
                let of_class: Vec<usize> = positive
                    .iter()
                    .copied()
                    .filter(|&k| match label.as_str() {
                        SYMMETRIC_FAMILY => family(k, true),
                        ANTISYMMETRIC_FAMILY => family(k, false),
                        _ => &b.classes[k].label() == label,
                    })
                    .collect();
                if of_class.is_empty() {
                    let mut labels: Vec<String> = Vec::new();
                    for &k in &positive {
                        let l = b.classes[k].label();
                        if !labels.contains(&l) {
                            labels.push(l);
                        }
                    }
                    return Err(Invalid::new(
                        &p.source,
                        format!("{at}.label"),
                        format!("{label:?}"),
                        format!(
                            "names no mode of the assembled system; its modes are: {} (or the \
                             families `{SYMMETRIC_FAMILY}` and `{ANTISYMMETRIC_FAMILY}`)",
                            labels.join(", ")
                        ),
                    )
                    .into());
                }
                match of_class.get(order - 1) {
                    Some(&k) => k,
                    None => {
                        return Err(Invalid::new(
                            &p.source,
                            format!("{at}.order"),
                            order,
                            format!(
                                "the assembled system has {} mode(s) labelled {label:?}",
                                of_class.len()
                            ),
                        )
                        .into());
                    }
                }
            }
            NamedMode::Index { index, .. } => match positive.get(index - 1) {
                Some(&k) => k,
                None => {
                    return Err(Invalid::new(
                        &p.source,
                        format!("{at}.index"),
                        index,
                        format!(
                            "the assembled system has {} vibration modes (1 ..= {})",
                            positive.len(),
                            positive.len()
                        ),
                    )
                    .into());
                }
            },
        };
        if let Some(j) = chosen.iter().position(|&c| c == k) {
            return Err(Invalid::new(
                &p.source,
                at,
                b.classes[k].label(),
                format!(
                    "names the same system mode ({:.4} Hz) as {}.mode[{j}]",
                    b.values[k].sqrt() / (2.0 * std::f64::consts::PI),
                    p.field
                ),
            )
            .into());
        }
        chosen.push(k);
    }
    Ok(chosen)
}

/// Applies system-mode damping `p` to the assembled system (module docs of [`super`]): the
/// viscous `C`, the hysteretic `K_h` and the time-domain `C + C_h` all change together, so the
/// frequency and time domains see the same damping. Returns each mode's sources.
pub fn apply(
    a: &mut Assembled,
    carbody: &CarbodyRep,
    p: &SystemDampingParams,
) -> Result<SystemDampingReport> {
    if !a.system.internal.is_empty() {
        let mut names = a.system.internal.names.clone();
        names.dedup();
        return Err(Invalid::new(
            &p.source,
            &p.field,
            "[system_damping]",
            format!(
                "cannot be combined with force elements that have internal states ({}): their \
                 dissipation has no share in the undamped modal basis",
                names.join(", ")
            ),
        )
        .into());
    }
    let curve = a
        .nonlinear
        .iter()
        .find(|e| matches!(e.law, Nonlinear::DamperCurve { .. }));
    if let (Some(ElementDamping::Exclude), Some(e)) = (p.elements, curve) {
        return Err(Invalid::new(
            &p.source,
            format!("{}.elements", p.field),
            "\"exclude\"",
            format!(
                "cannot be combined with the damper curve `{}`: its time-domain force is \
                     the deviation from a linear part that `exclude` removes from the named \
                     modes; use \"subtract\"",
                e.name
            ),
        )
        .into());
    }
    let b = basis(a, carbody)?;
    let named = resolve_names(p, &b)?;
    let n = a.system.dof();
    let (c_cb, kh_cb) = carbody_parts(a, carbody);
    let c_el = &a.system.damping - &c_cb;
    let kh_el = &a.system.hysteretic - &kh_cb;
    let parts = [&c_cb, &kh_cb, &c_el, &kh_el];
    let has_sources = parts.iter().any(|m| m.iter().any(|&v| v != 0.0));
    if has_sources && p.elements.is_none() {
        let mut what = Vec::new();
        for (m, name) in parts.iter().zip([
            "carbody free–free modal damping",
            "the carbody's loss factors (bars)",
            "dampers",
            "loss factors",
        ]) {
            if m.iter().any(|&v| v != 0.0) {
                what.push(name);
            }
        }
        return Err(Invalid::new(
            &p.source,
            format!("{}.elements", p.field),
            "(absent)",
            format!(
                "must declare how the measured ratios count the model's own dissipation ({}): \
                 \"subtract\" (the elements' share is taken out of each measured ratio) or \
                 \"exclude\" (the named modes take the measured ratio alone)",
                what.join(", ")
            ),
        )
        .into());
    }
    let mphi = &a.system.mass * &b.vectors;
    let modelled: Vec<Option<DampingSources>> = (0..n)
        .map(|k| (b.values[k] > 0.0).then(|| shares(b.vectors.column(k), b.values[k], parts)))
        .collect();

    // The policy on the element matrices.
    let exclude = p.elements == Some(ElementDamping::Exclude) && !named.is_empty();
    let (c_cb, kh_cb, c_el, kh_el) = if exclude {
        // Π = Φ_u Φ_uᵀ M, the M-orthogonal projector onto the modes not named.
        let mut pi = DMatrix::zeros(n, n);
        for k in (0..n).filter(|k| !named.contains(k)) {
            pi += b.vectors.column(k) * mphi.column(k).transpose();
        }
        let project = |m: &DMatrix<f64>| {
            let r = pi.transpose() * m * &pi;
            (&r + r.transpose()) * 0.5
        };
        (
            project(&c_cb),
            project(&kh_cb),
            project(&c_el),
            project(&kh_el),
        )
    } else {
        (c_cb, kh_cb, c_el, kh_el)
    };
    let parts = [&c_cb, &kh_cb, &c_el, &kh_el];

    let mut modes = Vec::new();
    let mut cs = DMatrix::zeros(n, n);
    for k in 0..n {
        let Some(modelled) = modelled[k] else {
            continue;
        };
        let lam = b.values[k];
        let w = lam.sqrt();
        let counted = if exclude {
            shares(b.vectors.column(k), lam, parts)
        } else {
            modelled
        };
        let entry = named.iter().position(|&c| c == k);
        let measured = entry.map(|i| p.modes[i].ratio());
        let system = match (entry, measured) {
            (Some(i), Some(z)) => {
                let add = z - counted.total();
                if add < 0.0 {
                    return Err(Invalid::new(
                        &p.source,
                        format!("{}.mode[{i}].ratio", p.field),
                        z,
                        format!(
                            "is below the model's own damping of this mode ({}, {:.4} Hz): {} \
                             (carbody free–free {}, bars' loss factor {}, dampers {}, loss \
                             factors {}); the element data and the measurement disagree — use \
                             `elements = \"exclude\"` if the measurement is to stand",
                            b.classes[k].label(),
                            w / (2.0 * std::f64::consts::PI),
                            percent(counted.total()),
                            percent(counted.carbody_structural),
                            percent(counted.carbody_loss_factors),
                            percent(counted.dampers),
                            percent(counted.loss_factors),
                        ),
                    )
                    .into());
                }
                // Exactly zero when the model already has the measured ratio.
                add.max(0.0)
            }
            _ => p.default,
        };
        if system > 0.0 {
            let col: DVector<f64> = mphi.column(k).into_owned();
            cs += (&col * col.transpose()) * (2.0 * system * w);
        }
        modes.push(ModeDamping {
            index: modes.len() + 1,
            frequency_hz: w / (2.0 * std::f64::consts::PI),
            label: b.classes[k].label(),
            class: b.classes[k].clone(),
            order: b.orders[k],
            symmetric: b.symmetric[k],
            measured_ratio: measured,
            modelled,
            counted,
            system,
        });
    }

    let sys = &mut a.system;
    if exclude {
        sys.damping = &c_cb + &c_el + &cs;
        sys.hysteretic = &kh_cb + &kh_el;
        sys.damping_time = &sys.damping
            + crate::model::assembly::hysteretic_equivalent(
                &sys.mass,
                &sys.hysteretic,
                &b.values,
                &b.vectors,
            );
    } else {
        sys.damping += &cs;
        sys.damping_time += &cs;
    }
    Ok(SystemDampingReport {
        elements: p.elements,
        default: p.default,
        modes,
    })
}
