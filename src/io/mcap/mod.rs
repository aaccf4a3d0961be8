//! MCAP export of simulation traces, for review in Foxglove (`--mcap FILE`).
//!
//! # File layout
//! - zstd-compressed chunks; schemas in JSON Schema (`jsonschema`, draft 2020-12), messages in
//!   JSON; `log_time = publish_time =` simulated time in integer nanoseconds (rounded).
//! - One topic per [`ChannelGroup`] present in the layout (`/track/input`,
//!   `/carbody/acceleration`, …, `/comfort/continuous`), one message per recorded (decimated)
//!   sample: `{"t_s": 12.345, "centre": 0.12, "centre_wb": 0.10, …}` with the fields
//!   [`Channel::field`]. Continuous comfort is `null` while undefined (NaN in the trace: the
//!   first 5 s); its schema allows `null`. Any other non-finite value is an error.
//! - One message per comfort position on `/spectrum/<position>` at the end of the run
//!   (`log_time` = time of the last recorded sample):
//!   `{"position", "frequency_hz": [...], "psd": [...], "psd_wb": [...]}`.
//! - A metadata record `railride.run` per run (all [`RunInfo`] fields as strings, plus
//!   `railride_version`, `topic_prefix`, `mcap_rate_hz`), and the vehicle and track files as
//!   attachments (`application/toml`; an identical attachment is written once per file).
//! - In a sweep every run's topics carry its prefix (`/v270/bars-12hz/carbody/acceleration`).
//!
//! # Decimation
//! With [`McapOptions::rate_hz`], samples pass through [`Decimator`] (centred linear-phase FIR,
//! zero delay: a written sample carries the time of the input sample it is centred on);
//! continuous-comfort channels are subsampled without filtering.
//!
//! # Driving it
//! - **One run** (`simulate`): [`McapSink::create`] (checks the path is writable at once), run
//!   the simulation into it, then [`McapSink::close`] — without `close` the file is discarded.
//! - **Several runs in sequence into one file**: one [`McapSink`], [`McapSink::set_prefix`]
//!   before each run's `begin`, `close` after the last.
//! - **A parallel sweep**: [`McapWriter::create`] first (path check), then per run (on any
//!   thread) a spooled sink from [`McapSpooler::sink`] — it encodes and decimates as the run
//!   goes and streams the messages to a temporary file next to the output, so memory stays
//!   bounded — and finally, on one thread, [`McapWriter::append`] each finished sink in run
//!   order and [`McapWriter::close`]. The file is identical whatever the thread count.
//!
//! [`Channel::field`]: crate::sim::trace::Channel::field

mod encode;
mod spool;

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use ::mcap::records::{MessageHeader, Metadata};
use ::mcap::{Attachment, WriteOptions, Writer};

pub use encode::{
    ATTACHMENT_MEDIA_TYPE, MESSAGE_ENCODING, METADATA_NAME, SCHEMA_DIALECT, SCHEMA_ENCODING,
};

use crate::error::{Invalid, Result};
use crate::io::IoError;
use crate::io::atomic::AtomicFile;
use crate::io::decimate::{Decimator, decimation_factor};
use crate::model::system::ChannelGroup;
use crate::sim::trace::{RunInfo, RunSummary, TraceLayout, TraceSink};
use encode::{GroupEncoder, RunPlan};
use spool::Spool;

/// Options of an MCAP sink.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct McapOptions {
    /// Rate of the written samples, Hz (`--mcap-rate`); `None` writes every recorded sample.
    /// Must divide the sample rate to an integer and not exceed it (checked at `begin`, when
    /// the sample rate is known; use [`check_rate`] to check earlier).
    pub rate_hz: Option<f64>,
    /// Topic prefix of the run, e.g. `/v270/bars-12hz`; empty for `simulate`. Normalised to a
    /// leading slash and no trailing slash.
    pub topic_prefix: String,
}

/// Checks `--mcap-rate` against the sample rate (invalid input: exit 2) before a run starts.
pub fn check_rate(rate_hz: Option<f64>, sample_rate_hz: f64) -> Result<(), Invalid> {
    match rate_hz {
        Some(r) => decimation_factor(sample_rate_hz, r).map(|_| ()),
        None => Ok(()),
    }
}

fn check_options(options: &McapOptions) -> Result<(), Invalid> {
    match options.rate_hz {
        Some(r) if !(r.is_finite() && r > 0.0) => Err(Invalid::option(
            "--mcap-rate",
            r,
            "must be a finite number > 0 Hz",
        )),
        _ => Ok(()),
    }
}

