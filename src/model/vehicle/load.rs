//! Loading a vehicle file: parse, validate every variant, then size and build only the variants
//! asked for. The first-bending evaluations of the sizing are kept in one
//! [`Evaluations`] per file, so variants that differ only in the bars' target share their
//! bracket and a sized variant reuses the builds its check made.

use std::path::Path;
use std::sync::Arc;

use rayon::prelude::*;

use super::{VehicleModel, build, parse_spec, read_spec};
use crate::error::{Error, Result};
use crate::model::design::{self, Evaluations};
use crate::model::params::{self, BarParams, CarbodyParams, VehicleParams};
use crate::model::paths::{self, Setting};
use crate::model::spec::VehicleSpec;

impl VehicleModel {
    /// Reads, parses, validates and builds `path` with `variant` (`None` or `base`: the base
    /// vehicle). An unknown variant is invalid input listing the valid ones.
    pub fn load(path: &Path, variant: Option<&str>) -> Result<VehicleModel> {
        VehicleModel::load_set(path, variant, &[])
    }

    /// As [`load`](Self::load), with `settings` (parameter paths and values,
    /// [`crate::model::paths`]) applied to the variant, validated as the file is.
    pub fn load_set(
        path: &Path,
        variant: Option<&str>,
        settings: &[Setting],
    ) -> Result<VehicleModel> {
        let text = read_text(path)?;
        VehicleModel::from_text_set(text, path, variant, settings)
    }

    /// As [`load`](Self::load), returning while the reachability checks of the file's other
    /// variants (model builds, milliseconds) still run on a second thread, so that the caller
    /// can prepare meanwhile (in a one-thread rayon pool, e.g. `--jobs 1`, they are made before
    /// this returns, on this thread). The load has succeeded only once [`VariantChecks::wait`] says so;
    /// report its error before any error of the preparation, as if `load` had failed.
    pub fn load_checking_aside(
        path: &Path,
        variant: Option<&str>,
        settings: &[Setting],
    ) -> Result<(VehicleModel, VariantChecks)> {
        File::load_aside(read_text(path)?, path, variant, settings)
    }

    /// Reads the file once and builds each of `variants` (`None` or `base`: the base vehicle),
    /// in parallel, in the order given: every variant validated once, each variant asked for
    /// sized and built once, evaluations shared. The models equal those of
    /// [`VehicleModel::load`] one by one. `settings` apply to each variant that has their path
    /// (one that none has is refused).
    pub fn load_variants(
        path: &Path,
        variants: &[Option<&str>],
        settings: &[Setting],
    ) -> Result<Vec<VehicleModel>> {
        let text = read_text(path)?;
        let file = File::parse(&text, path, variants, settings)?;
        variants
            .par_iter()
            .map(|v| file.model(*v, text.clone(), settings))
            .collect()
    }

    /// Parses, validates and builds vehicle-file text as if read from `path` (which names the
    /// file in errors and gives the model its name).
    pub fn from_text(text: String, path: &Path, variant: Option<&str>) -> Result<VehicleModel> {
        VehicleModel::from_text_set(text, path, variant, &[])
    }

    /// As [`from_text`](Self::from_text), with `settings` applied to the variant.
    pub fn from_text_set(
        text: String,
        path: &Path,
        variant: Option<&str>,
        settings: &[Setting],
    ) -> Result<VehicleModel> {
        let (model, checks) = File::load_aside(text, path, variant, settings)?;
        checks.wait()?;
        Ok(model)
    }

    /// Builds a model from validated parameters (bars with a target frequency are sized first).
    pub fn from_params(
        p: VehicleParams,
        name: String,
        variant: &str,
        path: &Path,
        text: String,
    ) -> Result<VehicleModel> {
        VehicleModel::sized(&Evaluations::new(), p, name, variant, path, text)
    }

