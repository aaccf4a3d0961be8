//! Joining sweep shards, checked by the content hashes of their inputs (`sim::fingerprint`).
//!
//! A shard output is read from a file someone may have edited, truncated or taken from another
//! sweep. [`merge`] trusts nothing in it: every shard must carry the same plan (including the
//! SHA-256 of the vehicle file, the track file and the options), a valid `K/N` split of the
//! same `N`, a `total_runs` equal to the plan's speeds × variants × seeds, and exactly the runs
//! of its slice, each matching the plan's variant, speed and seed at its index. Together the
//! shards must cover every run once.
//!
//! The results themselves are checked twice: each shard carries the SHA-256 of its results
//! ([`results_hash`]), which must match what it holds (an edited number, a renamed or dropped
//! position is refused), and every number must be plausible: finite, non-negative where it
//! is a magnitude (rms values, `N_MV^Z`, `Wz`, `a_w`), `N_MV^Z = 6·a_ZP95` exactly as computed,
//! and the positions (names and `x`) the same in every run. The digest is a check against
//! accidents and casual edits, not a signature. The merged runs are in run-index order,
//! whatever the order of the files (a `shard-*.json` glob sorts `shard-10` before `shard-2`),
//! so the merge reproduces the unsharded result bit for bit.

use crate::error::{Invalid, Result};
use crate::sim::limits::MAX_SWEEP_RUNS;
use crate::sim::sweep::{
    Method, SweepOutput, SweepPlan, SweepRun, compare, options_hash, results_hash, sealed,
};

