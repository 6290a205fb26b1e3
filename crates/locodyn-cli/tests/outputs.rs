//! The `[output]` table, the streamed time histories (CSV and Parquet), `--json`, and memory
//! that does not grow with the duration.

use std::fs::File;
use std::path::Path;
use std::process::{Command, Output};

use arrow_array::{Array, Float64Array};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

fn locodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_locodyn"))
        .args(args)
        .output()
        .expect("run locodyn")
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "status {:?}: {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Reads timeseries.csv: header and columns.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols = vec![Vec::new(); header.len()];
    for l in lines {
        for (c, v) in cols.iter_mut().zip(l.split(',')) {
            c.push(v.parse::<f64>().unwrap());
        }
    }
    (header, cols)
}

const SHORT: [&str; 4] = [
    "--set",
    "run.duration_s=0.3",
    "--set",
    "run.settle_time_s=0.1",
];

/// A Parquet time history of a reference-case run, read back with the arrow reader, holds the
/// same channels and values as the CSV of the same run (the CSV rounds to 8 significant
/// digits, so to 6e-8 relative), with each column's unit in its metadata and the case in the
/// file's metadata; both start at t = 0.
#[test]
fn parquet_equals_csv_of_a_reference_run() {
    let dir = tempfile::tempdir().unwrap();
    let (csv_dir, pq_dir) = (dir.path().join("csv"), dir.path().join("pq"));
    let all = "output.channels=[\"*\"]";
    let mut a = vec![
        "run",
        "-q",
        "--out",
        csv_dir.to_str().unwrap(),
        "--set",
        all,
    ];
    a.extend(SHORT);
    a.extend(["--set", "output.plots=none"]);
    ok(&locodyn(&a));
    let mut b = vec!["run", "-q", "--out", pq_dir.to_str().unwrap(), "--set", all];
    b.extend(SHORT);
    b.extend([
        "--set",
        "output.time_history=parquet",
        "--set",
        "output.plots=none",
    ]);
    ok(&locodyn(&b));
    assert!(!pq_dir.join("timeseries.csv").exists());
    let (header, csv) = read_csv(&csv_dir.join("timeseries.csv"));
    assert!(header.len() > 100, "every channel: {}", header.len());

    let builder = ParquetRecordBatchReaderBuilder::try_new(
        File::open(pq_dir.join("timeseries.parquet")).unwrap(),
    )
    .unwrap();
    let kv = builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .cloned()
        .unwrap();
    let meta = |k: &str| {
        kv.iter()
            .find(|e| e.key == k)
            .and_then(|e| e.value.clone())
            .unwrap_or_else(|| panic!("no {k}"))
    };
    assert_eq!(meta("locodyn.case_name"), "reference");
    assert_eq!(meta("locodyn.statistics_from_s"), "0.1");
    assert!(meta("locodyn.case_toml").contains("[output]"));
    let schema = builder.schema().clone();
    let names: Vec<String> = schema.fields().iter().map(|f| f.name().clone()).collect();
    assert_eq!(names, header);
    let unit = |name: &str| {
        schema
            .field_with_name(name)
            .unwrap()
            .metadata()
            .get("unit")
            .cloned()
            .unwrap()
    };
    assert_eq!(unit("time_s"), "s");
    assert_eq!(unit("wheel_1_rail_force_n"), "N");
    assert_eq!(unit("car_body_acceleration_m_s2"), "m/s²");
    assert_eq!(unit("bearing_1_de_damage_ratio_lp"), "1");
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for batch in builder.build().unwrap() {
        let batch = batch.unwrap();
        for (c, col) in cols.iter_mut().zip(batch.columns()) {
            let a = col.as_any().downcast_ref::<Float64Array>().unwrap();
            c.extend((0..a.len()).map(|i| a.value(i)));
        }
    }
    assert_eq!(cols[0].len(), csv[0].len());
    assert_eq!(cols[0][0], 0.0, "the time history starts at t = 0");
    assert_eq!(cols[0].len(), 1501, "0.3 s at 2e-4 s, both ends");
    let mut worst = 0.0_f64;
    for (p, c) in cols.iter().zip(&csv) {
        for (x, y) in p.iter().zip(c) {
            let scale = x.abs().max(1e-300);
            worst = worst.max((x - y).abs() / scale);
        }
    }
    assert!(worst < 6e-8, "largest relative difference {worst:e}");
}

