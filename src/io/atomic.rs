//! Outputs written under a temporary name and renamed when complete, so that an interrupted run
//! never leaves a half-written file under the requested name.
//!
//! Every temporary file (an output being written, an MCAP spool) is entered in a process-wide
//! registry while it exists. A program that is interrupted calls [`remove_temporaries`] from
//! its signal handler: the files are removed, and no new temporary file can be created or
//! committed after that, so that nothing is left behind whatever the other threads are doing.
//! The registry is the library's one piece of global state; it holds paths only.

use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use crate::error::{Invalid, Result};

/// Live temporary files, and whether the process has given up on them (interrupted).
struct Registry {
    live: Vec<PathBuf>,
    abandoned: bool,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    live: Vec::new(),
    abandoned: false,
});

fn registry() -> MutexGuard<'static, Registry> {
    // A panic elsewhere while holding the lock leaves the list itself intact.
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner())
}

/// Creates `temp` (for the output `target`) and registers it, unless the process is being
/// interrupted.
pub(crate) fn create_temporary(temp: &Path, target: &Path) -> Result<File> {
    let mut reg = registry();
    if reg.abandoned {
        return Err(crate::Error::write(target, interrupted()));
    }
    let file = File::create(temp).map_err(|e| crate::Error::write(target, e))?;
    reg.live.push(temp.to_path_buf());
    Ok(file)
}

/// Removes `temp` and forgets it.
pub(crate) fn remove_temporary(temp: &Path) {
    let mut reg = registry();
    let _ = std::fs::remove_file(temp);
    reg.live.retain(|p| p != temp);
}

fn interrupted() -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::Interrupted, "interrupted")
}

/// Removes every live temporary file and refuses new ones and commits from now on. For a
/// signal handler (on an ordinary thread, as `signal-hook`'s iterator runs it) just before the
/// process exits. Returns how many files were removed.
pub fn remove_temporaries() -> usize {
    let mut reg = registry();
    reg.abandoned = true;
    let n = reg.live.len();
    for p in reg.live.drain(..) {
        let _ = std::fs::remove_file(p);
    }
    n
}

/// Checks, before any work, that `path` can name an output file: not empty, no trailing
/// separator, in an existing directory, and either new or an existing **regular file** (a
/// directory, a symbolic link, a device node, a FIFO or a socket is refused: the rename that
/// completes an output would replace it by a regular file). `field` names it in the error.
pub fn check_output_path(path: &Path, field: &str) -> Result<(), Invalid> {
    let shown = path.display().to_string();
    let bad = |rule: String| Invalid::new(crate::error::OPTIONS, field, &shown, rule);
    let text = path.as_os_str().to_string_lossy();
    if text.is_empty() {
        return Err(bad("must name a file".into()));
    }
    if text.ends_with(std::path::MAIN_SEPARATOR) || text.ends_with('/') {
        return Err(bad(
            "must name a file, not a directory (trailing slash)".into()
        ));
    }
    // `symlink_metadata`: the path itself, not what a link points to.
    if let Ok(meta) = std::fs::symlink_metadata(path) {
        let t = meta.file_type();
        if t.is_dir() {
            return Err(bad("is a directory: must name a file".into()));
        }
        if t.is_symlink() {
            return Err(bad(
                "is a symbolic link: an output replaces its path with a new file, which would break the link; give the link's target or a new path".into(),
            ));
        }
        if !t.is_file() {
            return Err(bad(format!(
                "is {}: an output must be a new path or a regular file (it would be replaced by one)",
                special_kind(&meta)
            )));
        }
    }
    let Some(name) = path.file_name() else {
        return Err(bad("must name a file".into()));
    };
    if name == "." || name == ".." {
        return Err(bad("must name a file".into()));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        let why = if parent.exists() {
            "is not a directory"
        } else {
            "does not exist"
        };
        return Err(bad(format!("its folder {} {why}", parent.display())));
    }
    Ok(())
}

fn special_kind(meta: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    let _ = meta;
    "not a regular file"
}

