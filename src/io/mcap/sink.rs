//! [`McapSink`]: the [`TraceSink`] that encodes, decimates and writes (or spools) a run.

use std::path::{Path, PathBuf};

use super::encode::{self, GroupEncoder, RunPlan};
use super::spool::Spool;
use super::writer::McapWriter;
use super::{McapOptions, check_options, log_time_ns};
use crate::error::Result;
use crate::io::decimate::{Decimator, decimation_factor};
use crate::model::system::ChannelGroup;
use crate::sim::trace::{RunInfo, RunSummary, TraceLayout, TraceSink};

pub(super) enum Output {
    /// Writes straight into the file.
    File(Box<McapWriter>),
    /// Spools each run (plan + messages) for a later [`McapWriter::append`].
    Spool(Vec<(RunPlan, Spool)>),
}

/// The state of the run in progress.
struct Run {
    decimator: Decimator,
    encoders: Vec<GroupEncoder>,
    names: Vec<String>,
    nullable: Vec<bool>,
    /// Channel ids per topic (file output) — spools keep topic indices.
    ids: Vec<u16>,
    sequences: Vec<u32>,
    last_log_time: Option<u64>,
    last_input_t: f64,
    buf: Vec<u8>,
}

/// A [`TraceSink`] writing MCAP. See the module docs for how to drive it.
pub struct McapSink {
    pub(super) out: Output,
    options: McapOptions,
    prefix: String,
    pub(super) path: PathBuf,
    spool_id: Option<u64>,
    spool_runs: u64,
    run: Option<Run>,
    pub(super) finished: bool,
}

impl McapSink {
    /// Opens `path` for one or more runs (written under a temporary name, renamed by
    /// [`McapSink::close`]). An unwritable path or a rate ≤ 0 is invalid input, reported here.
    pub fn create(path: &Path, options: McapOptions) -> Result<McapSink> {
        check_options(&options)?;
        let writer = McapWriter::create(path)?;
        Ok(McapSink::new(
            Output::File(Box::new(writer)),
            options,
            path.to_path_buf(),
            None,
        ))
    }

    pub(super) fn new(
        out: Output,
        options: McapOptions,
        path: PathBuf,
        spool_id: Option<u64>,
    ) -> McapSink {
        McapSink {
            out,
            prefix: encode::normalise_prefix(&options.topic_prefix),
            options,
            path,
            spool_id,
            spool_runs: 0,
            run: None,
            finished: false,
        }
    }

    /// Sets the topic prefix of the next run (between runs).
    pub fn set_prefix(&mut self, prefix: &str) {
        self.options.topic_prefix = prefix.to_string();
        self.prefix = encode::normalise_prefix(prefix);
    }

    /// Finishes the file and renames it into place (file sinks; a spooled sink goes to
    /// [`McapWriter::append`] instead).
    pub fn close(self) -> Result<()> {
        if self.run.is_some() {
            return Err(crate::Error::protocol(
                &self.path,
                "close: a run is still in progress",
            ));
        }
        match self.out {
            Output::File(w) => w.close(),
            Output::Spool(_) => Err(crate::Error::protocol(
                &self.path,
                "close: a spooled sink is written with McapWriter::append",
            )),
        }
    }

    /// Writes the run's buffer as a message on topic `topic` (index in the run's plan).
    fn emit(&mut self, topic: usize, log_time: u64) -> Result<()> {
        let run = self.run.as_mut().expect("run in progress");
        let data: &[u8] = &run.buf;
        match &mut self.out {
            Output::File(w) => {
                run.sequences[topic] += 1;
                w.message(run.ids[topic], run.sequences[topic], log_time, data)
            }
            Output::Spool(runs) => {
                let (_, spool) = runs.last_mut().expect("spool of the run");
                spool.write(topic, log_time, data)
            }
        }
    }

    /// Encodes and writes one (decimated) sample.
    fn write_sample(&mut self, t_s: f64) -> Result<()> {
        let run = self.run.as_mut().expect("run in progress");
        let log_time = log_time_ns(t_s);
        if let Some(last) = run.last_log_time
            && log_time <= last
        {
            return Err(crate::Error::protocol(
                &self.path,
                format!("sample times must increase by ≥ 1 ns (t = {t_s} s)"),
            ));
        }
        run.last_log_time = Some(log_time);
        for g in 0..run.encoders.len() {
            let run = self.run.as_mut().expect("run in progress");
            let values = run.decimator.output();
            if let Err(i) = encode::sample_message(&mut run.buf, &run.encoders[g], t_s, values) {
                return Err(crate::Error::NonFiniteRecord {
                    path: self.path.clone(),
                    channel: run.names[i].clone(),
                    value: values[i],
                    t_s,
                });
            }
            let topic = run.encoders[g].topic;
            self.emit(topic, log_time)?;
        }
        Ok(())
    }
}

