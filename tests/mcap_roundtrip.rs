//! MCAP export read back: with the `mcap` crate (here) and with the Python `mcap` and
//! `jsonschema` packages (`tests/read_mcap.py`), on synthetic traces laid out like the
//! simulator's (the sinks never see the simulator).

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use railride::io::csv::CsvSink;
use railride::io::mcap::{McapOptions, McapSink, McapWriter, log_time_ns};
use railride::model::system::ChannelGroup;
use railride::sim::trace::{
    Channel, PositionSpectrum, RunInfo, RunSummary, Tee, TraceLayout, TraceSink,
};

const POSITIONS: [&str; 3] = ["centre", "front-bogie", "rear-bogie"];

fn ch(name: &str, group: ChannelGroup, field: &str, unit: &'static str) -> Channel {
    Channel {
        name: name.into(),
        group,
        field: field.into(),
        unit,
    }
}

/// A layout in the simulator's order: raw accelerations first, then displacement, bogies,
/// suspensions, track input, weighted accelerations, continuous comfort.
fn layout(sample_rate_hz: f64) -> TraceLayout {
    use ChannelGroup::*;
    let mut c = Vec::new();
    for p in POSITIONS {
        c.push(ch(&format!("{p}_az_m_s2"), CarbodyAcceleration, p, "m/s^2"));
    }
    for p in POSITIONS {
        c.push(ch(&format!("{p}_z_m"), CarbodyDisplacement, p, "m"));
    }
    for (b, g) in [("front", BogieFront), ("rear", BogieRear)] {
        c.push(ch(&format!("bogie-{b}_bounce_m"), g, "bounce_m", "m"));
        c.push(ch(&format!("bogie-{b}_pitch_rad"), g, "pitch_rad", "rad"));
    }
    for b in ["front", "rear"] {
        c.push(ch(
            &format!("secondary-{b}_deflection_m"),
            SuspensionSecondary,
            &format!("{b}_deflection_m"),
            "m",
        ));
        c.push(ch(
            &format!("secondary-{b}_force_n"),
            SuspensionSecondary,
            &format!("{b}_force_n"),
            "N",
        ));
    }
    for w in 1..=4 {
        c.push(ch(
            &format!("primary-ws{w}_deflection_m"),
            SuspensionPrimary,
            &format!("ws{w}_deflection_m"),
            "m",
        ));
    }
    for w in 1..=4 {
        c.push(ch(
            &format!("ws{w}_eta_m"),
            TrackInput,
            &format!("ws{w}_eta_m"),
            "m",
        ));
        c.push(ch(
            &format!("ws{w}_slope"),
            TrackInput,
            &format!("ws{w}_slope"),
            "1",
        ));
    }
    for p in POSITIONS {
        c.push(ch(
            &format!("{p}_az_wb_m_s2"),
            CarbodyAcceleration,
            &format!("{p}_wb"),
            "m/s^2",
        ));
    }
    for p in POSITIONS {
        c.push(ch(&format!("{p}_cc_m_s2"), ComfortContinuous, p, "m/s^2"));
    }
    TraceLayout {
        channels: c,
        positions: vec![
            ("centre".into(), 12.5),
            ("front-bogie".into(), 3.0),
            ("rear-bogie".into(), 22.0),
        ],
        sample_rate_hz,
    }
}

/// Deterministic synthetic value of channel `i` at time `t`: a few sines at incommensurate
/// frequencies (full-precision digits), NaN for continuous comfort before 5 s.
fn value(layout: &TraceLayout, i: usize, t: f64) -> f64 {
    if layout.channels[i].group == ChannelGroup::ComfortContinuous {
        return if t < 5.0 {
            f64::NAN
        } else {
            0.1 + 0.01 * (0.3 * t + i as f64).sin()
        };
    }
    let f = 0.37 + 1.13 * i as f64;
    let scale = match layout.channels[i].unit {
        "N" => 1e4,
        "m" | "1" => 1e-3,
        _ => 1.0,
    };
    scale
        * ((2.0 * std::f64::consts::PI * f * t).sin()
            + 0.3 * (2.0 * std::f64::consts::PI * 2.9 * t + i as f64).cos())
}

