//! End-to-end tests of the `locodyn` binary: the bad-input corpus (exit 2, key named, no panic,
//! nothing left behind), a short run's outputs, and `init` round trips.

use std::path::Path;
use std::process::Command;

fn locodyn(args: &[&str], cwd: &Path) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_locodyn"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run locodyn");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Each broken case must exit with status 2, name the offending key in the message, never
/// panic, and leave no output folder (complete or partial) behind.
#[test]
fn bad_input_corpus() {
    let corpus: &[(&str, &str, &str)] = &[
        ("syntax_error", "[run\nspeed_kmh = 80\n", "case file"),
        (
            "unknown_key",
            "[track]\npad_stifness_n_m = 6.5e7\n",
            "pad_stifness_n_m",
        ),
        (
            "negative_mass",
            "[vehicle.single_wheel]\nunsprung_mass_kg = -1200.0\n",
            "vehicle.single_wheel.unsprung_mass_kg",
        ),
        (
            "zero_sleeper_spacing",
            "[track]\nsleeper_spacing_m = 0.0\n",
            "track.sleeper_spacing_m",
        ),
        ("nan_speed", "[run]\nspeed_kmh = nan\n", "run.speed_kmh"),
        (
            "flat_longer_than_circumference",
            "[[defects]]\nwheel = 1\nlength_mm = 5000.0\n",
            "defects[0].length_mm",
        ),
        ("zero_speed", "[run]\nspeed_kmh = 0.0\n", "run.speed_kmh"),
        (
            "wrong_type",
            "[run]\nduration_s = \"long\"\n",
            "run.duration_s",
        ),
        (
            "missing_profile_file",
            "[irregularity]\nkind = \"measured\"\nfile = \"no-such-profile.csv\"\n",
            "irregularity.file",
        ),
        (
            "empty_profile_file",
            "[irregularity]\nkind = \"measured\"\nfile = \"empty.csv\"\n",
            "irregularity.file",
        ),
        (
            "defect_on_missing_wheel",
            "[[defects]]\nwheel = 7\nlength_mm = 30.0\n",
            "defects[0].wheel",
        ),
        (
            "odd_sleeper_count",
            "[track]\nsleeper_count = 127\n",
            "track.sleeper_count",
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("empty.csv"), "").unwrap();
    for (name, text, key) in corpus {
        let file = dir.path().join(format!("{name}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = dir.path().join(format!("out-{name}"));
        let (code, _stdout, stderr) = locodyn(
            &[
                "run",
                file.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            dir.path(),
        );
        assert_eq!(code, 2, "{name}: exit status {code}, stderr: {stderr}");
        assert!(
            stderr.contains(key),
            "{name}: message must name `{key}`: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{name}: panic: {stderr}");
        assert!(!out.exists(), "{name}: output folder left behind");
    }
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("partial"))
        .collect();
    assert!(
        leftovers.is_empty(),
        "partial output folders left: {leftovers:?}"
    );
    // A bad --set is a bad case too.
    let (code, _, stderr) = locodyn(&["run", "--set", "run.time_step_s=-1"], dir.path());
    assert_eq!(code, 2);
    assert!(stderr.contains("run.time_step_s"), "{stderr}");
}

/// A short run writes every promised file; summary.json has the fields of its schema (docs/architecture.md).
#[test]
fn short_run_writes_results() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("res");
    let (code, stdout, stderr) = locodyn(
        &[
            "run",
            "--out",
            out.to_str().unwrap(),
            "--set",
            "run.duration_s=0.8",
            "--set",
            "run.settle_time_s=0.2",
        ],
        dir.path(),
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("wheel_1_rail_force_n"), "{stdout}");
    for f in [
        "summary.json",
        "timeseries.csv",
        "spectra.csv",
        "case.toml",
        "report.html",
        "plots/wheel_1_rail_force_n_time.svg",
        "plots/wheel_1_rail_force_n_time.png",
        "plots/wheel_1_rail_force_n_spectrum.svg",
    ] {
        assert!(out.join(f).exists(), "missing {f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "locodyn_version",
        "case",
        "speed_kmh",
        "duration_s",
        "distance_m",
        "wheel_rotation_hz",
        "wheels",
        "performance",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    // The reference locomotive: 6 wheelsets, two wheels each, carry its 150 t.
    let wheels = summary["wheels"].as_array().unwrap();
    assert_eq!(wheels.len(), 6);
    let total: f64 = wheels
        .iter()
        .map(|w| w["force_n"]["static"].as_f64().unwrap())
        .sum();
    assert!(
        (2.0 * total / (150_000.0 * 9.80665) - 1.0).abs() < 1e-6,
        "static sum {total}"
    );
    let w = &wheels[0]["force_n"];
    let static_n = w["static"].as_f64().unwrap();
    assert!(w["max"].as_f64().unwrap() > static_n && w["min"].as_f64().unwrap() < static_n);
    assert!(summary["performance"]["vehicle_steps"].as_u64().unwrap() == 16000);
    // The resolved case reproduces the run's case.
    let (code, _, stderr) = locodyn(
        &[
            "run",
            out.join("case.toml").to_str().unwrap(),
            "--out",
            dir.path().join("again").to_str().unwrap(),
            "-q",
        ],
        dir.path(),
    );
    assert_eq!(code, 0, "{stderr}");
    let again: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("again/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        again["wheels"], summary["wheels"],
        "same case, bit-identical results"
    );
}

/// `locodyn init` writes a commented case that runs as it is.
#[test]
fn init_writes_a_commented_runnable_case() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("case.toml");
    let (code, _, stderr) = locodyn(&["init", "-o", file.to_str().unwrap()], dir.path());
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("# Rail pad stiffness [N/m]"), "{text}");
    assert!(text.contains("Zhai, Wang & Lin (2004)"));
    let (code, _, stderr) = locodyn(
        &[
            "run",
            file.to_str().unwrap(),
            "--set",
            "run.duration_s=0.6",
            "--set",
            "run.settle_time_s=0.1",
            "-q",
            "--out",
            dir.path().join("o").to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(code, 0, "{stderr}");
}
