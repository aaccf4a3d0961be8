//! The CSV trace sink: one row per recorded sample, streamed to disk.
//!
//! Header `t_s,<channel names...>` (the layout's [`Channel::name`]s in order); one row per
//! sample; numbers in the shortest form that round-trips exactly (see `format::push_f64`), so
//! that they compare equal with the MCAP messages of the same run. An undefined value — only
//! allowed on [`ChannelGroup::ComfortContinuous`] channels, passed as NaN — is an empty cell.
//! The file is written under a temporary name and renamed when the run finishes.
//!
//! [`Channel::name`]: crate::sim::trace::Channel::name

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::io::atomic::AtomicFile;
use crate::io::format::push_f64;
use crate::model::system::ChannelGroup;
use crate::sim::trace::{RunInfo, RunSummary, TraceLayout, TraceSink};

/// Writes a trace as CSV. One run per file: [`TraceSink::finish`] renames the file into place.
pub struct CsvSink {
    path: PathBuf,
    file: Option<AtomicFile>,
    /// Per channel: may the value be undefined (NaN → empty cell)?
    nullable: Vec<bool>,
    names: Vec<String>,
    began: bool,
    line: String,
}

impl CsvSink {
    /// Opens `path` for writing (under a temporary name). An unwritable path is invalid input,
    /// reported here, before any run starts.
    pub fn create(path: &Path) -> Result<CsvSink> {
        Ok(CsvSink {
            path: path.to_path_buf(),
            file: Some(AtomicFile::create(path)?),
            nullable: Vec::new(),
            names: Vec::new(),
            began: false,
            line: String::new(),
        })
    }

    /// The requested path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn file(&mut self) -> Result<&mut AtomicFile> {
        let path = &self.path;
        self.file
            .as_mut()
            .ok_or_else(|| crate::Error::protocol(path, "CSV sink used after finish"))
    }

    fn write_line(&mut self) -> Result<()> {
        let line = std::mem::take(&mut self.line);
        let result = self.file()?.write_all(line.as_bytes());
        self.line = line;
        result.map_err(|e| crate::Error::write(&self.path, e))
    }
}

impl TraceSink for CsvSink {
    fn begin(&mut self, _info: &RunInfo, layout: &TraceLayout) -> Result<()> {
        if self.began {
            return Err(crate::Error::protocol(
                &self.path,
                "CSV sink holds one run; begin called twice",
            ));
        }
        self.began = true;
        self.nullable = layout
            .channels
            .iter()
            .map(|c| c.group == ChannelGroup::ComfortContinuous)
            .collect();
        self.names = layout.channels.iter().map(|c| c.name.clone()).collect();
        self.line.clear();
        self.line.push_str("t_s");
        for c in &layout.channels {
            self.line.push(',');
            self.line.push_str(&c.name);
        }
        self.line.push('\n');
        self.write_line()
    }

    fn sample(&mut self, t_s: f64, values: &[f64]) -> Result<()> {
        if !self.began {
            return Err(crate::Error::protocol(&self.path, "sample before begin"));
        }
        if values.len() != self.names.len() {
            return Err(crate::Error::protocol(
                &self.path,
                format!(
                    "sample has {} values, layout has {} channels",
                    values.len(),
                    self.names.len()
                ),
            ));
        }
        self.line.clear();
        push_f64(&mut self.line, t_s);
        for (i, &v) in values.iter().enumerate() {
            self.line.push(',');
            if v.is_finite() {
                push_f64(&mut self.line, v);
            } else if !(v.is_nan() && self.nullable[i]) {
                return Err(crate::Error::NonFiniteRecord {
                    path: self.path.clone(),
                    channel: self.names[i].clone(),
                    value: v,
                    t_s,
                });
            }
        }
        self.line.push('\n');
        self.write_line()
    }

    fn finish(&mut self, _summary: &RunSummary) -> Result<()> {
        let file = self
            .file
            .take()
            .ok_or_else(|| crate::Error::protocol(&self.path, "CSV sink finished twice"))?;
        file.commit()
    }
}