fn info(dir: &Path, variant: &str, speed_kmh: f64) -> RunInfo {
    RunInfo {
        vehicle: "coach".into(),
        variant: variant.into(),
        track: "ore-b176-low".into(),
        seed: 7,
        speed_kmh,
        integrator: "exact".into(),
        duration_s: 8.0,
        sample_rate_hz: 500.0,
        vehicle_file: Some((
            dir.join("coach.toml").display().to_string(),
            "[carbody]\nlength_m = 25.0\n".into(),
        )),
        track_file: Some((
            dir.join("track.toml").display().to_string(),
            "# ORE B176 low\ntype = \"ore-b176\"\n".into(),
        )),
    }
}

fn summary(end_t: f64) -> RunSummary {
    RunSummary {
        spectra: POSITIONS
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let f: Vec<f64> = (0..64).map(|i| 0.25 * i as f64).collect();
                PositionSpectrum {
                    position: p.to_string(),
                    psd: f
                        .iter()
                        .map(|x| 1e-3 / (1.0 + (x - 1.0 - k as f64).powi(2)) + end_t * 0.0)
                        .collect(),
                    psd_wb: f.iter().map(|x| 5e-4 / (1.0 + (x - 8.0).powi(2))).collect(),
                    frequency_hz: f,
                }
            })
            .collect(),
    }
}

/// Feeds `n` samples at `fs` into `sink`.
fn drive(sink: &mut dyn TraceSink, info: &RunInfo, layout: &TraceLayout, n: usize) {
    sink.begin(info, layout).unwrap();
    let mut v = vec![0.0; layout.channels.len()];
    for k in 0..n {
        let t = k as f64 / layout.sample_rate_hz;
        for (i, x) in v.iter_mut().enumerate() {
            *x = value(layout, i, t);
        }
        sink.sample(t, &v).unwrap();
    }
    let end = (n - 1) as f64 / layout.sample_rate_hz;
    sink.finish(&summary(end)).unwrap();
}

/// What the `mcap` crate reads back: per topic, (log_time, publish_time, sequence, JSON).
type Read = BTreeMap<String, Vec<(u64, u64, u32, serde_json::Value)>>;
/// Attachments read back: (name, media type, bytes).
type Attachments = Vec<(String, String, Vec<u8>)>;

fn read_back(path: &Path) -> (Read, Vec<mcap::records::Metadata>, Attachments) {
    let bytes = std::fs::read(path).unwrap();
    let mut topics: Read = BTreeMap::new();
    let options = mcap::read::Options::ValidateChunkCrcs.into();
    for m in mcap::MessageStream::new_with_options(&bytes, options).unwrap() {
        let m = m.unwrap();
        let schema = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(m.channel.message_encoding, "json");
        let doc: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        topics.entry(m.channel.topic.clone()).or_default().push((
            m.log_time,
            m.publish_time,
            m.sequence,
            doc,
        ));
    }
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("summary section");
    let metadata = summary
        .metadata_indexes
        .iter()
        .map(|i| mcap::read::metadata(&bytes, i).unwrap())
        .collect();
    let attachments = summary
        .attachment_indexes
        .iter()
        .map(|i| {
            let a = mcap::read::attachment(&bytes, i).unwrap();
            (a.name, a.media_type, a.data.into_owned())
        })
        .collect();
    (topics, metadata, attachments)
}

fn sample_topics() -> Vec<&'static str> {
    vec![
        "/carbody/acceleration",
        "/carbody/displacement",
        "/bogie/front",
        "/bogie/rear",
        "/suspension/secondary",
        "/suspension/primary",
        "/track/input",
        "/comfort/continuous",
    ]
}

