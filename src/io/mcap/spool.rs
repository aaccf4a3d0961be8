//! A run's encoded messages, spooled to a temporary file next to the MCAP file while the run is
//! computed (possibly in parallel with others), then replayed into the file in run order.
//!
//! Record: topic index (u16 LE), `log_time` (u64 LE), length (u32 LE), the JSON bytes.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use crate::error::Result;

/// A temporary spool file, removed when dropped.
pub(crate) struct Spool {
    /// The MCAP file it belongs to (for error messages).
    target: PathBuf,
    temp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl Spool {
    /// Creates `.<name>.spool-<sink>-<run>.tmp-<pid>` next to `target`.
    pub fn create(target: &Path, sink: u64, run: u64) -> Result<Spool> {
        let mut name = std::ffi::OsString::from(".");
        name.push(target.file_name().unwrap_or_default());
        name.push(format!(".spool-{sink}-{run}.tmp-{}", std::process::id()));
        let temp = target.with_file_name(name);
        let file = crate::io::atomic::create_temporary(&temp, target)?;
        Ok(Spool {
            target: target.to_path_buf(),
            temp,
            writer: Some(BufWriter::new(file)),
        })
    }

    /// Appends one message.
    pub fn write(&mut self, topic: usize, log_time: u64, data: &[u8]) -> Result<()> {
        let w = self
            .writer
            .as_mut()
            .ok_or_else(|| crate::Error::protocol(&self.target, "spool written after replay"))?;
        let len = u32::try_from(data.len())
            .map_err(|_| crate::Error::protocol(&self.target, "message larger than 4 GiB"))?;
        let mut head = [0u8; 14];
        head[0..2].copy_from_slice(&(topic as u16).to_le_bytes());
        head[2..10].copy_from_slice(&log_time.to_le_bytes());
        head[10..14].copy_from_slice(&len.to_le_bytes());
        w.write_all(&head)
            .and_then(|_| w.write_all(data))
            .map_err(|e| crate::Error::write(&self.target, e))
    }

    /// Flushes the buffered records to the temporary file.
    pub fn flush(&mut self) -> Result<()> {
        if let Some(w) = self.writer.as_mut() {
            w.flush()
                .map_err(|e| crate::Error::write(&self.target, e))?;
        }
        Ok(())
    }

    /// Reads the messages back in order, calling `f(topic, log_time, data)` for each.
    pub fn replay(mut self, mut f: impl FnMut(usize, u64, &[u8]) -> Result<()>) -> Result<()> {
        self.flush()?;
        self.writer = None;
        let err = |e| crate::Error::write(&self.target, e);
        let mut r = BufReader::new(File::open(&self.temp).map_err(err)?);
        let mut head = [0u8; 14];
        let mut data = Vec::new();
        loop {
            match r.read_exact(&mut head) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => break,
                Err(e) => return Err(err(e)),
            }
            let topic = u16::from_le_bytes([head[0], head[1]]) as usize;
            let log_time = u64::from_le_bytes(head[2..10].try_into().expect("8 bytes"));
            let len = u32::from_le_bytes(head[10..14].try_into().expect("4 bytes")) as usize;
            data.resize(len, 0);
            r.read_exact(&mut data).map_err(err)?;
            f(topic, log_time, &data)?;
        }
        Ok(())
    }
}

impl Drop for Spool {
    fn drop(&mut self) {
        self.writer = None;
        crate::io::atomic::remove_temporary(&self.temp);
    }
}