    /// [`VehicleModel::from_params`] with the evaluations already made on the file's models.
    fn sized(
        ev: &Evaluations,
        mut p: VehicleParams,
        name: String,
        variant: &str,
        path: &Path,
        text: String,
    ) -> Result<VehicleModel> {
        let flexible = matches!(
            p.carbody,
            CarbodyParams::Beam(_) | CarbodyParams::Imported(_)
        );
        if let Some(target) = p
            .bars
            .as_ref()
            .and_then(|b| b.target_bending_hz)
            .filter(|_| flexible)
        {
            let source = path.display().to_string();
            let field = "bars.target_bending_hz";
            let design = design::size_bars(ev, &p, target, &source, field)?;
            // A target the bisection did not reach (the first symmetric bending is not
            // continuous in the bar stiffness there: another mode takes the label) is refused,
            // never a model whose bars are off target.
            design::check_reached_at_load(
                target,
                design.achieved_hz,
                design.evaluations,
                &source,
                variant,
            )?;
            if let Some(b) = p.bars.as_mut() {
                // The bars as sized: stiffness, and for a section its diameter, mass and beams.
                *b = BarParams {
                    target_bending_hz: Some(target),
                    ..design.bars
                };
            }
        }
        // A numerical failure names the file and variant it came from.
        let parts = build(&p).map_err(|e| match e {
            crate::Error::Numerical { what: m } => crate::Error::Numerical {
                what: format!("{} (variant {variant}): {m}", path.display()),
            },
            other => other,
        })?;
        Ok(VehicleModel {
            name,
            variant: variant.to_string(),
            source_path: path.to_path_buf(),
            source_text: text,
            params: p,
            parts,
        })
    }

    /// The variants in the file, in file order (not including `base`).
    pub fn variant_names(path: &Path) -> Result<Vec<String>> {
        let (_, spec) = read_spec(path)?;
        Ok(spec.variant.iter().map(|v| v.name.clone()).collect())
    }

    /// The variants a plain `railride sweep` compares: the file's `sweep_variants` (validated
    /// with the file), or `base` and every variant when it has none.
    pub fn sweep_variants(path: &Path) -> Result<Vec<String>> {
        let (_, spec) = read_spec(path)?;
        params::check_variant_names(&spec, &path.display().to_string())?;
        Ok(match spec.sweep_variants {
            Some(list) => list,
            None => std::iter::once("base".to_string())
                .chain(spec.variant.iter().map(|v| v.name.clone()))
                .collect(),
        })
    }

    /// The base vehicle (`None`) and then every variant of the file at `path` by name, as
    /// [`load`](Self::load) takes them: the list to run for "every shipped variant".
    pub fn base_and_variants(path: &Path) -> Result<Vec<Option<String>>> {
        let mut names = vec![None];
        names.extend(Self::variant_names(path)?.into_iter().map(Some));
        Ok(names)
    }
}

/// A vehicle file read, parsed and validated once (every variant, as [`VehicleModel::load`]
/// does), whose variants are then built with any settings: a study's parameter sets.
pub struct VehicleFile {
    file: File,
    text: String,
}

impl VehicleFile {
    /// Reads and validates the file at `path`; `built` are the variants that will be built
    /// (their bar targets are checked when they are sized, not here).
    pub fn read(path: &Path, built: &[Option<&str>]) -> Result<VehicleFile> {
        let text = read_text(path)?;
        let file = File::parse(&text, path, built, &[])?;
        Ok(VehicleFile { file, text })
    }

    /// The file's text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The parsed file.
    pub fn spec(&self) -> &VehicleSpec {
        &self.file.spec
    }

    /// Refuses a setting whose path none of `variants` has ([`paths::check_settings`]).
    pub fn check_settings(&self, variants: &[Option<&str>], settings: &[Setting]) -> Result<()> {
        paths::check_settings(&self.file.spec, variants, settings, &self.file.source)
    }

    /// Sizes and builds `variant` with `settings` (those whose path it has). Bar sizings are
    /// not shared between calls with settings (each set is another model), so memory does not
    /// grow with the number of calls.
    pub fn model(&self, variant: Option<&str>, settings: &[Setting]) -> Result<VehicleModel> {
        self.file.model(variant, self.text.clone(), settings)
    }
}

/// The file's text, or an I/O error naming it.
pub(super) fn read_text(path: &Path) -> Result<String> {
    crate::input::read_text(path, crate::input::limits::MAX_TOML_BYTES, "vehicle file")
}

/// The reachability checks of a vehicle file's other variants, running on their own thread
/// ([`VehicleModel::load_checking_aside`]).
#[must_use = "the vehicle file is valid only once the checks say so: wait for them"]
pub struct VariantChecks(Option<std::thread::JoinHandle<Result<()>>>);

impl VariantChecks {
    /// The checks' verdict: the first failure in file order, as [`VehicleModel::load`]
    /// reports it.
    pub fn wait(self) -> Result<()> {
        match self.0 {
            None => Ok(()),
            Some(h) => h
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
        }
    }
}

/// Reachability checks still to make (parameters, target, field), and the first variant
/// whose parameters did not resolve.
struct Pending {
    checks: Vec<(VehicleParams, f64, String)>,
    bad: Option<Error>,
}

/// A parsed and validated vehicle file, and the evaluations made on its models.
struct File {
    path: std::path::PathBuf,
    source: String,
    spec: VehicleSpec,
    evaluations: Evaluations,
}