/// Round trip through the `mcap` crate: one message per sample per group, `log_time` = the
/// sample's time in ns (strictly increasing, = publish_time, sequence 1, 2, …), every value
/// bit-identical to what was recorded, undefined comfort left out, spectra, metadata and
/// attachments as written.
#[test]
fn rust_read_back_equals_the_trace() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let lay = layout(500.0);
    let inf = info(dir.path(), "base", 200.0);
    let n = 4000; // 8 s: spans the 5-s undefined comfort and several chunks
    let mut sink = McapSink::create(&path, McapOptions::default()).unwrap();
    drive(&mut sink, &inf, &lay, n);
    assert!(
        !path.exists(),
        "nothing under the requested name before close"
    );
    sink.close().unwrap();

    let (topics, metadata, attachments) = read_back(&path);
    let expected: Vec<String> = sample_topics()
        .into_iter()
        .map(String::from)
        .chain(POSITIONS.iter().map(|p| format!("/spectrum/{p}")))
        .collect();
    let mut got: Vec<String> = topics.keys().cloned().collect();
    got.sort();
    let mut want = expected.clone();
    want.sort();
    assert_eq!(got, want);

    for (topic, msgs) in &topics {
        if topic.starts_with("/spectrum/") {
            assert_eq!(msgs.len(), 1);
            let (lt, _, _, doc) = &msgs[0];
            assert_eq!(
                *lt,
                log_time_ns((n - 1) as f64 / 500.0),
                "spectrum at end of run"
            );
            let s = summary(0.0);
            let pos = topic.trim_start_matches("/spectrum/");
            let spec = s.spectra.iter().find(|s| s.position == pos).unwrap();
            let arr = |k: &str| -> Vec<f64> {
                doc[k]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect()
            };
            assert_eq!(arr("frequency_hz"), spec.frequency_hz);
            assert_eq!(arr("psd"), spec.psd);
            assert_eq!(arr("psd_wb"), spec.psd_wb);
            continue;
        }
        assert_eq!(msgs.len(), n, "{topic}: one message per sample");
        for (k, (lt, pt, seq, doc)) in msgs.iter().enumerate() {
            let t = k as f64 / 500.0;
            assert_eq!(*lt, log_time_ns(t));
            assert_eq!(pt, lt);
            assert_eq!(*seq as usize, k + 1);
            assert_eq!(doc["t_s"].as_f64().unwrap(), t);
            for (i, c) in lay
                .channels
                .iter()
                .enumerate()
                .filter(|(_, c)| c.group.topic() == topic)
            {
                let want = value(&lay, i, t);
                let v = &doc[c.field.as_str()];
                if want.is_nan() {
                    assert!(
                        doc.get(c.field.as_str()).is_none(),
                        "{topic}.{} at {t}: {v}",
                        c.field
                    );
                } else {
                    assert_eq!(
                        v.as_f64().unwrap().to_bits(),
                        want.to_bits(),
                        "{topic}.{}",
                        c.field
                    );
                }
            }
            // No extra fields: t_s plus one per defined channel of the group.
            let fields = lay
                .channels
                .iter()
                .enumerate()
                .filter(|(i, c)| c.group.topic() == topic && !value(&lay, *i, t).is_nan())
                .count();
            assert_eq!(doc.as_object().unwrap().len(), fields + 1);
        }
    }

    assert_eq!(metadata.len(), 1);
    let m = &metadata[0];
    assert_eq!(m.name, "railride.run");
    for (k, v) in [
        ("vehicle", "coach"),
        ("variant", "base"),
        ("track", "ore-b176-low"),
        ("seed", "7"),
        ("speed_kmh", "200"),
        ("integrator", "exact"),
        ("duration_s", "8"),
        ("sample_rate_hz", "500"),
        ("railride_version", env!("CARGO_PKG_VERSION")),
    ] {
        assert_eq!(
            m.metadata.get(k).map(String::as_str),
            Some(v),
            "metadata {k}"
        );
    }
    assert_eq!(
        m.metadata["vehicle_file"],
        inf.vehicle_file.as_ref().unwrap().0
    );
    let want: Vec<(String, String, Vec<u8>)> = [&inf.vehicle_file, &inf.track_file]
        .into_iter()
        .flatten()
        .map(|(p, t)| {
            (
                p.clone(),
                "application/toml".to_string(),
                t.as_bytes().to_vec(),
            )
        })
        .collect();
    assert_eq!(attachments, want);
}

