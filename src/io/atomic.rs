//! Outputs written under a temporary name and renamed when complete, so that an interrupted run
//! never leaves a half-written file under the requested name.

use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::error::{Invalid, Result};
use crate::io::IoError;

/// A file being written: `path.tmp-<pid>` until [`AtomicFile::commit`] renames it to `path`.
/// Dropped without commit, the temporary file is removed.
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Creates the temporary file next to `path`. An unwritable location is invalid input
    /// (checked here, before any run starts).
    pub fn create(path: &Path) -> Result<Self> {
        let file_name = path
            .file_name()
            .ok_or_else(|| Invalid::option("output file", path.display(), "must name a file"))?;
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(file_name);
        temp_name.push(format!(".tmp-{}", std::process::id()));
        let temp = path.with_file_name(temp_name);
        let file = File::create(&temp).map_err(|e| {
            Invalid::option(
                "output file",
                path.display(),
                format!("must be writable ({e})"),
            )
        })?;
        Ok(AtomicFile {
            target: path.to_path_buf(),
            temp,
            writer: Some(BufWriter::new(file)),
        })
    }

    /// The requested (final) path.
    pub fn path(&self) -> &Path {
        &self.target
    }

    /// Flushes and renames the temporary file to the requested name.
    pub fn commit(mut self) -> Result<()> {
        let writer = self.writer.take().expect("writer present until commit");
        let file = writer
            .into_inner()
            .map_err(|e| IoError::write(&self.target, e.into_error()))?;
        file.sync_all()
            .map_err(|e| IoError::write(&self.target, e))?;
        std::fs::rename(&self.temp, &self.target).map_err(|e| IoError::write(&self.target, e))?;
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer
            .as_mut()
            .expect("writer present until commit")
            .write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.writer
            .as_mut()
            .expect("writer present until commit")
            .flush()
    }
}

/// Seeking flushes the buffer first (as [`BufWriter`] does); the MCAP writer seeks back to fill
/// in chunk lengths.
impl Seek for AtomicFile {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.writer
            .as_mut()
            .expect("writer present until commit")
            .seek(pos)
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Writes `contents` to `path` atomically.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(contents)
        .map_err(|e| IoError::write(path, e))?;
    file.commit()
}
