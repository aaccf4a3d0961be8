//! The one crate error: each kind's message (the CLI prints it as is, so it is part of the
//! contract) and its exit status (2 for bad input, including a file that cannot be read; 1 for
//! numerical failures, non-finite results and failed writes).

use std::path::{Path, PathBuf};

use railride::{Error, Invalid};

#[test]
fn each_error_kind_says_what_where_and_exits_with_its_status() {
    let missing = || std::io::Error::new(std::io::ErrorKind::NotFound, "No such file");
    let cases: Vec<(Error, &str, i32)> = vec![
        (
            Invalid::new("coach.toml", "carbody.length_m", -3.0, "must be > 0").into(),
            "coach.toml: field `carbody.length_m` = -3: must be > 0",
            2,
        ),
        (
            Error::Read {
                path: PathBuf::from("track.csv"),
                source: missing(),
            },
            "track.csv: cannot read: No such file",
            2,
        ),
        (
            Error::numerical("carbody eigenproblem (mass matrix not positive definite)"),
            "numerical failure: carbody eigenproblem (mass matrix not positive definite)",
            1,
        ),
        (
            Error::NonFinite {
                time_s: 1.5,
                quantity: "centre_az_m_s2".into(),
            },
            "non-finite value of `centre_az_m_s2` at t = 1.500000 s (the model or its input is \
             unstable or ill-conditioned)",
            1,
        ),
        (
            Error::NonFiniteRecord {
                path: PathBuf::from("out.csv"),
                channel: "centre_az_m_s2".into(),
                value: f64::NAN,
                t_s: 0.25,
            },
            "out.csv: channel `centre_az_m_s2` = NaN at t = 0.25 s: recorded values must be finite",
            1,
        ),
        (
            Error::write(
                Path::new("out.csv"),
                std::io::Error::new(std::io::ErrorKind::StorageFull, "No space left on device"),
            ),
            "out.csv: write failed: the disk is full (No space left on device); nothing was left",
            1,
        ),
        (
            Error::protocol(Path::new("out.mcap"), "sample before begin"),
            "out.mcap: sample before begin",
            1,
        ),
        (
            Error::Plot {
                path: PathBuf::from("psd.svg"),
                message: "font".into(),
            },
            "psd.svg: plot failed: font",
            1,
        ),
    ];
    for (mut e, message, status) in cases {
        assert_eq!(e.to_string(), message);
        assert_eq!(e.exit_code(), status, "{message}");
        assert_eq!(e.is_invalid_input(), status == 2, "{message}");
        // Only invalid input carries the record the CLI rewrites into a flag.
        assert_eq!(
            e.invalid_mut().is_some(),
            matches!(e, Error::Invalid(_)),
            "{message}"
        );
    }
}