impl TraceSink for McapSink {
    fn begin(&mut self, info: &RunInfo, layout: &TraceLayout) -> Result<()> {
        if self.run.is_some() {
            return Err(crate::Error::protocol(
                &self.path,
                "begin: previous run not finished",
            ));
        }
        let factor = match self.options.rate_hz {
            Some(r) => decimation_factor(layout.sample_rate_hz, r)?,
            None => 1,
        };
        let (topics, encoders) = encode::sample_topics(&self.prefix, layout, &self.path)?;
        let mut plan = RunPlan {
            topics,
            metadata: encode::run_metadata(info, &self.prefix, self.options.rate_hz),
            attachments: Vec::new(),
        };
        for (path, text) in [&info.vehicle_file, &info.track_file].into_iter().flatten() {
            plan.attachments
                .push((path.clone(), text.as_bytes().to_vec()));
        }
        let nullable: Vec<bool> = layout
            .channels
            .iter()
            .map(|c| c.group == ChannelGroup::ComfortContinuous)
            .collect();
        let n_topics = plan.topics.len();
        let ids = match &mut self.out {
            Output::File(w) => w.register(&plan)?,
            Output::Spool(runs) => {
                let id = self.spool_id.unwrap_or(0);
                let spool = Spool::create(&self.path, id, self.spool_runs)?;
                self.spool_runs += 1;
                runs.push((plan, spool));
                (0..n_topics as u16).collect()
            }
        };
        self.run = Some(Run {
            decimator: Decimator::new(factor, nullable.iter().map(|n| !n).collect()),
            encoders,
            names: layout.channels.iter().map(|c| c.name.clone()).collect(),
            nullable,
            sequences: vec![0; ids.len()],
            ids,
            last_log_time: None,
            last_input_t: 0.0,
            buf: Vec::with_capacity(1024),
        });
        self.finished = false;
        Ok(())
    }

    fn sample(&mut self, t_s: f64, values: &[f64]) -> Result<()> {
        let Some(run) = self.run.as_mut() else {
            return Err(crate::Error::protocol(&self.path, "sample before begin"));
        };
        if values.len() != run.names.len() {
            return Err(crate::Error::protocol(
                &self.path,
                format!(
                    "sample has {} values, layout has {} channels",
                    values.len(),
                    run.names.len()
                ),
            ));
        }
        if let Some(i) = values
            .iter()
            .zip(&run.nullable)
            .position(|(v, &nullable)| !(v.is_finite() || (nullable && v.is_nan())))
        {
            return Err(crate::Error::NonFiniteRecord {
                path: self.path.clone(),
                channel: run.names[i].clone(),
                value: values[i],
                t_s,
            });
        }
        run.last_input_t = t_s;
        if let Some(t) = run.decimator.push(t_s, values) {
            self.write_sample(t)?;
        }
        Ok(())
    }

    fn finish(&mut self, summary: &RunSummary) -> Result<()> {
        if self.run.is_none() {
            return Err(crate::Error::protocol(&self.path, "finish before begin"));
        }
        while let Some(t) = self.run.as_mut().expect("run").decimator.drain() {
            self.write_sample(t)?;
        }
        let end = log_time_ns(self.run.as_ref().expect("run").last_input_t);
        for s in &summary.spectra {
            let topic = encode::spectrum_topic(&self.prefix, &s.position);
            let data = encode::spectrum_message(s, &self.path)?;
            let run = self.run.as_mut().expect("run");
            let index = match &mut self.out {
                Output::File(w) => {
                    let id = w.add_topics(std::slice::from_ref(&topic))?[0];
                    run.ids.push(id);
                    run.sequences.push(0);
                    run.ids.len() - 1
                }
                Output::Spool(runs) => {
                    let (plan, _) = runs.last_mut().expect("spool of the run");
                    plan.topics.push(topic);
                    run.ids.push(run.ids.len() as u16);
                    run.sequences.push(0);
                    plan.topics.len() - 1
                }
            };
            run.buf = data;
            self.emit(index, end)?;
        }
        if let Output::Spool(runs) = &mut self.out {
            runs.last_mut().expect("spool of the run").1.flush()?;
        }
        self.run = None;
        self.finished = true;
        Ok(())
    }

    /// The spectra go to one `…/spectrum` topic per position.
    fn spectra(&self) -> bool {
        true
    }
}