/// Decimated export (`--mcap-rate`): ⌈n/k⌉ messages per group at the kept samples' times, and
/// a slow sine (0.37 Hz, far below the 40 Hz cut-off) equal to the recorded one within 0.5 %
/// away from the ends (the filter's passband tolerance, see `io::decimate`).
#[test]
fn decimated_export_keeps_every_kth_sample() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dec.mcap");
    let lay = layout(500.0);
    let n = 2501;
    let options = McapOptions {
        rate_hz: Some(100.0),
        topic_prefix: String::new(),
    };
    let mut sink = McapSink::create(&path, options).unwrap();
    drive(&mut sink, &info(dir.path(), "base", 200.0), &lay, n);
    sink.close().unwrap();
    let (topics, metadata, _) = read_back(&path);
    assert_eq!(metadata[0].metadata["mcap_rate_hz"], "100");
    let acc = &topics["/carbody/acceleration"];
    assert_eq!(acc.len(), n.div_ceil(5));
    for (j, (lt, _, _, doc)) in acc.iter().enumerate() {
        let t = (5 * j) as f64 / 500.0;
        assert_eq!(*lt, log_time_ns(t));
        // Channel 0 is sin(2π·0.37·t) + 0.3·cos(2π·2.9·t): both well inside the passband.
        if (1.0..4.0).contains(&t) {
            let want = value(&lay, 0, t);
            let got = doc["centre"].as_f64().unwrap();
            assert!((got - want).abs() < 0.005 * 1.3, "t = {t}: {got} vs {want}");
        }
    }
    // Comfort is subsampled, not filtered: exact values, absent before 5 s.
    for (j, (_, _, _, doc)) in topics["/comfort/continuous"].iter().enumerate() {
        let t = (5 * j) as f64 / 500.0;
        let i = lay
            .channels
            .iter()
            .position(|c| c.name == "centre_cc_m_s2")
            .unwrap();
        let want = value(&lay, i, t);
        if want.is_nan() {
            assert!(doc.get("centre").is_none());
        } else {
            assert_eq!(doc["centre"].as_f64().unwrap(), want);
        }
    }
}

fn sweep_runs() -> Vec<(String, &'static str, f64)> {
    [
        ("base", 160.0),
        ("bars-12hz", 160.0),
        ("base", 270.0),
        ("bars-12hz", 270.0),
    ]
    .into_iter()
    .map(|(v, s)| (format!("/v{s}/{v}"), v, s))
    .collect()
}

/// Writes the sweep file with runs computed on threads spawned in the given order.
fn write_sweep(path: &Path, reverse: bool) {
    let dir = path.parent().unwrap().to_path_buf();
    let mut writer = McapWriter::create(path).unwrap();
    let spooler = writer.spooler();
    let runs = sweep_runs();
    let lay = layout(500.0);
    let mut sinks: Vec<Option<McapSink>> = (0..runs.len()).map(|_| None).collect();
    std::thread::scope(|s| {
        let mut handles = Vec::new();
        let order: Vec<usize> = if reverse {
            (0..runs.len()).rev().collect()
        } else {
            (0..runs.len()).collect()
        };
        for i in order {
            let (prefix, variant, speed) = runs[i].clone();
            let spooler = spooler.clone();
            let lay = &lay;
            let dir = &dir;
            handles.push((
                i,
                s.spawn(move || {
                    let mut sink = spooler
                        .sink(McapOptions {
                            rate_hz: Some(250.0),
                            topic_prefix: prefix,
                        })
                        .unwrap();
                    drive(&mut sink, &info(dir, variant, speed), lay, 1000 + 10 * i);
                    sink
                }),
            ));
        }
        for (i, h) in handles {
            sinks[i] = Some(h.join().unwrap());
        }
    });
    for s in sinks {
        writer.append(s.unwrap()).unwrap();
    }
    writer.close().unwrap();
}

/// A sweep spooled in parallel: every run's topics carry its prefix with ⌈n/k⌉ messages each,
/// one metadata record per run, identical attachments written once, no spool files left, and
/// the file is byte-identical whatever order the runs finish in.
#[test]
fn parallel_sweep_is_prefixed_and_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.mcap");
    let b = dir.path().join("b.mcap");
    write_sweep(&a, false);
    write_sweep(&b, true);
    assert_eq!(
        std::fs::read(&a).unwrap(),
        std::fs::read(&b).unwrap(),
        "deterministic"
    );
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "no temporary files left: {left:?}");

    let (topics, metadata, attachments) = read_back(&a);
    assert_eq!(metadata.len(), 4);
    assert_eq!(attachments.len(), 2, "identical attachments once");
    for (i, (prefix, variant, _)) in sweep_runs().iter().enumerate() {
        let n = (1000 + 10 * i).div_ceil(2);
        for t in sample_topics() {
            assert_eq!(topics[&format!("{prefix}{t}")].len(), n, "{prefix}{t}");
        }
        for p in POSITIONS {
            assert_eq!(topics[&format!("{prefix}/spectrum/{p}")].len(), 1);
        }
        assert_eq!(metadata[i].metadata["topic_prefix"], *prefix);
        assert_eq!(metadata[i].metadata["variant"], *variant);
    }
    assert_eq!(topics.len(), 4 * (sample_topics().len() + 3));
}

