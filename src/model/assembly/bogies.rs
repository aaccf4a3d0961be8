//! The `[bogies]` block expanded into bodies and force elements: two bogie frames (bounce at
//! the pivot, pitch), four wheelsets (rigid on the track, or a mass on a contact spring), a
//! secondary suspension per bogie (coil spring or air spring; damper with or without series
//! bushes) from the carbody at the pivot to the frame, and a primary suspension per wheelset
//! (spring; damper with or without series bushes) from the frame to the wheelset or the track.

use nalgebra::DVector;

use super::NonlinearPlaced;
use super::registry::{Registry, unit};
use super::{Elements, Sizes};
use crate::model::elements::{BumpStop, DamperCurve, Element, Joint, Kelvin, Maxwell, Nonlinear};
use crate::model::params::BogieParams;
use crate::model::system::{ChannelGroup, Coordinate, ModeClass, OutputDef, Quantity};

const SIDES: [&str; 2] = ["front", "rear"];

/// The running gear's coordinates.
#[derive(Debug, Clone)]
pub struct RunningGear {
    /// Per bogie (front, rear): bounce and pitch coordinates.
    pub frames: Vec<(usize, usize)>,
    /// Per wheelset (leading first): its bounce coordinate when the contact is elastic.
    pub wheelsets: Vec<Option<usize>>,
}

/// The suspensions' elements: per bogie and per wheelset the parallel elements of the
/// suspension (first one carries the deflection).
#[derive(Debug, Clone)]
pub struct Suspensions {
    /// Secondary, per bogie.
    pub secondary: Vec<Vec<usize>>,
    /// Primary, per wheelset.
    pub primary: Vec<Vec<usize>>,
}

/// Registers bogie frames and (elastic) wheelsets.
pub fn add_bodies(reg: &mut Registry, b: &BogieParams) -> RunningGear {
    let mut frames = Vec::new();
    for bogie in 0..2 {
        let z = reg.add(
            Coordinate::BogieBounce { bogie },
            ModeClass::BogieBounce,
            Some(b.frame_mass_kg),
        );
        let p = reg.add(
            Coordinate::BogiePitch { bogie },
            ModeClass::BogiePitch,
            Some(b.frame_pitch_inertia_kg_m2),
        );
        frames.push((z, p));
    }
    let wheelsets = (0..4)
        .map(|wheelset| {
            b.elastic_wheelset.map(|(mass, _)| {
                reg.add(
                    Coordinate::WheelsetBounce { wheelset },
                    ModeClass::Wheelset,
                    Some(mass),
                )
            })
        })
        .collect();
    RunningGear { frames, wheelsets }
}

/// A damper `c`, on rigid bushes (Kelvin) or through series bushes `k_d` (Maxwell).
fn damper(c: f64, series: Option<f64>) -> Element {
    match series {
        Some(k) => Element::Maxwell(Maxwell {
            series_stiffness_n_m: k,
            damping_n_s_m: c,
        }),
        None => Element::Kelvin(Kelvin {
            stiffness_n_m: 0.0,
            damping_n_s_m: c,
            loss_factor: 0.0,
        }),
    }
}

/// Adds the suspensions' elements. `carbody_point(x)` is the carbody displacement at `x`.
pub fn add_elements(
    el: &mut Elements,
    gear: &RunningGear,
    b: &BogieParams,
    length: f64,
    carbody_point: &dyn Fn(f64) -> DVector<f64>,
    n: usize,
) -> Suspensions {
    let nw = 4;
    let mut secondary = Vec::new();
    for (bi, side) in SIDES.into_iter().enumerate() {
        let (zb, _) = gear.frames[bi];
        let pivot = length / 2.0
            + if bi == 0 {
                -b.half_pivot_m
            } else {
                b.half_pivot_m
            };
        let joint = Joint {
            a: carbody_point(pivot) - unit(zb, n),
            a0: DVector::zeros(nw),
        };
        let name = format!("secondary-{side}");
        let nl_joint = joint.clone();
        let mut ids = Vec::new();
        match (b.air_spring, b.secondary_damper_series_stiffness_n_m) {
            (None, None) => ids.push(el.push(
                name.clone(),
                Element::Kelvin(Kelvin {
                    stiffness_n_m: b.k_secondary,
                    damping_n_s_m: b.c_secondary,
                    loss_factor: 0.0,
                }),
                joint,
            )),
            (air, series) => {
                let spring = match air {
                    Some(a) => Element::AirSpring(a),
                    None => Element::Kelvin(Kelvin {
                        stiffness_n_m: b.k_secondary,
                        damping_n_s_m: 0.0,
                        loss_factor: 0.0,
                    }),
                };
                let spring_name = if air.is_some() {
                    "air spring"
                } else {
                    "spring"
                };
                ids.push(el.push(format!("{name} {spring_name}"), spring, joint.clone()));
                if b.c_secondary > 0.0 {
                    ids.push(el.push(
                        format!("{name} damper"),
                        damper(b.c_secondary, series),
                        joint,
                    ));
                }
            }
        }
        let damper_id = *ids.last().expect("a suspension has an element");
        add_nonlinear(
            el,
            &name,
            nl_joint,
            b.secondary_bump_stop,
            b.secondary_damper_curve.as_ref(),
            b.c_secondary,
            damper_id,
        );
        secondary.push(ids);
    }
    let mut primary = Vec::new();
    for (j, wheelset) in gear.wheelsets.iter().enumerate() {
        let (zb, pb) = gear.frames[j / 2];
        let s = if j % 2 == 0 {
            -b.half_wheelbase_m
        } else {
            b.half_wheelbase_m
        };
        let upper = unit(zb, n) + unit(pb, n) * s;
        let mut a0 = DVector::zeros(nw);
        let a = match (wheelset, b.elastic_wheelset) {
            (Some(zw), Some((_, kc))) => {
                let mut e = DVector::zeros(nw);
                e[j] = -1.0;
                el.push(
                    format!("contact-{}", j + 1),
                    Element::Kelvin(Kelvin {
                        stiffness_n_m: kc,
                        damping_n_s_m: 0.0,
                        loss_factor: 0.0,
                    }),
                    Joint {
                        a: unit(*zw, n),
                        a0: e,
                    },
                );
                &upper - unit(*zw, n)
            }
            _ => {
                a0[j] = -1.0;
                upper
            }
        };
        let joint = Joint { a, a0 };
        let name = format!("primary-{}", j + 1);
        let nl_joint = joint.clone();
        let ids = match b.primary_damper_series_stiffness_n_m {
            None => vec![el.push(
                name.clone(),
                Element::Kelvin(Kelvin {
                    stiffness_n_m: b.k_primary,
                    damping_n_s_m: b.c_primary,
                    loss_factor: 0.0,
                }),
                joint,
            )],
            Some(series) => vec![
                el.push(
                    format!("{name} spring"),
                    Element::Kelvin(Kelvin {
                        stiffness_n_m: b.k_primary,
                        damping_n_s_m: 0.0,
                        loss_factor: 0.0,
                    }),
                    joint.clone(),
                ),
                el.push(
                    format!("{name} damper"),
                    damper(b.c_primary, Some(series)),
                    joint,
                ),
            ],
        };
        let damper_id = *ids.last().expect("a suspension has an element");
        add_nonlinear(
            el,
            &name,
            nl_joint,
            b.primary_bump_stop,
            b.primary_damper_curve.as_ref(),
            b.c_primary,
            damper_id,
        );
        primary.push(ids);
    }
    Suspensions { secondary, primary }
}

