//! CSV trace sink: header from the layout, one row per sample, values that parse back to the
//! identical `f64`, undefined continuous comfort as an empty cell, atomic write.

use railride::io::csv::CsvSink;
use railride::model::system::ChannelGroup;
use railride::sim::trace::{Channel, RunInfo, RunSummary, TraceLayout, TraceSink};

fn layout() -> TraceLayout {
    let ch = |name: &str, group, field: &str, unit| Channel {
        name: name.into(),
        group,
        field: field.into(),
        unit,
    };
    TraceLayout {
        channels: vec![
            ch(
                "centre_az_m_s2",
                ChannelGroup::CarbodyAcceleration,
                "centre",
                "m/s^2",
            ),
            ch("ws1_eta_m", ChannelGroup::TrackInput, "ws1_eta_m", "m"),
            ch(
                "secondary-front_force_n",
                ChannelGroup::SuspensionSecondary,
                "front_force_n",
                "N",
            ),
            ch(
                "centre_cc_m_s2",
                ChannelGroup::ComfortContinuous,
                "centre",
                "m/s^2",
            ),
        ],
        positions: vec![("centre".into(), 12.5)],
        sample_rate_hz: 100.0,
    }
}

/// Values written and read back are bit-identical (tiny, huge and ordinary magnitudes), the
/// header lists the channels, and undefined comfort (NaN before 5 s) is an empty cell.
#[test]
fn csv_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("trace.csv");
    let lay = layout();
    let mut sink = CsvSink::create(&path).unwrap();
    sink.begin(&RunInfo::default(), &lay).unwrap();
    let n = 700;
    let row = |k: usize| {
        let t = k as f64 / 100.0;
        [
            (1.7 * t).sin() / 3.0,
            1e-9 * (0.3 * t).cos() + 3.2e-17,
            2.5e5 * (t + 0.1).ln(),
            if t < 5.0 {
                f64::NAN
            } else {
                0.1 / 7.0 + t * 1e-3
            },
        ]
    };
    for k in 0..n {
        sink.sample(k as f64 / 100.0, &row(k)).unwrap();
    }
    assert!(
        !path.exists(),
        "nothing under the requested name before finish"
    );
    sink.finish(&RunSummary::default()).unwrap();

    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t_s,centre_az_m_s2,ws1_eta_m,secondary-front_force_n,centre_cc_m_s2"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), n);
    for (k, line) in rows.iter().enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), 5);
        assert_eq!(cells[0].parse::<f64>().unwrap(), k as f64 / 100.0);
        for (cell, want) in cells[1..].iter().zip(row(k)) {
            if want.is_nan() {
                assert_eq!(*cell, "");
            } else {
                assert_eq!(
                    cell.parse::<f64>().unwrap().to_bits(),
                    want.to_bits(),
                    "{cell}"
                );
            }
        }
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary file left"
    );
}

/// A non-finite value outside continuous comfort is an error naming the channel (not invalid
/// input); an unwritable path is invalid input; an abandoned sink leaves no file.
#[test]
fn csv_errors() {
    let dir = tempfile::tempdir().unwrap();
    let e = CsvSink::create(&dir.path().join("missing/x.csv"))
        .err()
        .unwrap();
    assert_eq!(e.exit_code(), 2, "{e}");
    let mut sink = CsvSink::create(&dir.path().join("x.csv")).unwrap();
    sink.begin(&RunInfo::default(), &layout()).unwrap();
    let e = sink
        .sample(0.0, &[0.0, f64::INFINITY, 0.0, 0.0])
        .unwrap_err();
    assert!(e.to_string().contains("ws1_eta_m"), "{e}");
    assert_eq!(e.exit_code(), 1);
    assert!(sink.sample(0.0, &[0.0]).is_err(), "wrong width");
    drop(sink);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