/// Several runs in sequence through one file sink (`set_prefix` between runs).
#[test]
fn sequential_runs_in_one_sink() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("seq.mcap");
    let lay = layout(500.0);
    let mut sink = McapSink::create(&path, McapOptions::default()).unwrap();
    for (prefix, variant, speed) in sweep_runs() {
        sink.set_prefix(&prefix);
        drive(&mut sink, &info(dir.path(), variant, speed), &lay, 600);
    }
    sink.close().unwrap();
    let (topics, metadata, _) = read_back(&path);
    assert_eq!(metadata.len(), 4);
    for (prefix, _, _) in sweep_runs() {
        assert_eq!(topics[&format!("{prefix}/carbody/acceleration")].len(), 600);
    }
}

/// The file streams: while a long run is being written, the temporary file grows (messages
/// leave memory in zstd chunks) and the requested name does not exist yet; dropping the sink
/// without close leaves nothing behind.
#[test]
fn streams_to_a_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.mcap");
    let lay = layout(500.0);
    let mut sink = McapSink::create(&path, McapOptions::default()).unwrap();
    sink.begin(&info(dir.path(), "base", 200.0), &lay).unwrap();
    let mut v = vec![0.0; lay.channels.len()];
    let temp_size = || -> u64 {
        std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().metadata().unwrap().len())
            .sum()
    };
    let mut sizes = Vec::new();
    for k in 0..30_000 {
        let t = k as f64 / 500.0;
        for (i, x) in v.iter_mut().enumerate() {
            *x = value(&lay, i, t);
        }
        sink.sample(t, &v).unwrap();
        if k % 10_000 == 9_999 {
            sizes.push(temp_size());
        }
    }
    assert!(!path.exists());
    assert!(
        sizes[0] > 0 && sizes[1] > sizes[0] && sizes[2] > sizes[1],
        "{sizes:?}"
    );
    drop(sink);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "temporary file removed"
    );
}

/// Bad input is refused with "invalid input" (exit status 2): an unwritable path at create
/// (before any run), `--mcap-rate` ≤ 0 at create, above the sample rate or not dividing it at
/// begin; a non-finite value outside continuous comfort is an error (exit status 1).
#[test]
fn bad_input_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no/such/dir/x.mcap");
    let e = McapSink::create(&missing, McapOptions::default())
        .err()
        .unwrap();
    assert!(e.is_invalid_input(), "{e}");
    assert_eq!(e.exit_code(), 2);
    assert!(
        McapWriter::create(&missing)
            .err()
            .unwrap()
            .is_invalid_input()
    );

    for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = McapSink::create(
            &dir.path().join("r.mcap"),
            McapOptions {
                rate_hz: Some(r),
                topic_prefix: String::new(),
            },
        )
        .err()
        .unwrap();
        assert!(e.is_invalid_input(), "rate {r}: {e}");
        assert!(e.to_string().contains("mcap_rate_hz"), "{e}");
    }
    let lay = layout(500.0);
    for r in [1000.0, 300.0] {
        let mut sink = McapSink::create(
            &dir.path().join("r.mcap"),
            McapOptions {
                rate_hz: Some(r),
                topic_prefix: String::new(),
            },
        )
        .unwrap();
        let e = sink
            .begin(&info(dir.path(), "base", 200.0), &lay)
            .err()
            .unwrap();
        assert!(e.is_invalid_input(), "rate {r}: {e}");
    }

    let mut sink = McapSink::create(&dir.path().join("nf.mcap"), McapOptions::default()).unwrap();
    sink.begin(&info(dir.path(), "base", 200.0), &lay).unwrap();
    let mut v = vec![0.0; lay.channels.len()];
    v[0] = f64::NAN;
    let e = sink.sample(0.0, &v).err().unwrap();
    assert!(!e.is_invalid_input());
    assert!(e.to_string().contains("centre_az_m_s2"), "{e}");
    drop(sink);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no files left"
    );
}

