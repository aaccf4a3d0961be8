//! The `[[element]]` list placed in the system: each element's ends are points of bodies (or
//! the ground, or the track under a wheelset rigid on it), its deflection `δ = w_from − w_to`,
//! its node coordinates registered with the bodies' coordinates, and its outputs (deflection
//! and force).

use nalgebra::DVector;

use super::bogies::RunningGear;
use super::equipment::Item;
use super::registry::{Registry, unit};
use super::{Elements, NonlinearPlaced, Sizes};
use crate::model::elements::Joint;
use crate::model::params::{ElementParams, End, EquipmentParams, Supports};
use crate::model::system::{ChannelGroup, Coordinate, ModeClass, OutputDef, Quantity};

/// The bodies an element's ends can name.
pub struct Bodies<'a> {
    /// Bogie frames and wheelsets (a running vehicle).
    pub running: Option<&'a RunningGear>,
    /// The supports (bogie geometry).
    pub supports: &'a Supports,
    /// Equipment coordinates.
    pub items: &'a [Item],
    /// Equipment parameters (centres of mass).
    pub equipment: &'a [EquipmentParams],
    /// Carbody length, m.
    pub length: f64,
    /// Track inputs.
    pub nw: usize,
}

/// Registers the node coordinates of the list's elements (after every body's); returns the
/// first node coordinate of each element (0 for an element without nodes).
pub fn add_nodes(reg: &mut Registry, list: &[ElementParams]) -> Vec<usize> {
    list.iter()
        .map(|e| {
            let mut q0 = 0;
            for k in 0..e.element.node_coordinates() {
                let i = reg.add(
                    Coordinate::ElementNode {
                        name: e.name.clone(),
                    },
                    ModeClass::ElementNode {
                        name: e.name.clone(),
                    },
                    None,
                );
                if k == 0 {
                    q0 = i;
                }
            }
            q0
        })
        .collect()
}

/// The displacement of `end` at `x` as coefficients on the coordinates, and the track input
/// it follows (a wheelset rigid on the track).
fn point(
    end: &End,
    x: Option<f64>,
    b: &Bodies<'_>,
    carbody_point: &dyn Fn(f64) -> DVector<f64>,
    n: usize,
) -> (DVector<f64>, Option<usize>) {
    match end {
        End::Carbody => (carbody_point(x.unwrap_or(b.length / 2.0)), None),
        End::Ground => (DVector::zeros(n), None),
        End::Bogie(i) => {
            let (Some(gear), Supports::Bogies(p)) = (b.running, b.supports) else {
                unreachable!("validated: a bogie end needs bogies")
            };
            let pivot = b.length / 2.0
                + if *i == 0 {
                    -p.half_pivot_m
                } else {
                    p.half_pivot_m
                };
            let (z, pitch) = gear.frames[*i];
            (
                unit(z, n) + unit(pitch, n) * (x.unwrap_or(pivot) - pivot),
                None,
            )
        }
        End::Wheelset(j) => {
            let gear = b.running.expect("validated: a wheelset end needs bogies");
            match gear.wheelsets[*j] {
                Some(zw) => (unit(zw, n), None),
                None => (DVector::zeros(n), Some(*j)),
            }
        }
        End::Equipment(name) => {
            let (item, e) = b
                .items
                .iter()
                .zip(b.equipment)
                .find(|(i, _)| &i.name == name)
                .expect("validated: the equipment exists");
            let mut a = unit(item.bounce, n);
            if let Some(p) = item.pitch {
                a[p] += x.unwrap_or(e.x_m) - e.x_m;
            }
            (a, None)
        }
    }
}

/// Places the list's elements; returns the element index of each.
pub fn add_elements(
    el: &mut Elements,
    b: &Bodies<'_>,
    list: &[ElementParams],
    nodes: &[usize],
    carbody_point: &dyn Fn(f64) -> DVector<f64>,
    n: usize,
) -> Vec<usize> {
    list.iter()
        .zip(nodes)
        .map(|(e, &q0)| {
            let (a_from, t_from) = point(&e.from, e.x_m, b, carbody_point, n);
            let (a_to, t_to) = point(&e.to, e.x_m, b, carbody_point, n);
            let a0 = if t_from.is_some() || t_to.is_some() {
                let mut a0 = DVector::zeros(b.nw);
                if let Some(j) = t_from {
                    a0[j] += 1.0;
                }
                if let Some(j) = t_to {
                    a0[j] -= 1.0;
                }
                a0
            } else {
                DVector::zeros(0)
            };
            let joint = Joint {
                a: a_from - a_to,
                a0,
            };
            let id = el.push_at(
                format!("element-{}", e.name),
                e.element.clone(),
                joint.clone(),
                q0,
            );
            // A non-linear type's law: the time integration's force input, added to the
            // element's force output.
            if let Some(law) = e.element.law(el.placed[id].at) {
                el.nonlinear.push(NonlinearPlaced {
                    name: e.name.clone(),
                    law,
                    joint,
                    force_output: Some(format!("element-{}_force_n", e.name)),
                });
            }
            id
        })
        .collect()
}

/// Each element's deflection and force.
pub fn outputs(
    list: &[ElementParams],
    ids: &[usize],
    el: &Elements,
    sizes: Sizes,
    out: &mut Vec<OutputDef>,
) {
    for (e, &id) in list.iter().zip(ids) {
        let name = &e.name;
        out.push(sizes.output(
            format!("element-{name}_deflection_m"),
            ChannelGroup::Element,
            format!("{name}_deflection_m"),
            "m",
            Quantity::Deflection,
            |o| el.deflection(id, o),
        ));
        out.push(sizes.output(
            format!("element-{name}_force_n"),
            ChannelGroup::Element,
            format!("{name}_force_n"),
            "N",
            Quantity::Force,
            |o| el.force(&[id], o),
        ));
    }
}
