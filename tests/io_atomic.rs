//! Atomic outputs: a failed commit removes the temporary file and leaves the target as it was;
//! paths that cannot be files are refused before anything is created. (The signal clean-up is
//! in `io_atomic_signal.rs`: it ends the process's ability to write.)

use std::io::Write;

mod common;

use railride::io::atomic::{AtomicFile, check_output_path};

use common::temporaries;

/// A commit whose rename fails (the target became a non-empty directory) is an error naming
/// the file, and leaves no temporary file; the directory is untouched.
#[test]
fn failed_commit_removes_the_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out.csv");
    let mut f = AtomicFile::create(&target).unwrap();
    f.write_all(b"new contents\n").unwrap();
    assert_eq!(temporaries(dir.path()).len(), 1);
    std::fs::create_dir(&target).unwrap();
    std::fs::write(target.join("keep"), "kept").unwrap();
    let err = f.commit().unwrap_err().to_string();
    assert!(err.contains("out.csv"), "{err}");
    assert!(temporaries(dir.path()).is_empty());
    assert_eq!(
        std::fs::read_to_string(target.join("keep")).unwrap(),
        "kept"
    );
}

/// Paths that cannot name an output are refused before anything is created.
#[test]
fn output_paths_that_cannot_be_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (path, rule) in [
        (d.to_path_buf(), "directory"),
        (d.join("x/"), "trailing slash"),
        (d.join("missing/x.csv"), "does not exist"),
        (std::path::PathBuf::new(), "must name a file"),
    ] {
        let e = check_output_path(&path, "csv").unwrap_err();
        assert!(e.rule.contains(rule), "{path:?}: {e}");
        assert!(AtomicFile::create(&path).is_err());
    }
    assert!(temporaries(d).is_empty());
}