/// An MCAP file being written. `Send`: it may be moved to a writer thread or kept behind a
/// `Mutex`; messages are written in the order of the calls.
pub struct McapWriter {
    path: PathBuf,
    inner: Option<Writer<AtomicFile>>,
    /// Attachments already written: (name, length, FNV-1a hash of the bytes).
    attached: HashSet<(String, usize, u64)>,
    spools: Arc<AtomicU64>,
}

impl McapWriter {
    /// Opens `path` for writing under a temporary name. An unwritable path is invalid input,
    /// reported here, before any run starts.
    pub fn create(path: &Path) -> Result<McapWriter> {
        let file = AtomicFile::create(path)?;
        let options = WriteOptions::new()
            .compression(Some(::mcap::Compression::Zstd))
            // Level 1: the full-precision digits barely compress at higher levels (measured:
            // level 1 is 12 % smaller than the default 3 on simulated traces, and faster).
            .compression_level(1)
            .profile("")
            .library(format!("railride {}", env!("CARGO_PKG_VERSION")))
            // Single-threaded zstd: deterministic, and no extra threads in parallel sweeps.
            .compression_threads(0);
        let inner = options.create(file).map_err(|e| IoError::mcap(path, e))?;
        Ok(McapWriter {
            path: path.to_path_buf(),
            inner: Some(inner),
            attached: HashSet::new(),
            spools: Arc::new(AtomicU64::new(0)),
        })
    }

    /// The requested path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A factory of spooled sinks for runs computed in parallel (`Send + Sync + Clone`).
    pub fn spooler(&self) -> McapSpooler {
        McapSpooler {
            target: self.path.clone(),
            counter: Arc::clone(&self.spools),
        }
    }

    /// Writes a finished spooled run (from [`McapSpooler::sink`]) into the file. Call in run
    /// order for a deterministic file.
    pub fn append(&mut self, sink: McapSink) -> Result<()> {
        let McapSink {
            out,
            finished,
            path,
            ..
        } = sink;
        let Output::Spool(spools) = out else {
            return Err(IoError::protocol(
                &self.path,
                "append takes a spooled sink (McapSpooler::sink)",
            )
            .into());
        };
        if !finished {
            return Err(
                IoError::protocol(&path, "append: the spooled run has not finished").into(),
            );
        }
        for (plan, spool) in spools {
            let ids = self.register(&plan)?;
            let mut seq = vec![0u32; ids.len()];
            spool.replay(|topic, log_time, data| {
                seq[topic] += 1;
                self.message(ids[topic], seq[topic], log_time, data)
            })?;
        }
        Ok(())
    }

    /// Writes the summary and renames the file into place.
    pub fn close(mut self) -> Result<()> {
        let mut inner = self.inner.take().expect("writer present until close");
        inner.finish().map_err(|e| IoError::mcap(&self.path, e))?;
        inner.into_inner().commit()
    }

    fn writer(&mut self) -> &mut Writer<AtomicFile> {
        self.inner.as_mut().expect("writer present until close")
    }

    /// Registers a run's topics and writes its metadata and attachments; returns the channel
    /// ids in topic order.
    fn register(&mut self, plan: &RunPlan) -> Result<Vec<u16>> {
        let path = self.path.clone();
        let err = |e| IoError::mcap(&path, e);
        let ids = self.add_topics(&plan.topics)?;
        self.writer()
            .write_metadata(&Metadata {
                name: encode::METADATA_NAME.into(),
                metadata: plan.metadata.clone(),
            })
            .map_err(err)?;
        for (name, data) in &plan.attachments {
            let key = (name.clone(), data.len(), fnv1a(data));
            if !self.attached.insert(key) {
                continue;
            }
            self.writer()
                .attach(&Attachment {
                    log_time: 0,
                    create_time: 0,
                    name: name.clone(),
                    media_type: encode::ATTACHMENT_MEDIA_TYPE.into(),
                    data: data.as_slice().into(),
                })
                .map_err(err)?;
        }
        Ok(ids)
    }

    fn add_topics(&mut self, topics: &[encode::Topic]) -> Result<Vec<u16>> {
        let path = self.path.clone();
        let err = |e| IoError::mcap(&path, e);
        let w = self.writer();
        topics
            .iter()
            .map(|t| {
                let schema = w
                    .add_schema(&t.schema_name, encode::SCHEMA_ENCODING, &t.schema)
                    .map_err(err)?;
                Ok(
                    w.add_channel(schema, &t.name, encode::MESSAGE_ENCODING, &BTreeMap::new())
                        .map_err(err)?,
                )
            })
            .collect()
    }