/// `[output]` chooses what is written: a glob selects the CSV columns; `none` formats, no
/// spectra and no plots write nothing of those; the deprecated `run.output_interval_s` still
/// sets the interval (with a warning); a blank pattern exits 2 naming the key.
#[test]
fn output_table_selects_channels_and_formats() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sel");
    let mut a = vec![
        "run",
        "-q",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "output.channels=[\"wheel_1_*\", \"bearing_1_de_f?_n\"]",
        "--set",
        "output.plots=all",
        "--set",
        "run.output_interval_s=1e-3",
    ];
    a.extend(SHORT);
    let o = locodyn(&a);
    ok(&o);
    assert!(String::from_utf8_lossy(&o.stderr).contains("output.interval_s"));
    let (header, cols) = read_csv(&out.join("timeseries.csv"));
    assert_eq!(
        header,
        [
            "time_s",
            "wheel_1_rail_force_n",
            "wheel_1_rail_displacement_m",
            "wheel_1_excitation_m",
            "wheel_1_creep_force_n",
            "bearing_1_de_fx_n",
            "bearing_1_de_fz_n"
        ]
    );
    assert_eq!(cols[0].len(), 301, "1e-3 s over 0.3 s from t = 0");
    assert!((cols[0][1] - 1e-3).abs() < 1e-12);
    // plots = all: every recorded channel has its three figures in SVG and PNG.
    for name in &header[1..] {
        for kind in ["time", "zoom", "spectrum"] {
            for ext in ["svg", "png"] {
                let f = out.join(format!("plots/{name}_{kind}.{ext}"));
                assert!(f.exists(), "{}", f.display());
            }
        }
    }
    let spectra = std::fs::read_to_string(out.join("spectra.csv")).unwrap();
    assert!(spectra.starts_with("frequency_hz,wheel_1_rail_force_n_amplitude"));
    let desc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("output.json")).unwrap()).unwrap();
    assert_eq!(desc["statistics_from_s"], 0.1);
    assert_eq!(desc["time_history_from_s"], 0.0);
    assert_eq!(desc["columns"][0]["unit"], "N");

    let none = dir.path().join("none");
    let mut b = vec![
        "run",
        "-q",
        "--out",
        none.to_str().unwrap(),
        "--set",
        "output.time_history=none",
        "--set",
        "output.spectra=false",
        "--set",
        "output.plots=none",
    ];
    b.extend(SHORT);
    ok(&locodyn(&b));
    for f in [
        "timeseries.csv",
        "timeseries.parquet",
        "spectra.csv",
        "plots",
    ] {
        assert!(!none.join(f).exists(), "{f} written");
    }
    assert!(none.join("summary.json").exists() && none.join("report.html").exists());

    let bad = dir.path().join("bad");
    let mut c = vec![
        "run",
        "-q",
        "--out",
        bad.to_str().unwrap(),
        "--set",
        "output.channels=[\"wheel_1_*\", \" \"]",
    ];
    c.extend(SHORT);
    let o = locodyn(&c);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("output.channels[1]"));
    assert!(!bad.exists());
}

/// The default output of a locomotive run is the key channels of the paper's Figures 5–9
/// (selected by description), and `--json` prints exactly summary.json on stdout.
#[test]
fn default_channels_and_json_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("j");
    let mut a = vec!["run", "--json", "--out", out.to_str().unwrap()];
    a.extend(SHORT);
    let o = locodyn(&a);
    ok(&o);
    let printed: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(printed, file);
    assert_eq!(printed["case"], "reference");
    let (header, _) = read_csv(&out.join("timeseries.csv"));
    assert_eq!(
        header,
        [
            "time_s",
            "wheel_1_rail_force_n",
            "car_body_acceleration_m_s2",
            "wheelset_1_acceleration_m_s2",
            "gear_1_mesh_force_n",
            "motor_1_acceleration_m_s2",
            "bearing_1_de_fx_n",
            "bearing_1_de_fz_n",
            "bearing_1_de_roller_1_load_n",
            "bearing_1_de_damage_ratio_lp",
            "bearing_1_de_damage_ratio_iso"
        ]
    );
}

/// Peak resident memory (VmHWM, kB) of a `locodyn run` child, read from /proc while it runs.
fn peak_rss_kb(args: &[&str]) -> u64 {
    let mut child = Command::new(env!("CARGO_BIN_EXE_locodyn"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let status_path = format!("/proc/{}/status", child.id());
    let mut peak = 0;
    loop {
        if let Ok(text) = std::fs::read_to_string(&status_path)
            && let Some(line) = text.lines().find(|l| l.starts_with("VmHWM:"))
        {
            let kb: u64 = line
                .split_whitespace()
                .nth(1)
                .and_then(|v| v.parse().ok())
                .unwrap_or(0);
            peak = peak.max(kb);
        }
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success());
            return peak;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// A 600 s single-wheel run streams its time history to disk: its peak memory is that of a
/// 60 s run (within 25 % and 4 MB; keeping the samples in memory would need 10× the 60 s
/// run's samples). On the default FRA class-6 rail: the 600 s run's 13.3 km sample is made in
/// blocks (docs/dynamics.md §5.4), so beyond the 8 bytes a point of the sample itself (1 MB
/// here) it holds no more than the 60 s run; before, one inverse FFT of the whole distance
/// grew the peak by about 1.6 MB per km. Linux only (reads /proc).
#[test]
fn memory_does_not_grow_with_duration() {
    if !Path::new("/proc/self/status").exists() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let run = |duration: &str| {
        let out = dir.path().join(duration);
        let d = format!("run.duration_s={duration}");
        peak_rss_kb(&[
            "run",
            "-q",
            "--out",
            out.to_str().unwrap(),
            "--set",
            "vehicle.model=single-wheel",
            "--set",
            &d,
            "--set",
            "numerics.time_step_s=1e-4",
            "--set",
            "output.interval_s=1e-3",
            "--set",
            "output.channels=[\"*\"]",
        ])
    };
    let short = run("60");
    let long = run("600");
    assert!(short > 0);
    assert!(
        (long as f64) < 1.25 * short as f64 + 4096.0,
        "peak RSS 600 s: {long} kB, 60 s: {short} kB"
    );
    eprintln!("peak RSS: 60 s {short} kB, 600 s {long} kB");
}
