//! `sweep --mcap`: every time-domain run's trace in one MCAP file, topics prefixed per run
//! (`/v270/bars-12hz/carbody/acceleration`). Runs spool in parallel; the file is written in
//! run-list order afterwards, so it is the same for any thread count.

use railride::io::mcap::{
    McapOptions, McapSink, McapSpooler, McapWriter, check_rate, sweep_prefix,
};
use railride::sim::sweep::{Method, RunKey, Sweep};
use railride::{Invalid, Result};

use super::sweep::Args;

/// The MCAP output of a sweep.
pub struct SweepMcap {
    writer: McapWriter,
    spooler: McapSpooler,
    rate_hz: Option<f64>,
}

impl SweepMcap {
    /// Opens the file of `--mcap` (checking the path and `--mcap-rate` before any run), or
    /// nothing without `--mcap`.
    pub fn open(args: &Args, method: Method) -> Result<Option<Self>> {
        let Some(path) = &args.mcap else {
            if args.mcap_rate.is_some() {
                return Err(Invalid::option("--mcap-rate", "given", "needs --mcap FILE").into());
            }
            return Ok(None);
        };
        if method == Method::Spectral {
            return Err(Invalid::option(
                "--mcap",
                path.display(),
                "traces exist only for the time method (--method time)",
            )
            .into());
        }
        check_rate(args.mcap_rate, args.sample_rate)?;
        let writer = super::output_option(McapWriter::create(path), "--mcap")?;
        let spooler = writer.spooler();
        Ok(Some(SweepMcap {
            writer,
            spooler,
            rate_hz: args.mcap_rate,
        }))
    }

    /// The spooled sink of one run.
    pub fn sink_for(&self, sweep: &Sweep, key: &RunKey) -> Result<McapSink> {
        let plan = sweep.plan();
        let seed = (plan.seeds.len() > 1).then(|| plan.seeds[key.seed]);
        self.spooler.sink(McapOptions {
            rate_hz: self.rate_hz,
            topic_prefix: sweep_prefix(
                plan.speeds_kmh[key.speed],
                &plan.variants[key.variant],
                seed,
            ),
        })
    }

    /// Writes the runs' sinks in run order and renames the file into place.
    pub fn write(mut self, sinks: Vec<Option<McapSink>>) -> Result<()> {
        for sink in sinks.into_iter().flatten() {
            self.writer.append(sink)?;
        }
        self.writer.close()
    }
}