/// A suspension's non-linear elements on its `joint`: the bump stop, and the damper curve in
/// place of the linear damper `damper` (element index; its damping is the curve's slope `c0`).
fn add_nonlinear(
    el: &mut Elements,
    suspension: &str,
    joint: Joint,
    stop: Option<BumpStop>,
    curve: Option<&DamperCurve>,
    c0: f64,
    damper: usize,
) {
    let force_output = format!("{suspension}_force_n");
    if let Some(curve) = curve {
        let p = &el.placed[damper];
        let series = match &p.element {
            Element::Maxwell(m) => Some((p.z0, m.series_stiffness_n_m)),
            _ => None,
        };
        el.nonlinear.push(NonlinearPlaced {
            name: format!("{suspension} damper curve"),
            law: Nonlinear::DamperCurve {
                curve: curve.clone(),
                c0,
                series,
            },
            joint: joint.clone(),
            force_output: series.is_none().then(|| force_output.clone()),
        });
    }
    if let Some(stop) = stop {
        el.nonlinear.push(NonlinearPlaced {
            name: format!("{suspension} bump stop"),
            law: Nonlinear::BumpStop(stop),
            joint,
            force_output: Some(force_output),
        });
    }
}

/// The running gear's outputs: bogie bounce and pitch, wheelset bounce, suspension deflections
/// and forces, in that order.
pub fn outputs(
    gear: &RunningGear,
    susp: &Suspensions,
    el: &Elements,
    sizes: Sizes,
    out: &mut Vec<OutputDef>,
) {
    let n = sizes.n;
    for (bi, side) in SIDES.into_iter().enumerate() {
        let group = if bi == 0 {
            ChannelGroup::BogieFront
        } else {
            ChannelGroup::BogieRear
        };
        let (zb, pb) = gear.frames[bi];
        out.push(sizes.output(
            format!("bogie-{side}_bounce_m"),
            group,
            "bounce_m".into(),
            "m",
            Quantity::Body,
            |o| o.q = unit(zb, n),
        ));
        out.push(sizes.output(
            format!("bogie-{side}_pitch_rad"),
            group,
            "pitch_rad".into(),
            "rad",
            Quantity::Body,
            |o| o.q = unit(pb, n),
        ));
    }
    for (j, w) in gear.wheelsets.iter().enumerate() {
        if let Some(zw) = w {
            out.push(sizes.output(
                format!("wheelset-{}_bounce_m", j + 1),
                ChannelGroup::Wheelset,
                format!("{}_bounce_m", j + 1),
                "m",
                Quantity::Body,
                |o| o.q = unit(*zw, n),
            ));
        }
    }
    let suspension = |ids: &[usize], prefix: &str, field: &str, group, out: &mut Vec<OutputDef>| {
        out.push(sizes.output(
            format!("{prefix}_deflection_m"),
            group,
            format!("{field}_deflection_m"),
            "m",
            Quantity::Deflection,
            |o| el.deflection(ids[0], o),
        ));
        out.push(sizes.output(
            format!("{prefix}_force_n"),
            group,
            format!("{field}_force_n"),
            "N",
            Quantity::Force,
            |o| el.force(ids, o),
        ));
    };
    for (bi, side) in SIDES.into_iter().enumerate() {
        suspension(
            &susp.secondary[bi],
            &format!("secondary-{side}"),
            side,
            ChannelGroup::SuspensionSecondary,
            out,
        );
    }
    for (j, ids) in susp.primary.iter().enumerate() {
        suspension(
            ids,
            &format!("primary-{}", j + 1),
            &format!("{}", j + 1),
            ChannelGroup::SuspensionPrimary,
            out,
        );
    }
}