/// The shared reader call with the file first.
fn python_read(files: &[&Path], extra: &[String]) -> Option<serde_json::Value> {
    let mut args: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    args.extend(extra.iter().cloned());
    common::python_read(&args)
}

/// Independent reader (Python `mcap`, CRCs validated; `jsonschema`): every message validates
/// against its schema, counts equal the number of samples, `log_time` strictly increasing, every
/// value equals the CSV trace of the same run, metadata and attachments round-trip.
#[test]
fn python_reader_agrees_with_csv() {
    let dir = tempfile::tempdir().unwrap();
    let mcap_path = dir.path().join("run.mcap");
    let csv_path = dir.path().join("run.csv");
    let lay = layout(500.0);
    let inf = info(dir.path(), "bars-12hz", 250.0);
    let n = 3000;
    let mut mcap_sink = McapSink::create(&mcap_path, McapOptions::default()).unwrap();
    let mut csv_sink = CsvSink::create(&csv_path).unwrap();
    {
        let mut tee = Tee::new(vec![&mut mcap_sink, &mut csv_sink]);
        drive(&mut tee, &inf, &lay, n);
    }
    mcap_sink.close().unwrap();
    if let Some(keep) = std::env::var_os("RAILRIDE_KEEP_MCAP") {
        // Keep copies for inspection (e.g. in Foxglove).
        std::fs::copy(&mcap_path, Path::new(&keep).join("run.mcap")).unwrap();
        std::fs::copy(&csv_path, Path::new(&keep).join("run.csv")).unwrap();
    }

    let Some(report) = python_read(
        &[&mcap_path],
        &[
            "--csv".into(),
            csv_path.display().to_string(),
            "--samples".into(),
            n.to_string(),
        ],
    ) else {
        return;
    };
    assert_eq!(report["errors"].as_array().unwrap().len(), 0, "{report}");
    // Every channel value of every sample was compared with the CSV.
    assert_eq!(
        report["values_compared"].as_u64().unwrap() as usize,
        n * lay.channels.len()
    );
    for t in sample_topics() {
        assert_eq!(report["counts"][t].as_u64().unwrap() as usize, n);
    }
    let md = &report["metadata"][0];
    assert_eq!(md["name"], "railride.run");
    let want = [
        ("vehicle", "coach".to_string()),
        ("variant", "bars-12hz".into()),
        ("track", "ore-b176-low".into()),
        ("seed", "7".into()),
        ("speed_kmh", "250".into()),
        ("integrator", "exact".into()),
        ("duration_s", "8".into()),
        ("sample_rate_hz", "500".into()),
        ("vehicle_file", inf.vehicle_file.as_ref().unwrap().0.clone()),
        ("track_file", inf.track_file.as_ref().unwrap().0.clone()),
        ("railride_version", env!("CARGO_PKG_VERSION").into()),
        ("topic_prefix", String::new()),
        ("mcap_rate_hz", "500".into()),
    ];
    assert_eq!(md["metadata"].as_object().unwrap().len(), want.len());
    for (k, v) in want {
        assert_eq!(md["metadata"][k].as_str(), Some(v.as_str()), "metadata {k}");
    }
    let att = report["attachments"].as_array().unwrap();
    assert_eq!(att.len(), 2);
    assert_eq!(
        att[0]["name"],
        inf.vehicle_file.as_ref().unwrap().0.as_str()
    );
    assert_eq!(
        att[0]["data"],
        inf.vehicle_file.as_ref().unwrap().1.as_str()
    );
    assert_eq!(att[1]["data"], inf.track_file.as_ref().unwrap().1.as_str());
    assert_eq!(att[1]["media_type"], "application/toml");
}

/// The Python reader also accepts a decimated, prefixed sweep file (schemas, CRCs, counts).
#[test]
fn python_reader_accepts_sweep_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sweep.mcap");
    write_sweep(&path, false);
    let Some(report) = python_read(
        &[&path],
        &[
            "--prefix".into(),
            "/v160/base".into(),
            "--samples".into(),
            "500".into(),
        ],
    ) else {
        return;
    };
    assert_eq!(report["errors"].as_array().unwrap().len(), 0, "{report}");
    assert_eq!(report["metadata"].as_array().unwrap().len(), 4);
}