/// The results must be what a sweep computes: finite magnitudes ≥ 0, `N_MV^Z = 6·a_ZP95`, the
/// same positions in every run of a variant (`positions` holds the first one's, once seen), the run's bending
/// frequency that of its variant.
fn check_plausible(
    name: &str,
    r: &SweepRun,
    bending: Option<f64>,
    positions: &mut Option<Vec<(String, f64)>>,
) -> Result<()> {
    let bad = |field: String, value: &dyn std::fmt::Display, rule: &str| -> Result<()> {
        Err(Invalid::new(name, field, value, rule).into())
    };
    for (j, p) in r.positions.iter().enumerate() {
        let f = |k: &str| format!("runs[run {}].positions[{j}].{k}", r.run);
        for (k, v) in [
            ("rms_m_s2", p.rms_m_s2),
            ("rms_wb_m_s2", p.rms_wb_m_s2),
            ("n_mvz", p.n_mvz),
            ("a_zp95_wb_m_s2", p.a_zp95_wb_m_s2),
            ("wz", p.wz),
            ("a_w_iso", p.a_w_iso),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(
                    f(k),
                    &v,
                    "must be a finite number ≥ 0 (a magnitude): the shard was edited or corrupted",
                );
            }
        }
        if p.n_mvz.to_bits() != (6.0 * p.a_zp95_wb_m_s2).to_bits() {
            return bad(
                f("n_mvz"),
                &p.n_mvz,
                "must equal 6·a_zp95_wb_m_s2 (EN 12299), as the sweep computes it: the shard was edited",
            );
        }
        if !p.x_m.is_finite() {
            return bad(f("x_m"), &p.x_m, "must be a finite position");
        }
    }
    let here: Vec<(String, f64)> = r
        .positions
        .iter()
        .map(|p| (p.name.clone(), p.x_m))
        .collect();
    match positions {
        None => *positions = Some(here),
        Some(first) if *first != here => {
            let shown = |v: &[(String, f64)]| {
                v.iter()
                    .map(|(n, x)| format!("{n} at {x} m"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            return bad(
                format!("runs[run {}].positions", r.run),
                &shown(&here),
                &format!(
                    "every run of a variant has the same comfort positions ({}): a position was renamed, moved or dropped",
                    shown(first)
                ),
            );
        }
        Some(_) => {}
    }
    if r.carbody_first_bending_hz.map(f64::to_bits) != bending.map(f64::to_bits) {
        return bad(
            format!("runs[run {}].carbody_first_bending_hz", r.run),
            &format!("{:?}", r.carbody_first_bending_hz),
            "must equal the shard's bending_hz of the run's variant",
        );
    }
    Ok(())
}

/// Joins shard outputs (each named by its file) into the unsharded result.
pub fn merge(parts: Vec<(String, SweepOutput)>) -> Result<SweepOutput> {
    let Some((first_name, first)) = parts.first() else {
        return Err(Invalid::option("files", "none", "needs at least one shard output").into());
    };
    check_plan(first_name, first)?;
    let total = first.total_runs;
    let n = first.shard.map(|s| s.n);
    let mut seen = vec![false; total];
    let mut runs = Vec::with_capacity(total);
    // The positions of each variant's first run seen.
    let mut positions = vec![None; first.plan.variants.len()];
    for (name, part) in &parts {
        let bad = |field: &str, value: &dyn std::fmt::Display, rule: String| {
            Err(Invalid::new(name.clone(), field, value, rule).into())
        };
        check_plan(name, part)?;
        if part.plan != first.plan || part.total_runs != total {
            let what = if part.plan.inputs != first.plan.inputs {
                "its vehicle file, track file or options differ (content hashes)"
            } else {
                "its plan differs"
            };
            return bad(
                "plan",
                &"differs",
                format!("shards of different sweeps cannot be merged: {what} from {first_name}"),
            );
        }
        let Some(shard) = part.shard else {
            return bad(
                "shard",
                &"none",
                "is a whole sweep, not a shard".to_string(),
            );
        };
        shard.validate(name)?;
        if Some(shard.n) != n {
            return bad(
                "shard",
                &format!("{}/{}", shard.k, shard.n),
                format!("all shards must split the sweep the same way (as {first_name})"),
            );
        }
        if part.steppers != first.steppers {
            return bad(
                "steppers",
                &"differs",
                format!("must equal that of {first_name} (same vehicle, variants and sample rate)"),
            );
        }
        if part.bending_hz != first.bending_hz {
            return bad(
                "bending_hz",
                &"differs",
                format!("must equal that of {first_name} (same vehicle and variants)"),
            );
        }
        let range = shard.range(total);
        if part.runs.len() != range.len() {
            return bad(
                "runs",
                &format!("{} runs", part.runs.len()),
                format!(
                    "shard {}/{} must hold runs {}…{} ({} runs): a run is missing or extra",
                    shard.k,
                    shard.n,
                    range.start,
                    range.end.saturating_sub(1),
                    range.len()
                ),
            );
        }
        for (r, expected) in part.runs.iter().zip(range.clone()) {
            if r.run != expected {
                return bad(
                    &format!("runs[{}].run", expected - range.start),
                    &r.run,
                    format!(
                        "must be {expected}: shard {}/{} holds runs {}…{} in order",
                        shard.k,
                        shard.n,
                        range.start,
                        range.end.saturating_sub(1)
                    ),
                );
            }
            check_run_matches_plan(name, &first.plan, r)?;
            if seen[expected] {
                return bad(
                    "shard",
                    &format!("{}/{}", shard.k, shard.n),
                    "is given twice".to_string(),
                );
            }
            seen[expected] = true;
        }
        // The shard is the right slice of the right sweep: now its numbers.
        if part.results_sha256.is_empty() {
            return bad(
                "results_sha256",
                &"missing",
                "a shard must carry the digest of its results: write it with this version of `railride sweep --shard K/N --output FILE`".to_string(),
            );
        }
        let digest = results_hash(part);
        if part.results_sha256 != digest {
            return bad(
                "results_sha256",
                &part.results_sha256,
                format!(
                    "does not match the shard's results (their SHA-256 is {digest}): the file was edited or corrupted; re-run the shard"
                ),
            );
        }
        for r in &part.runs {
            let variant = first
                .plan
                .variants
                .iter()
                .position(|v| *v == r.variant)
                .unwrap_or(0);
            check_plausible(
                name,
                r,
                first.bending_hz.get(variant).copied().flatten(),
                &mut positions[variant],
            )?;
        }
        runs.extend(part.runs.iter().cloned());
    }
    if let Some(missing) = seen.iter().position(|s| !s) {
        let k_missing = (1..=n.unwrap_or(1))
            .find(|&k| {
                crate::sim::sweep::Shard {
                    k,
                    n: n.unwrap_or(1),
                }
                .range(total)
                .contains(&missing)
            })
            .unwrap_or(0);
        return Err(Invalid::option(
            "files",
            format!("run {missing}"),
            format!(
                "is in no shard given: shard {k_missing}/{} is missing (give every shard K/N of the sweep)",
                n.unwrap_or(1)
            ),
        )
        .into());
    }
    // Run order, whatever the order of the files.
    runs.sort_by_key(|r| r.run);
    let comparison = compare(&first.plan, &runs);
    Ok(sealed(SweepOutput {
        plan: first.plan.clone(),
        shard: None,
        total_runs: total,
        bending_hz: first.bending_hz.clone(),
        steppers: first.steppers.clone(),
        runs,
        comparison,
        results_sha256: String::new(),
    }))
}

/// A shard's plan must be a plan a sweep could have written: sizes within the budget,
/// `total_runs` equal to their product, the options hash matching the options.
fn check_plan(name: &str, part: &SweepOutput) -> Result<()> {
    let plan = &part.plan;
    let bad = |field: &str, value: &dyn std::fmt::Display, rule: String| -> Result<()> {
        Err(Invalid::new(name, field, value, rule).into())
    };
    let expected = plan
        .speeds_kmh
        .len()
        .saturating_mul(plan.variants.len())
        .saturating_mul(plan.seeds.len());
    if expected == 0 || expected > MAX_SWEEP_RUNS {
        return bad(
            "plan",
            &format!("{expected} runs"),
            format!("a sweep has between 1 and {MAX_SWEEP_RUNS} runs"),
        );
    }
    if part.total_runs != expected {
        return bad(
            "total_runs",
            &part.total_runs,
            format!(
                "must be speeds × variants × seeds = {} × {} × {} = {expected}",
                plan.speeds_kmh.len(),
                plan.variants.len(),
                plan.seeds.len()
            ),
        );
    }
    if plan.inputs.options_sha256 != options_hash(plan) {
        return bad(
            "plan.inputs.options_sha256",
            &plan.inputs.options_sha256,
            "does not match the plan's options: the file was edited".to_string(),
        );
    }
    if part.bending_hz.len() != plan.variants.len() {
        return bad(
            "bending_hz",
            &format!("{} values", part.bending_hz.len()),
            format!("must have one per variant ({})", plan.variants.len()),
        );
    }
    Ok(())
}

/// A run must be the run its index names in the plan: variant, speed and seed.
fn check_run_matches_plan(name: &str, plan: &SweepPlan, r: &SweepRun) -> Result<()> {
    let per_variant = plan.speeds_kmh.len() * plan.seeds.len();
    let (v, rest) = (r.run / per_variant, r.run % per_variant);
    let (s, k) = (rest / plan.seeds.len(), rest % plan.seeds.len());
    let seed = match plan.method {
        Method::Time => Some(plan.seeds[k]),
        Method::Spectral => None,
    };
    let seed_text = |s: Option<u64>| s.map_or("none (spectral)".to_string(), |s| s.to_string());
    if r.variant != plan.variants[v]
        || r.speed_kmh.to_bits() != plan.speeds_kmh[s].to_bits()
        || r.seed != seed
        || r.method != plan.method
        || r.vehicle != plan.vehicle
        || r.track != plan.track
    {
        return Err(Invalid::new(
            name,
            format!("run {}", r.run),
            format!(
                "{} at {} km/h seed {}",
                r.variant,
                r.speed_kmh,
                seed_text(r.seed)
            ),
            format!(
                "must be variant {} at {} km/h seed {} ({}, {}), as the plan orders the runs",
                plan.variants[v],
                plan.speeds_kmh[s],
                seed_text(seed),
                method_name(plan.method),
                plan.track
            ),
        )
        .into());
    }
    Ok(())
}

fn method_name(m: Method) -> &'static str {
    match m {
        Method::Time => "time",
        Method::Spectral => "spectral",
    }
}
