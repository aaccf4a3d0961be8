//! The signal handler's clean-up, `remove_temporaries`, in a test binary of its own (it ends the
//! process's ability to write outputs).

use std::io::Write;

mod common;

use railride::io::atomic::AtomicFile;

use common::temporaries;

/// The signal handler's clean-up: every live temporary file (outputs being written) goes, the
/// older output stays, and no temporary file can be created or committed afterwards.
#[test]
fn remove_temporaries_removes_live_files_and_refuses_new_ones() {
    let dir = tempfile::tempdir().unwrap();
    let old = dir.path().join("a.json");
    std::fs::write(&old, "older").unwrap();
    let mut a = AtomicFile::create(&old).unwrap();
    a.write_all(b"newer").unwrap();
    let _b = AtomicFile::create(&dir.path().join("b.csv")).unwrap();
    assert_eq!(temporaries(dir.path()).len(), 2);
    assert_eq!(railride::io::atomic::remove_temporaries(), 2);
    assert!(temporaries(dir.path()).is_empty());
    assert!(a.commit().is_err());
    assert_eq!(std::fs::read_to_string(&old).unwrap(), "older");
    assert!(AtomicFile::create(&dir.path().join("c.csv")).is_err());
    assert!(temporaries(dir.path()).is_empty());
}
