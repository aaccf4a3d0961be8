//! `railride study`'s text table and plots.

use std::fmt::Write as _;
use std::path::Path;

use railride::Result;
use railride::io::plot::{Bar, plot_histogram, plot_scatter, plot_tornado};
use railride::sim::study::{Answer, StudyOutput};

/// The answers of `N_MV^Z` per variant, speed and position, then the sensitivities at the
/// first position.
pub fn table(r: &StudyOutput) -> String {
    let p = &r.plan;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "study {}: {} variant(s) × {} speed(s) × {} parameter sets (+{} one-at-a-time), {}; {} of {} runs failed",
        p.vehicle,
        p.variants.len(),
        p.speeds_kmh.len(),
        p.sets,
        p.oat_sets,
        serde_json::to_value(p.method)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default(),
        r.failed_runs,
        r.total_runs
    );
    for q in &p.parameters {
        let how = match &q.distribution {
            Some(d) => format!(
                "~ {d} ({} {}, seed {}{})",
                p.samples,
                p.design,
                p.seed,
                if p.sobol { ", Saltelli" } else { "" }
            ),
            None => format!("on a grid of {} values", q.values.len()),
        };
        let _ = writeln!(s, "  {} {how}", q.path);
    }
    if r.answers.is_empty() {
        s.push_str("(a shard: the answers come with `railride merge`)\n");
        return s;
    }
    let _ = writeln!(
        s,
        "\nN_MV^Z        {:<18} {:>6} {:<12} {:>7} {:>6} {:>7} {:>7} | {:>8} {:>17} {:>7} {:>9}",
        "variant",
        "km/h",
        "position",
        "mean",
        "sd",
        "P5",
        "P95",
        "benefit",
        "[P5, P95]",
        "%",
        "P(better)"
    );
    for a in r.answers.iter().filter(|a| a.index == "n_mvz") {
        let Some(v) = &a.value else {
            let _ = writeln!(
                s,
                "              {:<18} {:>6} {:<12} all sets failed",
                a.variant, a.speed_kmh, a.position
            );
            continue;
        };
        let _ = write!(
            s,
            "              {:<18} {:>6} {:<12} {:>7.3} {:>6.3} {:>7.3} {:>7.3}",
            a.variant, a.speed_kmh, a.position, v.mean, v.std, v.p5, v.p95
        );
        match (&a.benefit, &a.benefit_pct, a.probability_better) {
            (Some(b), Some(pc), Some(pb)) => {
                let range = format!("[{:.3}, {:.3}]", b.p5, b.p95);
                let _ = writeln!(
                    s,
                    " | {:>8.3} {range:>17} {:>6.1}% {:>9.3}",
                    b.mean, pc.mean, pb
                );
            }
            _ => s.push_str(" |\n"),
        }
    }
    sensitivities(r, &mut s);
    s
}

/// The sensitivities of `N_MV^Z` at the first position, per variant and speed.
fn sensitivities(r: &StudyOutput, s: &mut String) {
    let first = r
        .answers
        .first()
        .map(|a| a.position.clone())
        .unwrap_or_default();
    let _ = writeln!(
        *s,
        "\nsensitivity of N_MV^Z at {first} (SRC; Sobol' S1 and ST ± 95 % half-width):"
    );
    for a in r
        .answers
        .iter()
        .filter(|a| a.index == "n_mvz" && a.position == first)
    {
        let _ = writeln!(*s, "  {} at {} km/h", a.variant, a.speed_kmh);
        for (i, q) in a.sensitivity.iter().enumerate() {
            let _ = write!(*s, "    {:<44} index: {}", q.path, sens(q));
            if let Some(b) = a.benefit_sensitivity.get(i) {
                let _ = write!(*s, "   benefit: {}", sens(b));
            }
            s.push('\n');
        }
    }
}

fn sens(q: &railride::sim::study::Sensitivity) -> String {
    let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.3}"));
    let mut t = format!("SRC {:>6}", f(q.src));
    if q.st.is_some() {
        let _ = write!(
            t,
            "  S1 {} ± {}  ST {} ± {}",
            f(q.s1),
            f(q.s1_conf),
            f(q.st),
            f(q.st_conf)
        );
    }
    t
}

/// The answers plotted: `N_MV^Z` at the first position and the highest speed.
fn plotted(r: &StudyOutput, variant: &str) -> Option<Answer> {
    let speed = r.plan.speeds_kmh.iter().copied().fold(f64::NAN, f64::max);
    let first = r.answers.first()?.position.clone();
    r.answers
        .iter()
        .find(|a| {
            a.index == "n_mvz"
                && a.variant == variant
                && a.speed_kmh == speed
                && a.position == first
        })
        .cloned()
}

/// Writes the tornado chart, the scatter panels and the benefit histogram of each variant to
/// `dir`.
pub fn plots(dir: &Path, r: &StudyOutput) -> Result<()> {
    for (v, variant) in r.plan.variants.iter().enumerate() {
        let Some(a) = plotted(r, variant) else {
            continue;
        };
        let at = format!("{variant}, {} at {} km/h", a.position, a.speed_kmh);
        let bars: Vec<Bar> = a
            .oat
            .iter()
            .filter_map(|o| {
                Some(Bar {
                    label: o.path.clone(),
                    low: o.index[0]?,
                    high: o.index[1]?,
                    values: o.values,
                })
            })
            .collect();
        plot_tornado(
            &dir.join(format!("tornado-{variant}.svg")),
            &format!("N_MV^Z one at a time from P5 to P95: {at}"),
            "N_MV^Z",
            a.oat_median.unwrap_or(f64::NAN),
            &bars,
        )?;
        let runs: Vec<_> = r
            .runs
            .iter()
            .filter(|x| {
                x.set < r.plan.sets
                    && r.plan.variants.get(v) == Some(&x.variant)
                    && x.speed_kmh == a.speed_kmh
            })
            .filter_map(|x| Some((x.set, x.positions.first()?.n_mvz)))
            .collect();
        let panels: Vec<(String, Vec<(f64, f64)>)> = r
            .plan
            .parameters
            .iter()
            .enumerate()
            .map(|(i, q)| {
                (
                    q.path.clone(),
                    runs.iter().map(|&(s, y)| (r.sets[s][i], y)).collect(),
                )
            })
            .collect();
        plot_scatter(
            &dir.join(format!("scatter-{variant}.svg")),
            &format!("N_MV^Z against each parameter: {at}"),
            "N_MV^Z",
            &panels,
        )?;
        if variant != "base" && r.plan.variants.iter().any(|x| x == "base") {
            let base: std::collections::HashMap<usize, f64> = r
                .runs
                .iter()
                .filter(|x| {
                    x.set < r.plan.sets && x.variant == "base" && x.speed_kmh == a.speed_kmh
                })
                .filter_map(|x| Some((x.set, x.positions.first()?.n_mvz)))
                .collect();
            let benefit: Vec<f64> = runs
                .iter()
                .filter_map(|(s, y)| Some(base.get(s)? - y))
                .collect();
            plot_histogram(
                &dir.join(format!("benefit-{variant}.svg")),
                &format!(
                    "benefit of {variant} against base, N_MV^Z (base − variant): {} at {} km/h",
                    a.position, a.speed_kmh
                ),
                "N_MV^Z benefit (positive: better)",
                &benefit,
            )?;
        }
    }
    Ok(())
}
