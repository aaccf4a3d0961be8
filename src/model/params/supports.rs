//! Supports (bogies or ground springs) and comfort positions.

use super::check::Check;
use super::{BogieParams, GroundSpring, Supports};
use crate::error::Result;
use crate::model::elements::AirSpring;
use crate::model::spec::{BogiesSpec, VehicleSpec};

/// The supports of `spec` with `bogies` (the file's `[bogies]` with a variant's overrides
/// applied); `bogies_field` names the block in errors (`bogies` or `variant[i].bogies`).
pub(super) fn supports(
    spec: &VehicleSpec,
    bogies_spec: Option<&BogiesSpec>,
    bogies_field: &str,
    length: f64,
    check: &Check<'_>,
) -> Result<Supports> {
    match (bogies_spec, spec.ground_spring.is_empty()) {
        (Some(_), false) => Err(check
            .err(
                "ground_spring",
                "[[ground_spring]]",
                "give [bogies] or [[ground_spring]], not both",
            )
            .into()),
        (None, true) => Err(check
            .err(
                "bogies",
                "missing",
                "the carbody needs supports: [bogies] or [[ground_spring]]",
            )
            .into()),
        (Some(b), true) => Ok(Supports::Bogies(bogies(b, bogies_field, length, check)?)),
        (None, false) => {
            check.count(
                "ground_spring",
                spec.ground_spring.len(),
                1,
                super::check::MAX_LIST,
            )?;
            let mut springs = Vec::new();
            for (i, g) in spec.ground_spring.iter().enumerate() {
                let f = |n: &str| format!("ground_spring[{i}].{n}");
                springs.push(GroundSpring {
                    x_m: check.on_body(&f("x_m"), g.x_m, length)?,
                    stiffness_n_m: check.positive(&f("stiffness_n_m"), g.stiffness_n_m)?,
                    loss_factor: check
                        .non_negative(&f("loss_factor"), g.loss_factor.unwrap_or(0.0))?,
                    damping_n_s_m: check
                        .non_negative(&f("damping_n_s_m"), g.damping_n_s_m.unwrap_or(0.0))?,
                });
            }
            Ok(Supports::Ground(springs))
        }
    }
}

