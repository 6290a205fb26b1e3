//! Criterion benchmarks of the time-history writers: one chunk of the reference case's
//! channels (all of them, [`CHUNK_SAMPLES`] samples) into `timeseries.csv` and
//! `timeseries.parquet`. Throughput is in bytes of f64 samples handed over, so criterion
//! prints the writing speed per MB of simulated data.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use locodyn::case::Case;
use locodyn::simulation::{CHUNK_SAMPLES, ExternalInputs, SampleSink, Simulation};
use locodyn_io::sinks::{CsvSink, ParquetSink};

/// The reference case's channel descriptions and one chunk of smooth, non-trivial values
/// (magnitudes from µm to kN, so the float formatting sees real exponents).
fn reference_chunk() -> (Vec<locodyn::channels::ChannelDesc>, Vec<f64>, Vec<Vec<f64>>) {
    let sim = Simulation::from_case(&Case::default(), &ExternalInputs::default()).unwrap();
    let channels = sim.system.channel_descs();
    let time: Vec<f64> = (0..CHUNK_SAMPLES).map(|i| i as f64 * 2e-4).collect();
    let columns = (0..channels.len())
        .map(|c| {
            let scale = 10f64.powi((c % 12) as i32 - 6);
            time.iter()
                .map(|t| scale * (1.0 + (t * (50.0 + c as f64)).sin()))
                .collect()
        })
        .collect();
    (channels, time, columns)
}

fn sinks(c: &mut Criterion) {
    let (channels, time, columns) = reference_chunk();
    let bytes = (8 * time.len() * (columns.len() + 1)) as u64;
    let dir = tempfile::tempdir().unwrap();
    let mut group = c.benchmark_group("output");
    group.throughput(Throughput::Bytes(bytes));
    group.sample_size(20);
    group.bench_function(format!("csv_chunk_{}_channels", channels.len()), |b| {
        let mut sink = CsvSink::new(&dir.path().join("timeseries.csv"));
        sink.begin(&channels).unwrap();
        b.iter(|| {
            sink.write_chunk(black_box(&time), black_box(&columns))
                .unwrap()
        });
        sink.finish().unwrap();
    });
    group.bench_function(format!("parquet_chunk_{}_channels", channels.len()), |b| {
        let mut sink = ParquetSink::new(&dir.path().join("timeseries.parquet"), Vec::new());
        sink.begin(&channels).unwrap();
        b.iter(|| {
            sink.write_chunk(black_box(&time), black_box(&columns))
                .unwrap()
        });
        sink.finish().unwrap();
    });
    group.finish();
}

criterion_group!(benches, sinks);
criterion_main!(benches);
