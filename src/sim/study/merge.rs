//! Joining study shards into the unsharded study, trusting nothing in them (as the sweep's
//! merge, [`crate::sim::merge`]): the same plan and inputs in every shard, a valid `K/N` split
//! covering every run once, each shard's results digest, every run where the plan puts it,
//! sets as the plan draws them, indices finite and non-negative. The merged output equals the
//! unsharded study bit for bit (answers recomputed from all runs).

use super::answer::answers;
use super::plan::StudyPlan;
use super::plan::sets;
use super::run::{StudyOutput, options_hash, results_hash, sealed};
use crate::error::{Invalid, Result};
use crate::sim::sweep::Shard;

/// Merges study shard outputs (each with the name of the file it came from).
pub fn merge(mut parts: Vec<(String, StudyOutput)>) -> Result<StudyOutput> {
    let Some((first_name, first)) = parts.first() else {
        return Err(Invalid::option("shards", 0, "give at least one study shard").into());
    };
    let plan = first.plan.clone();
    let first_name = first_name.clone();
    if options_hash(&plan) != plan.inputs.options_sha256 {
        return Err(Invalid::new(
            first_name,
            "plan.inputs.options_sha256",
            &plan.inputs.options_sha256,
            "does not match the plan (edited?)",
        )
        .into());
    }
    let drawn = sets(&plan)?;
    let total = plan.total_runs();
    let mut n = None;
    for (name, p) in &parts {
        let shard = check_part(name, p, &plan, &drawn, &first_name)?;
        if *n.get_or_insert(shard.n) != shard.n {
            return Err(Invalid::new(
                name,
                "shard",
                format!("{}/{}", shard.k, shard.n),
                "splits the study into another number of shards",
            )
            .into());
        }
    }
    parts.sort_by_key(|(_, p)| p.shard.map_or(0, |s| s.k));
    let ks: Vec<usize> = parts
        .iter()
        .filter_map(|(_, p)| p.shard.map(|s| s.k))
        .collect();
    let n = n.unwrap_or(1);
    if ks != (1..=n).collect::<Vec<_>>() {
        return Err(Invalid::option(
            "shards",
            format!("{ks:?}"),
            format!("must be shards 1 to {n}, each once"),
        )
        .into());
    }
    let runs: Vec<_> = parts.into_iter().flat_map(|(_, p)| p.runs).collect();
    let failed_runs = runs.iter().filter(|r| r.error.is_some()).count();
    let answers = answers(&plan, &drawn, &runs)?;
    Ok(sealed(StudyOutput {
        kind: "study".into(),
        plan,
        shard: None,
        total_runs: total,
        sets: drawn,
        runs,
        failed_runs,
        answers,
        results_sha256: String::new(),
    }))
}

/// Checks one shard against the plan; returns its split.
fn check_part(
    name: &str,
    p: &StudyOutput,
    plan: &StudyPlan,
    drawn: &[Vec<f64>],
    first_name: &str,
) -> Result<Shard> {
    let total = plan.total_runs();
    let bad = |field: &str, value: &dyn std::fmt::Display, rule: &str| -> crate::Error {
        Invalid::new(name, field, value, rule).into()
    };
    if p.kind != "study" {
        return Err(bad("kind", &p.kind, "is not a study output"));
    }
    if results_hash(p) != p.results_sha256 {
        return Err(bad(
            "results_sha256",
            &p.results_sha256,
            "does not match the results (edited or truncated?)",
        ));
    }
    if p.plan != *plan {
        return Err(bad(
            "plan",
            &"…",
            &format!("differs from {first_name}'s: shards of another study"),
        ));
    }
    let Some(shard) = p.shard else {
        return Err(bad("shard", &"null", "is a whole study, not a shard"));
    };
    shard.validate(name)?;
    if p.total_runs != total || p.sets != drawn {
        return Err(bad(
            "total_runs",
            &p.total_runs,
            "or the sets differ from what the plan draws",
        ));
    }
    let range = shard.range(total);
    if p.runs.len() != range.len() {
        return Err(bad(
            "runs",
            &p.runs.len(),
            &format!("shard {}/{} holds {} runs", shard.k, shard.n, range.len()),
        ));
    }
    for (r, i) in p.runs.iter().zip(range) {
        let (set, v, sp, seed) = plan.key(i);
        if r.run != i
            || r.set != set
            || r.variant != plan.variants[v]
            || r.speed_kmh != plan.speeds_kmh[sp]
            || r.seed != plan.seeds.get(seed).copied()
        {
            return Err(bad(
                &format!("runs[run {i}]"),
                &r.run,
                "is not the run the plan puts there",
            ));
        }
        for (j, q) in r.positions.iter().enumerate() {
            for (k, x) in [
                ("n_mvz", q.n_mvz),
                ("rms_wb_m_s2", q.rms_wb_m_s2),
                ("wz", q.wz),
                ("a_w_iso", q.a_w_iso),
            ] {
                if !(x.is_finite() && x >= 0.0) {
                    return Err(bad(
                        &format!("runs[run {i}].positions[{j}].{k}"),
                        &x,
                        "must be finite and ≥ 0",
                    ));
                }
            }
        }
    }
    Ok(shard)
}