/// Peak resident memory of this process so far, kB (Linux `VmHWM`; 0 elsewhere).
fn peak_rss_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1).and_then(|v| v.parse().ok()))
        })
        .unwrap_or(0)
}

/// Memory stays bounded on a long run: one simulated hour at 1000 Hz written with
/// `--mcap-rate 200`; peak RSS after 6 min and after 60 min must agree within 20 MB (zstd and
/// chunk buffers are fixed-size; any per-sample retention would add ≥ 100 MB here). Slow
/// (about a minute): `cargo test --test mcap_roundtrip -- --ignored --nocapture`.
#[test]
#[ignore]
fn one_hour_memory_is_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("hour.mcap");
    let lay = layout(1000.0);
    let mut sink = McapSink::create(
        &path,
        McapOptions {
            rate_hz: Some(200.0),
            topic_prefix: String::new(),
        },
    )
    .unwrap();
    sink.begin(&info(dir.path(), "base", 200.0), &lay).unwrap();
    let mut v = vec![0.0; lay.channels.len()];
    let n = 3_600_000;
    let mut rss_early = 0;
    let start = std::time::Instant::now();
    for k in 0..n {
        let t = k as f64 / 1000.0;
        for (i, x) in v.iter_mut().enumerate() {
            *x = value(&lay, i, t);
        }
        sink.sample(t, &v).unwrap();
        if k == n / 10 {
            rss_early = peak_rss_kb();
        }
    }
    sink.finish(&summary(3600.0)).unwrap();
    sink.close().unwrap();
    let rss_end = peak_rss_kb();
    let size = std::fs::metadata(&path).unwrap().len();
    eprintln!(
        "one hour, {} channels, 1000 Hz -> 200 Hz: file {:.1} MB, peak RSS {} kB at 6 min, {} kB at 60 min, {:.1} s",
        lay.channels.len(),
        size as f64 / 1e6,
        rss_early,
        rss_end,
        start.elapsed().as_secs_f64()
    );
    assert!(
        rss_end < rss_early + 20_000,
        "memory grew: {rss_early} kB -> {rss_end} kB"
    );
}

/// Schemas follow the contract: draft 2020-12 object, every field required, `number` (or
/// continuous comfort not required), `title` = the CSV column, `description` with the
/// unit; no extra properties allowed.
#[test]
fn schemas_describe_the_channels() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.mcap");
    let lay = layout(500.0);
    let mut sink = McapSink::create(&path, McapOptions::default()).unwrap();
    drive(&mut sink, &info(dir.path(), "base", 200.0), &lay, 10);
    sink.close().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let mut seen = 0;
    for channel in summary.channels.values() {
        let schema = channel.schema.as_ref().unwrap();
        let doc: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        assert_eq!(
            doc["$schema"],
            "https://json-schema.org/draft/2020-12/schema"
        );
        assert_eq!(doc["type"], "object");
        assert_eq!(doc["additionalProperties"], false);
        if channel.topic.starts_with("/spectrum/") {
            continue;
        }
        let props = doc["properties"].as_object().unwrap();
        let required: Vec<&str> = doc["required"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(props["t_s"]["type"], "number");
        for c in lay
            .channels
            .iter()
            .filter(|c| c.group.topic() == channel.topic)
        {
            let p = &props[c.field.as_str()];
            let undefined_allowed = c.group == ChannelGroup::ComfortContinuous;
            assert_eq!(required.contains(&c.field.as_str()), !undefined_allowed);
            assert_eq!(p["type"], "number");
            assert_eq!(p["title"], c.name.as_str());
            assert!(p["description"].as_str().unwrap().contains(c.unit), "{p}");
            seen += 1;
        }
        let optional = lay
            .channels
            .iter()
            .filter(|c| {
                c.group.topic() == channel.topic && c.group == ChannelGroup::ComfortContinuous
            })
            .count();
        assert_eq!(props.len(), required.len() + optional);
    }
    assert_eq!(seen, lay.channels.len());
}
