//! Trace sink throughput: 10 000 samples of a 32-channel trace (the simulator's layout for a
//! coach with three comfort positions) through the MCAP sink (every sample, and decimated
//! 1000 → 200 Hz) and the CSV sink, file creation and close included.

use criterion::{Criterion, criterion_group, criterion_main};
use railride::io::csv::CsvSink;
use railride::io::mcap::{McapOptions, McapSink};
use railride::model::system::ChannelGroup;
use railride::sim::trace::{Channel, RunInfo, RunSummary, TraceLayout, TraceSink};

fn layout() -> TraceLayout {
    use ChannelGroup::*;
    let groups = [
        (CarbodyAcceleration, 6),
        (CarbodyDisplacement, 3),
        (BogieFront, 2),
        (BogieRear, 2),
        (SuspensionSecondary, 4),
        (SuspensionPrimary, 4),
        (TrackInput, 8),
        (ComfortContinuous, 3),
    ];
    let mut channels = Vec::new();
    for (g, n) in groups {
        for i in 0..n {
            channels.push(Channel {
                name: format!(
                    "{}_{i}",
                    g.topic().trim_start_matches('/').replace('/', "_")
                ),
                group: g,
                field: format!("f{i}"),
                unit: "m",
            });
        }
    }
    TraceLayout {
        channels,
        positions: vec![("centre".into(), 12.5)],
        sample_rate_hz: 1000.0,
    }
}

fn drive(sink: &mut dyn TraceSink, layout: &TraceLayout) {
    sink.begin(&RunInfo::default(), layout).unwrap();
    let mut v = vec![0.0; layout.channels.len()];
    for k in 0..10_000 {
        let t = k as f64 * 1e-3;
        for (i, x) in v.iter_mut().enumerate() {
            *x = (t * (1.0 + i as f64)).sin() * 0.123_456_789;
        }
        sink.sample(t, &v).unwrap();
    }
    sink.finish(&RunSummary::default()).unwrap();
}

fn sinks(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let lay = layout();
    let mut g = c.benchmark_group("sink_10k_samples_32ch");
    g.sample_size(10);
    g.bench_function("mcap_every_sample", |b| {
        b.iter(|| {
            let path = dir.path().join("a.mcap");
            let mut s = McapSink::create(&path, McapOptions::default()).unwrap();
            drive(&mut s, &lay);
            s.close().unwrap();
        })
    });
    g.bench_function("mcap_decimated_1000_to_200", |b| {
        b.iter(|| {
            let options = McapOptions {
                rate_hz: Some(200.0),
                topic_prefix: String::new(),
            };
            let mut s = McapSink::create(&dir.path().join("b.mcap"), options).unwrap();
            drive(&mut s, &lay);
            s.close().unwrap();
        })
    });
    g.bench_function("csv", |b| {
        b.iter(|| {
            let mut s = CsvSink::create(&dir.path().join("c.csv")).unwrap();
            drive(&mut s, &lay);
        })
    });
    g.finish();
}

criterion_group!(benches, sinks);
criterion_main!(benches);
