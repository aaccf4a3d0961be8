//! The bars' recorded outputs (`/bars/force`): each bar's axial force and stress, and the
//! carbody rotations at the anchor sections they follow from.
//!
//! A bar at depth `e` below the neutral axis between the anchors `x1 < x2` is stretched by the
//! carbody's bending by `e·(θ(x2) − θ(x1))` (a fibre at `z = −e` moves axially by `u = e·w'`,
//! `θ = w'`); with the bar and its two anchorages in series (`1/k_eff = 1/k_bar + 2/k_anchor`,
//! the model's coupling `½·count·k_eff·e²·(θ(x2) − θ(x1))²`) each bar carries the axial force
//! `F = k_eff·e·(θ(x2) − θ(x1))` (tension > 0), and the stress `σ = F/A` (on an imported carbody
//! with a residual flexibility in series, the force of that series coupling; see below). The `count` bars of
//! the planar model are identical and in phase: one channel stands for each of them.
//! Rigid bars (`k_eff = ∞`) carry a constraint force the modal model does not resolve; they get
//! the rotation channels only.

use super::CarbodyRep;
use crate::model::params::BarParams;
use crate::model::system::{ChannelGroup, LinearSystem, OutputDef, Quantity};
use nalgebra::DVector;

/// Field names of the `/bars/force` channels.
pub const FORCE_FIELD: &str = "force_n";
/// Field name of the stress channel.
pub const STRESS_FIELD: &str = "stress_pa";

/// The carbody rotation `θ = w'` at `x` (rad) on the carbody coordinates (modal or imported
/// carbody; `None` for a rigid one).
fn rotation_row(carbody: &CarbodyRep, x: f64) -> Option<DVector<f64>> {
    match carbody {
        CarbodyRep::Modal(m) => {
            let d = 2 * m.structure.node_at(x) + 1;
            Some(m.shapes.row(d).transpose())
        }
        CarbodyRep::Imported(m) => Some(m.rotation_row(x)),
        CarbodyRep::Rigid { .. } => None,
    }
}

/// The bars' outputs on a system whose carbody coordinates start at 0.
pub fn outputs(carbody: &CarbodyRep, bars: &BarParams, system: &LinearSystem) -> Vec<OutputDef> {
    let (Some(r1), Some(r2)) = (
        rotation_row(carbody, bars.x1_m),
        rotation_row(carbody, bars.x2_m),
    ) else {
        return Vec::new();
    };
    let sizes = (
        system.dof(),
        system.internal.names.len(),
        system.wheelset_offsets_m.len(),
    );
    let place = |r: &DVector<f64>| {
        let mut q = DVector::zeros(sizes.0);
        q.rows_mut(0, r.len()).copy_from(r);
        q
    };
    let (q1, q2) = (place(&r1), place(&r2));
    let mut out = Vec::new();
    let mut push = |field: &str, unit: &'static str, quantity: Quantity, q: DVector<f64>| {
        let mut o = OutputDef::zeros(
            format!("bars_{field}"),
            ChannelGroup::Bars,
            field.to_string(),
            unit,
            quantity,
            sizes,
        );
        o.q = q;
        out.push(o);
    };
    let k = bars.effective_stiffness_n_m;
    // Force per unit of anchor rotation difference: `k_eff·e`; on an imported carbody with a
    // residual flexibility `d_r` of the modes not kept (in series with the bars' rotational
    // stiffness `K_θ = count·k_eff·e²`, as `fe::imported` couples them) the moment is
    // `Δθ_kept/(1/K_θ + d_r)`, shared by the `count` bars at the lever `e`.
    let per_rad = match carbody {
        CarbodyRep::Imported(m) if m.residual_flexibility_rad_n_m > 0.0 => {
            let count = f64::from(bars.count);
            let k_theta = count * k * bars.offset_m * bars.offset_m;
            1.0 / (1.0 / k_theta + m.residual_flexibility_rad_n_m) / (count * bars.offset_m)
        }
        _ => k * bars.offset_m,
    };
    if k.is_finite() {
        let force = (&q2 - &q1) * per_rad;
        if let Some(a) = bars.area_m2().filter(|&a| a > 0.0) {
            push(STRESS_FIELD, "Pa", Quantity::BarStress, &force / a);
        }
        push(FORCE_FIELD, "N", Quantity::BarForce, force);
    }
    push("theta_x1_rad", "rad", Quantity::Body, q1);
    push("theta_x2_rad", "rad", Quantity::Body, q2);
    out
}
