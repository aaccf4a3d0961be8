//! The MCAP file: [`McapWriter`] (one file, many runs) and [`McapSpooler`] (spooled sinks for
//! runs computed in parallel).

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use ::mcap::records::{MessageHeader, Metadata};
use ::mcap::{Attachment, WriteOptions, Writer};

use super::encode::{self, RunPlan};
use super::sink::{McapSink, Output};
use super::{McapOptions, check_options};
use crate::error::Result;
use crate::io::atomic::AtomicFile;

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
        let inner = options
            .create(file)
            .map_err(|e| crate::Error::mcap(path, e))?;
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
            return Err(crate::Error::protocol(
                &self.path,
                "append takes a spooled sink (McapSpooler::sink)",
            ));
        };
        if !finished {
            return Err(crate::Error::protocol(
                &path,
                "append: the spooled run has not finished",
            ));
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
        inner
            .finish()
            .map_err(|e| crate::Error::mcap(&self.path, e))?;
        inner.into_inner().commit()
    }

    fn writer(&mut self) -> &mut Writer<AtomicFile> {
        self.inner.as_mut().expect("writer present until close")
    }

    /// Registers a run's topics and writes its metadata and attachments; returns the channel
    /// ids in topic order.
    pub(super) fn register(&mut self, plan: &RunPlan) -> Result<Vec<u16>> {
        let path = self.path.clone();
        let err = |e| crate::Error::mcap(&path, e);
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

    pub(super) fn add_topics(&mut self, topics: &[encode::Topic]) -> Result<Vec<u16>> {
        let path = self.path.clone();
        let err = |e| crate::Error::mcap(&path, e);
        let w = self.writer();
        topics
            .iter()
            .map(|t| {
                let schema = w
                    .add_schema(&t.schema_name, encode::SCHEMA_ENCODING, &t.schema)
                    .map_err(err)?;
                w.add_channel(schema, &t.name, encode::MESSAGE_ENCODING, &BTreeMap::new())
                    .map_err(err)
            })
            .collect()
    }

    pub(super) fn message(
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
            .map_err(|e| crate::Error::mcap(&path, e))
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