    fn message(
        &mut self,
        channel_id: u16,
        sequence: u32,
        log_time: u64,
        data: &[u8],
    ) -> Result<()> {
        let header = MessageHeader {
            channel_id,
            sequence,
            log_time,
            publish_time: log_time,
        };
        let path = self.path.clone();
        self.writer()
            .write_to_known_channel(&header, data)
            .map_err(|e| IoError::mcap(&path, e).into())
    }
}

/// 64-bit FNV-1a hash (identical attachments are written once).
fn fnv1a(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Makes spooled [`McapSink`]s for runs computed in parallel; see the module docs.
#[derive(Debug, Clone)]
pub struct McapSpooler {
    target: PathBuf,
    counter: Arc<AtomicU64>,
}

impl McapSpooler {
    /// A sink that spools one or more runs to a temporary file next to the MCAP file, to be
    /// written with [`McapWriter::append`].
    pub fn sink(&self, options: McapOptions) -> Result<McapSink> {
        check_options(&options)?;
        let n = self.counter.fetch_add(1, Ordering::Relaxed);
        Ok(McapSink::new(
            Output::Spool(Vec::new()),
            options,
            self.target.clone(),
            Some(n),
        ))
    }
}

enum Output {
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
    out: Output,
    options: McapOptions,
    prefix: String,
    path: PathBuf,
    spool_id: Option<u64>,
    spool_runs: u64,
    run: Option<Run>,
    finished: bool,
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

    fn new(out: Output, options: McapOptions, path: PathBuf, spool_id: Option<u64>) -> McapSink {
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
            return Err(IoError::protocol(&self.path, "close: a run is still in progress").into());
        }
        match self.out {
            Output::File(w) => w.close(),
            Output::Spool(_) => Err(IoError::protocol(
                &self.path,
                "close: a spooled sink is written with McapWriter::append",
            )
            .into()),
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
            return Err(IoError::protocol(
                &self.path,
                format!("sample times must increase by ≥ 1 ns (t = {t_s} s)"),
            )
            .into());
        }
        run.last_log_time = Some(log_time);
        for g in 0..run.encoders.len() {
            let run = self.run.as_mut().expect("run in progress");
            let values = run.decimator.output();
            if let Err(i) = encode::sample_message(&mut run.buf, &run.encoders[g], t_s, values) {
                return Err(IoError::NonFinite {
                    path: self.path.clone(),
                    channel: run.names[i].clone(),
                    value: values[i],
                    t_s,
                }
                .into());
            }
            let topic = run.encoders[g].topic;
            self.emit(topic, log_time)?;
        }
        Ok(())
    }
}

/// Simulated time in integer nanoseconds (rounded; negative times clamp to 0).
pub fn log_time_ns(t_s: f64) -> u64 {
    (t_s * 1e9).round().max(0.0) as u64
}

impl TraceSink for McapSink {
    fn begin(&mut self, info: &RunInfo, layout: &TraceLayout) -> Result<()> {
        if self.run.is_some() {
            return Err(IoError::protocol(&self.path, "begin: previous run not finished").into());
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
            return Err(IoError::protocol(&self.path, "sample before begin").into());
        };
        if values.len() != run.names.len() {
            return Err(IoError::protocol(
                &self.path,
                format!(
                    "sample has {} values, layout has {} channels",
                    values.len(),
                    run.names.len()
                ),
            )
            .into());
        }
        if let Some(i) = values
            .iter()
            .zip(&run.nullable)
            .position(|(v, &nullable)| !(v.is_finite() || (nullable && v.is_nan())))
        {
            return Err(IoError::NonFinite {
                path: self.path.clone(),
                channel: run.names[i].clone(),
                value: values[i],
                t_s,
            }
            .into());
        }
        run.last_input_t = t_s;
        if let Some(t) = run.decimator.push(t_s, values) {
            self.write_sample(t)?;
        }
        Ok(())
    }

    fn finish(&mut self, summary: &RunSummary) -> Result<()> {
        if self.run.is_none() {
            return Err(IoError::protocol(&self.path, "finish before begin").into());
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
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The writer and the sinks can move between threads (a sweep's rayon workers).
    #[test]
    fn sinks_are_send() {
        fn send<T: Send>() {}
        fn send_sync<T: Send + Sync>() {}
        send::<McapWriter>();
        send::<McapSink>();
        send_sync::<McapSpooler>();
    }

    /// Nanosecond times round to the nearest integer.
    #[test]
    fn nanoseconds() {
        assert_eq!(log_time_ns(0.0), 0);
        assert_eq!(log_time_ns(1e-3), 1_000_000);
        assert_eq!(log_time_ns(3600.0), 3_600_000_000_000);
        assert_eq!(log_time_ns(0.1 + 0.2), 300_000_000);
    }
}