fn bogies(b: &BogiesSpec, prefix: &str, length: f64, check: &Check<'_>) -> Result<BogieParams> {
    let f = |n: &str| format!("{prefix}.{n}");
    let pivot = check.positive(&f("pivot_distance_m"), b.pivot_distance_m)?;
    if pivot > length {
        return Err(check
            .err(
                &f("pivot_distance_m"),
                pivot,
                &format!("pivots must lie on the carbody: <= L = {length}"),
            )
            .into());
    }
    let elastic = match (b.wheelset_mass_kg, b.contact_stiffness_n_m) {
        (None, None) => None,
        (Some(m), Some(k)) => Some((
            check.positive(&f("wheelset_mass_kg"), m)?,
            check.positive(&f("contact_stiffness_n_m"), k)?,
        )),
        (Some(_), None) => {
            return Err(check
                .err(
                    &f("contact_stiffness_n_m"),
                    "missing",
                    "needed with wheelset_mass_kg (elastic contact)",
                )
                .into());
        }
        (None, Some(_)) => {
            return Err(check
                .err(
                    &f("wheelset_mass_kg"),
                    "missing",
                    "needed with contact_stiffness_n_m (elastic contact)",
                )
                .into());
        }
    };
    let air_spring = match &b.secondary_air_spring {
        Some(a) => Some(AirSpring {
            stiffness_n_m: check
                .positive(&f("secondary_air_spring.stiffness_n_m"), a.stiffness_n_m)?,
            reservoir_stiffness_n_m: check.positive(
                &f("secondary_air_spring.reservoir_stiffness_n_m"),
                a.reservoir_stiffness_n_m,
            )?,
            orifice_damping_n_s_m: check.positive(
                &f("secondary_air_spring.orifice_damping_n_s_m"),
                a.orifice_damping_n_s_m,
            )?,
        }),
        None => None,
    };
    let k_secondary = match (b.secondary_stiffness_n_m, &air_spring) {
        (Some(k), None) => check.positive(&f("secondary_stiffness_n_m"), k)?,
        (None, Some(a)) => a.stiffness_n_m,
        (Some(k), Some(_)) => {
            return Err(check
                .err(
                    &f("secondary_stiffness_n_m"),
                    k,
                    "give secondary_stiffness_n_m or [bogies.secondary_air_spring], not both (the air spring replaces the coil spring)",
                )
                .into());
        }
        (None, None) => {
            return Err(check
                .err(
                    &f("secondary_stiffness_n_m"),
                    "missing",
                    "missing field: give secondary_stiffness_n_m or [bogies.secondary_air_spring]",
                )
                .into());
        }
    };
    let c_secondary =
        check.non_negative(&f("secondary_damping_n_s_m"), b.secondary_damping_n_s_m)?;
    let c_primary = check.non_negative(&f("primary_damping_n_s_m"), b.primary_damping_n_s_m)?;
    let series = |name: &str, v: Option<f64>, c: f64| -> Result<Option<f64>> {
        let Some(k) = v else { return Ok(None) };
        let k = check.positive(&f(name), k)?;
        if c == 0.0 {
            return Err(check
                .err(
                    &f(name),
                    k,
                    "a series stiffness needs a damper: its damping is 0",
                )
                .into());
        }
        Ok(Some(k))
    };
    Ok(BogieParams {
        half_pivot_m: pivot / 2.0,
        half_wheelbase_m: check.positive(&f("wheelbase_m"), b.wheelbase_m)? / 2.0,
        frame_mass_kg: check.positive(&f("frame_mass_kg"), b.frame_mass_kg)?,
        frame_pitch_inertia_kg_m2: check
            .positive(&f("frame_pitch_inertia_kg_m2"), b.frame_pitch_inertia_kg_m2)?,
        k_secondary,
        air_spring,
        secondary_damper_series_stiffness_n_m: series(
            "secondary_damper_series_stiffness_n_m",
            b.secondary_damper_series_stiffness_n_m,
            c_secondary,
        )?,
        c_secondary,
        k_primary: check.positive(&f("primary_stiffness_n_m"), b.primary_stiffness_n_m)?,
        primary_damper_series_stiffness_n_m: series(
            "primary_damper_series_stiffness_n_m",
            b.primary_damper_series_stiffness_n_m,
            c_primary,
        )?,
        c_primary,
        elastic_wheelset: elastic,
    })
}

pub(super) fn positions(
    spec: &VehicleSpec,
    supports: &Supports,
    length: f64,
    check: &Check<'_>,
) -> Result<Vec<crate::model::Position>> {
    use crate::model::Position;
    check.count(
        "position",
        spec.position.len(),
        0,
        super::check::MAX_POSITIONS - 3,
    )?;
    let mut out = vec![Position {
        name: "centre".into(),
        x_m: length / 2.0,
    }];
    if let Supports::Bogies(b) = supports {
        out.push(Position {
            name: "front-bogie".into(),
            x_m: length / 2.0 - b.half_pivot_m,
        });
        out.push(Position {
            name: "rear-bogie".into(),
            x_m: length / 2.0 + b.half_pivot_m,
        });
    }
    for (i, p) in spec.position.iter().enumerate() {
        let name_ok = !p.name.is_empty()
            && p.name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
        if !name_ok {
            return Err(check
                .err(
                    &format!("position[{i}].name"),
                    format!("{:?}", p.name),
                    "must be non-empty, letters, digits, `-` or `_`",
                )
                .into());
        }
        if out.iter().any(|q| q.name == p.name) {
            return Err(check
                .err(
                    &format!("position[{i}].name"),
                    &p.name,
                    "must be unique (centre, front-bogie, rear-bogie are defaults)",
                )
                .into());
        }
        let x = check.on_body(&format!("position[{i}].x_m"), p.x_m, length)?;
        out.push(Position {
            name: p.name.clone(),
            x_m: x,
        });
    }
    Ok(out)
}