/// Checks a command's output paths before any work, for every command the same way: each can
/// name an output ([`check_output_path`]), no two are the same file, and none is one of the
/// command's input files. `outputs` pairs each option (`--csv`) with its path, if given;
/// `inputs` are every file the command reads.
pub fn check_outputs(outputs: &[(&str, Option<&Path>)], inputs: &[&Path]) -> Result<()> {
    let mut seen: Vec<(&str, PathBuf)> = Vec::new();
    for (flag, path) in outputs.iter().filter_map(|(f, p)| p.map(|p| (*f, p))) {
        check_output_path(path, flag)?;
        let id = path_identity(path);
        if let Some((other, _)) = seen.iter().find(|(_, p)| *p == id) {
            return Err(Invalid::option(
                flag,
                path.display(),
                format!("is also the {other} file: give each output its own path"),
            )
            .into());
        }
        if let Some(input) = inputs.iter().find(|i| path_identity(i) == id) {
            return Err(Invalid::option(
                flag,
                path.display(),
                format!(
                    "is the input file {}: an output must not overwrite an input",
                    input.display()
                ),
            )
            .into());
        }
        seen.push((flag, id));
    }
    Ok(())
}

/// The path's identity for comparing outputs with each other and with inputs: the canonical
/// path of the file, or of its folder joined with its name when it does not exist yet.
pub fn path_identity(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match (parent.canonicalize(), path.file_name()) {
        (Ok(dir), Some(name)) => dir.join(name),
        _ => path.to_path_buf(),
    }
}

/// A file being written: `.NAME.tmp-<pid>` until [`AtomicFile::commit`] renames it to `NAME`.
/// Dropped without commit, or when the commit fails, the temporary file is removed.
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    writer: Option<BufWriter<File>>,
    committed: bool,
}

impl AtomicFile {
    /// Creates the temporary file next to `path`. A path that cannot name a file, or an
    /// unwritable location, is invalid input (checked here, before any run starts).
    pub fn create(path: &Path) -> Result<Self> {
        check_output_path(path, "output file")?;
        let file_name = path
            .file_name()
            .ok_or_else(|| Invalid::option("output file", path.display(), "must name a file"))?;
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(file_name);
        temp_name.push(format!(".tmp-{}", std::process::id()));
        let temp = path.with_file_name(temp_name);
        let file = create_temporary(&temp, path).map_err(|e| match e {
            crate::Error::Write { source, .. }
                if source.kind() != std::io::ErrorKind::Interrupted =>
            {
                Invalid::option(
                    "output file",
                    path.display(),
                    format!("must be writable ({source})"),
                )
                .into()
            }
            other => other,
        })?;
        Ok(AtomicFile {
            target: path.to_path_buf(),
            temp,
            writer: Some(BufWriter::new(file)),
            committed: false,
        })
    }

    /// The requested (final) path.
    pub fn path(&self) -> &Path {
        &self.target
    }

    /// Flushes, syncs and renames the temporary file to the requested name. On any failure the
    /// temporary file is removed (by `Drop`) and the error names the requested file.
    pub fn commit(mut self) -> Result<()> {
        let err = |e| crate::Error::write(&self.target, e);
        let writer = self
            .writer
            .as_mut()
            .ok_or_else(|| crate::Error::protocol(&self.target, "committed twice"))?;
        writer.flush().map_err(err)?;
        writer.get_ref().sync_all().map_err(err)?;
        self.writer = None;
        let mut reg = registry();
        if reg.abandoned {
            return Err(err(interrupted()));
        }
        std::fs::rename(&self.temp, &self.target).map_err(err)?;
        reg.live.retain(|p| p != &self.temp);
        self.committed = true;
        Ok(())
    }

    fn writer(&mut self) -> std::io::Result<&mut BufWriter<File>> {
        self.writer
            .as_mut()
            .ok_or_else(|| std::io::Error::other("output already committed"))
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer()?.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.writer()?.flush()
    }
}

/// Seeking flushes the buffer first (as [`BufWriter`] does); the MCAP writer seeks back to fill
/// in chunk lengths.
impl Seek for AtomicFile {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.writer()?.seek(pos)
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if !self.committed {
            // Close the file before removing it.
            self.writer = None;
            remove_temporary(&self.temp);
        }
    }
}

/// Writes `contents` to `path` atomically.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(contents)
        .map_err(|e| crate::Error::write(path, e))?;
    file.commit()
}
