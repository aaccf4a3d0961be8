//! `railride identify`: model updating from a test.

use std::path::PathBuf;

use railride::Result;
use railride::identify::lm::LmOptions;
use railride::identify::targets::{FreeSpec, Targets};
use railride::identify::{Report, TargetReport, identify, output};

use super::{Out, emit, emit_json, output_option};

/// Options of `railride identify`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file.
    pub vehicle: PathBuf,
    /// Targets file (TOML): the measured modes and FRFs, with uncertainties and variants, and
    /// optionally `[[free]]` parameters.
    pub targets: PathBuf,
    /// Free a parameter path, with optional bounds (`PATH`, `PATH=LO:HI`, `PATH=:HI`); adds to
    /// the targets file's `[[free]]`, or replaces its entry of the same path. Repeatable.
    #[arg(long, value_name = "PATH[=LO:HI]", allow_hyphen_values = true)]
    pub free: Vec<String>,
    /// A second targets file evaluated on the updated model without being fitted.
    #[arg(long, value_name = "TARGETS.toml")]
    pub validate: Option<PathBuf>,
    /// Write the updated vehicle file here.
    #[arg(long, value_name = "VEHICLE.toml")]
    pub output: Option<PathBuf>,
}

/// Runs the command.
pub fn run(args: &Args, json: bool, out: Out<'_>) -> Result<()> {
    let flags = args
        .free
        .iter()
        .map(|f| FreeSpec::parse_flag(f))
        .collect::<Result<Vec<_>>>()?;
    let mut inputs = super::vehicle_files(&args.vehicle);
    inputs.push(args.targets.clone());
    inputs.extend(args.validate.clone());
    super::check_paths(&[("--output", args.output.as_deref())], &inputs)?;
    let targets = Targets::read(&args.targets)?;
    let validate = args.validate.as_deref().map(Targets::read).transpose()?;
    let id = identify(
        &args.vehicle,
        &targets,
        &flags,
        validate.as_ref(),
        &LmOptions::default(),
    )?;
    if let Some(path) = &args.output {
        let text = output::updated_vehicle(&id)?;
        output_option(
            railride::io::atomic::write_atomic(path, text.as_bytes()),
            "--output",
        )?;
    }
    if json {
        return emit_json(
            out,
            &serde_json::to_value(&id.report).expect("report serialises"),
        );
    }
    emit(out, &text_report(&id.report))
}

fn g(v: f64) -> String {
    output::g(v)
}

fn target_lines(s: &mut String, rows: &[TargetReport]) {
    s.push_str(&format!(
        "  {:<28} {:<8} {:<18} {:>11} {:>10} {:>11} {:>11} {:>8}\n",
        "target", "variant", "quantity", "measured", "sigma", "model was", "model", "residual"
    ));
    let mut i = 0;
    while i < rows.len() {
        let t = &rows[i];
        let n = rows[i..].iter().take_while(|u| u.field == t.field).count();
        let name = railride::error::shorten(&t.name, 28);
        if t.kind == "frf_curve" {
            let group = &rows[i..i + n];
            let rms = |f: fn(&TargetReport) -> f64| {
                (group.iter().map(|u| f(u).powi(2)).sum::<f64>() / n as f64).sqrt()
            };
            s.push_str(&format!(
                "  {:<28} {:<8} {:<18} {:>11} {:>10} {:>11} {:>11} {:>8}\n",
                name,
                t.variant,
                format!("curve, {n} values"),
                "",
                "",
                format!("rms {:.3}", rms(|u| u.residual_start)),
                "",
                format!("{:.3}", rms(|u| u.residual)),
            ));
        } else {
            for u in &rows[i..i + n] {
                s.push_str(&format!(
                    "  {:<28} {:<8} {:<18} {:>11} {:>10} {:>11} {:>11} {:>+8.3}\n",
                    name,
                    u.variant,
                    u.quantity,
                    g(u.measured),
                    g(u.sigma),
                    g(u.model_start),
                    g(u.model),
                    u.residual
                ));
                if let Some(m) = &u.mode {
                    let mac = u.mac.map(|m| format!(", MAC {m:.3}")).unwrap_or_default();
                    s.push_str(&format!("  {:<28} matched {m}{mac}\n", ""));
                }
            }
        }
        i += n;
    }
}

/// The human report.
fn text_report(r: &Report) -> String {
    let mut s = format!("identify {} from {}\n", r.vehicle, r.targets_file);
    if let Some(d) = &r.description {
        s.push_str(&format!("  {d}\n"));
    }
    s.push_str(&format!(
        "\nparameters ({} iterations, {} model evaluations, stop: {})\n",
        r.iterations,
        r.evaluations,
        serde_json::to_value(r.stop)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default()
    ));
    s.push_str(&format!(
        "  {:<40} {:>12} {:>12} {:>9} {:>12} {:>25}  unit\n",
        "path", "file value", "identified", "change", "std error", "95 % interval"
    ));
    for p in &r.parameters {
        let (se, iv) = match (p.standard_error, p.interval95) {
            (Some(se), Some([a, b])) => (g(se), format!("[{}, {}]", g(a), g(b))),
            _ => ("-".into(), "-".into()),
        };
        s.push_str(&format!(
            "  {:<40} {:>12} {:>12} {:>8.2}% {:>12} {:>25}  {}\n",
            railride::error::shorten(&p.path, 40),
            g(p.start),
            g(p.value),
            p.change_percent,
            se,
            iv,
            p.unit
        ));
    }
    if !r.derived.is_empty() {
        s.push_str("\nderived (not parameters themselves)\n");
        for d in &r.derived {
            s.push_str(&format!(
                "  {:<40} {:>12} {:>12} {:>8.2}%  {} (variant {})\n",
                d.quantity,
                g(d.start),
                g(d.value),
                100.0 * (d.value - d.start) / d.start,
                d.unit,
                d.variant
            ));
        }
    }
    if let Some(c) = &r.statistics.correlation
        && c.len() > 1
    {
        s.push_str("\ncorrelation\n");
        for (k, row) in c.iter().enumerate() {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:+.3}")).collect();
            s.push_str(&format!("  [{}] {}\n", k + 1, cells.join(" ")));
        }
    }
    s.push_str("\ntargets (residual = (model − measured)/sigma)\n");
    target_lines(&mut s, &r.targets);
    s.push_str(&format!(
        "  chi2 {:.4} -> {:.4} over {} values ({} degrees of freedom{})\n",
        r.chi2_start,
        r.chi2,
        r.statistics.residuals,
        r.statistics.dof,
        r.statistics
            .reduced_chi2
            .map(|c| format!(", chi2/dof {c:.3}"))
            .unwrap_or_default()
    ));
    if let Some(v) = &r.validation {
        s.push_str(&format!("\nvalidation ({}, not fitted)\n", v.file));
        target_lines(&mut s, &v.targets);
        s.push_str(&format!(
            "  chi2 {:.4} over {} values\n",
            v.chi2,
            v.targets.len()
        ));
    }
    if r.statistics.warnings.is_empty() {
        s.push_str("\nno identifiability warnings\n");
    } else {
        s.push_str("\nwarnings\n");
        for w in &r.statistics.warnings {
            s.push_str(&format!("  - {w}\n"));
        }
    }
    s
}