impl File {
    /// Parses `text` and validates every variant, whichever is built: its parameters, and
    /// whether a bar target frequency can be reached (two model builds each, no bisection). The
    /// variants in `built` are not checked for reachability here: their sizing refuses an
    /// unreachable target, naming `bars.target_bending_hz`.
    fn parse(
        text: &str,
        path: &Path,
        built: &[Option<&str>],
        settings: &[Setting],
    ) -> Result<File> {
        let (file, pending) = File::parse_unchecked(text, path, built, settings)?;
        file.check(pending)?;
        Ok(file)
    }

    /// [`parse`](Self::parse) without the reachability checks, which are returned: the
    /// variants' parameters are resolved in file order up to the first that fails.
    /// The settings' paths are checked against the variants in `built`.
    fn parse_unchecked(
        text: &str,
        path: &Path,
        built: &[Option<&str>],
        settings: &[Setting],
    ) -> Result<(File, Pending)> {
        let source = path.display().to_string();
        let spec = parse_spec(text, &source)?;
        params::resolve(&spec, None, &source)?;
        paths::check_settings(&spec, built, settings, &source)?;
        let mut pending = Pending {
            checks: Vec::new(),
            bad: None,
        };
        for (i, v) in spec.variant.iter().enumerate() {
            let p = match params::resolve(&spec, Some(&v.name), &source) {
                Ok(p) => p,
                Err(e) => {
                    pending.bad = Some(e);
                    break;
                }
            };
            if !built.iter().any(|b| b.unwrap_or("base") == v.name)
                && let Some(target) = p.bars.as_ref().and_then(|b| b.target_bending_hz)
                && matches!(p.carbody, CarbodyParams::Beam(_))
            {
                let field = if v.bars_target_bending_hz.is_some() {
                    format!("variant[{i}].bars_target_bending_hz")
                } else if v.bars.is_some() {
                    format!("variant[{i}].bars.target_bending_hz")
                } else {
                    format!("variant[{i}] (bars.target_bending_hz)")
                };
                pending.checks.push((p, target, field));
            }
        }
        let file = File {
            path: path.to_path_buf(),
            source,
            spec,
            evaluations: Evaluations::new(),
        };
        Ok((file, pending))
    }

    /// The checks [`parse_unchecked`](Self::parse_unchecked) left, in file order, then its
    /// parameter error if any: the first failure, as [`parse`](Self::parse) reports it.
    fn check(&self, pending: Pending) -> Result<()> {
        for (p, target, field) in &pending.checks {
            design::check_reachable(&self.evaluations, p, *target, &self.source, field)?;
        }
        pending.bad.map_or(Ok(()), Err)
    }

    /// [`parse`](Self::parse) for one variant and [`model`](Self::model) of it, with the
    /// other variants' checks (model builds) on a second thread, still running when this
    /// returns; a failed build waits for them, so that a check's error comes first, as
    /// [`parse`](Self::parse) would report it. In a one-thread rayon pool (`--jobs 1`) the
    /// checks are made first, on this thread, as `parse` makes them.
    fn load_aside(
        text: String,
        path: &Path,
        variant: Option<&str>,
        settings: &[Setting],
    ) -> Result<(VehicleModel, VariantChecks)> {
        let (file, pending) = File::parse_unchecked(&text, path, &[variant], settings)?;
        if pending.checks.is_empty() || rayon::current_num_threads() == 1 {
            file.check(pending)?;
            return Ok((file.model(variant, text, settings)?, VariantChecks(None)));
        }
        let file = Arc::new(file);
        let checking = Arc::clone(&file);
        let checks = VariantChecks(Some(std::thread::spawn(move || checking.check(pending))));
        match file.model(variant, text, settings) {
            Ok(model) => Ok((model, checks)),
            Err(e) => {
                checks.wait()?;
                Err(e)
            }
        }
    }

    /// Sizes and builds `variant` with `settings`; `text` becomes the model's source text.
    fn model(
        &self,
        variant: Option<&str>,
        text: String,
        settings: &[Setting],
    ) -> Result<VehicleModel> {
        let p = paths::resolve_with(&self.spec, variant, settings, &self.source)?;
        let fresh;
        let evaluations = if settings.is_empty() {
            &self.evaluations
        } else {
            fresh = Evaluations::new();
            &fresh
        };
        let name = self
            .path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        VehicleModel::sized(
            evaluations,
            p,
            name,
            variant.unwrap_or("base"),
            &self.path,
            text,
        )
    }
}
