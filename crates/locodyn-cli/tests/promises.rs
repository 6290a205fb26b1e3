//! What README and docs promise about the command line, checked through the binary: a study
//! whose one case fails (exit 3, `error.txt`, the other cases complete), summary.json's `gears`,
//! `bearings` and `mesh_frequency_hz`, the duty-cycle files, `init --preset healthy`,
//! `bearing rating` and `presets` against the NTN catalogue, the built-in `paper` study against
//! `run`, `seed_mode = "per-case"`, `--seeds`, `SLURM_ARRAY_TASK_STEP` and a shared-folder
//! `merge`. Runs are tenths of a second of simulated time.

use std::path::Path;

mod common;
use common::{locodyn, locodyn_env};

fn json(path: &Path) -> serde_json::Value {
    let text =
        std::fs::read_to_string(path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

/// Rows of a CSV file as strings (header first), lines starting with `#` skipped.
fn csv_rows(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("reading {}: {e}", path.display()))
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn column(rows: &[Vec<String>], name: &str) -> usize {
    rows[0]
        .iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", rows[0]))
}

/// A study with one case built to trip the contact guard (a 0.15 mm limit, below the 30 mm
/// flat's impact compression): exit 3, the failed case's folder holds `error.txt` saying where
/// (wheel 1), when (t = … s) and what to change, and the other two cases complete with their
/// summaries and table rows.
#[test]
fn a_study_with_one_failing_case_finishes_the_others() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("one-fails.toml"),
        "name = \"one-fails\"\n\
         set = [\"run.duration_s=0.3\", \"run.settle_time_s=0.05\", \
                \"vehicle.locomotive.motor_bearings.model=linear\"]\n\
         [grid]\n\"numerics.max_contact_compression_m\" = [2e-3, 1.5e-4, 1e-3]\n",
    )
    .unwrap();
    let out = dir.path().join("res");
    let (code, _, stderr) = locodyn(
        &[
            "study",
            "one-fails.toml",
            "--out",
            out.to_str().unwrap(),
            "-q",
            "-j",
            "2",
        ],
        dir.path(),
    );
    assert_eq!(code, 3, "{stderr}");
    assert!(
        stderr.contains("1 case(s) failed: one-fails_0001") && stderr.contains("error.txt"),
        "{stderr}"
    );
    let failed = out.join("cases/one-fails_0001");
    let error = std::fs::read_to_string(failed.join("error.txt")).unwrap();
    assert!(error.contains("numerical failure at t = "), "{error}");
    let t: f64 = error
        .split("at t = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap();
    assert!(t > 0.0 && t < 0.3, "the time is within the run: {t} s");
    for needle in [
        "wheel 1",
        "limit 0.150 mm",
        "numerics.max_contact_compression_m",
    ] {
        assert!(error.contains(needle), "error.txt names {needle}: {error}");
    }
    assert!(!failed.join("summary.json").exists());
    for ok in ["one-fails_0000", "one-fails_0002"] {
        let s = json(&out.join("cases").join(ok).join("summary.json"));
        assert!(
            s["wheels"][0]["force_n"]["rms"].as_f64().unwrap() > 1e5,
            "{ok}"
        );
    }
    let rows = csv_rows(&out.join("study.csv"));
    let status = column(&rows, "status");
    let statuses: Vec<&str> = rows[1..].iter().map(|r| r[status].as_str()).collect();
    assert_eq!(statuses, ["ok", "failed", "ok"]);
}

/// The same study run in two shards and merged: the failed case is `failed` in the merged
/// table as in the unsharded run (not `missing`), its error.txt is copied beside the finished
/// cases, and study.csv, study.json and points.csv equal the unsharded run's byte for byte
/// (docs/studies.md); the merge exits 3 as the study does. A Slurm array whose one task exits 3
/// is this case.
#[test]
fn merged_shards_keep_a_failed_case() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("one-fails.toml"),
        "name = \"one-fails\"\n\
         set = [\"run.duration_s=0.3\", \"run.settle_time_s=0.05\", \
                \"vehicle.locomotive.motor_bearings.model=linear\"]\n\
         [grid]\n\"numerics.max_contact_compression_m\" = [2e-3, 1.5e-4, 1e-3]\n",
    )
    .unwrap();
    let study = |extra: &[&str], out: &str| {
        let mut args = vec!["study", "one-fails.toml", "--out", out, "-q", "-j", "1"];
        args.extend_from_slice(extra);
        locodyn(&args, dir.path())
    };
    let (code, _, stderr) = study(&[], "whole");
    assert_eq!(code, 3, "{stderr}");
    // Case 1 (the failing one) is in shard 2/2.
    let (code, _, stderr) = study(&["--shard", "1/2"], "shard-1");
    assert_eq!(code, 0, "{stderr}");
    let (code, _, stderr) = study(&["--shard", "2/2"], "shard-2");
    assert_eq!(code, 3, "{stderr}");
    // The merge writes the whole table and, like the study, exits 3 naming the failed case.
    let (code, _, stderr) = locodyn(
        &["merge", "shard-1", "shard-2", "--out", "merged", "-q"],
        dir.path(),
    );
    assert_eq!(code, 3, "{stderr}");
    assert!(
        stderr.contains("1 case(s) failed: one-fails_0001"),
        "{stderr}"
    );
    let merged = dir.path().join("merged");
    let rows = csv_rows(&merged.join("study.csv"));
    let status = column(&rows, "status");
    let statuses: Vec<&str> = rows[1..].iter().map(|r| r[status].as_str()).collect();
    assert_eq!(statuses, ["ok", "failed", "ok"]);
    assert!(merged.join("cases/one-fails_0001/error.txt").is_file());
    for f in ["study.csv", "study.json", "points.csv"] {
        let a = std::fs::read(dir.path().join("whole").join(f)).unwrap();
        let b = std::fs::read(merged.join(f)).unwrap();
        assert!(
            a == b,
            "{f} of the merged shards differs from the unsharded run"
        );
    }
}

/// summary.json's `mesh_frequency_hz`, `gears` and `bearings` (docs/architecture.md) and the
/// duty-cycle files of a short reference run (12 roller bearings, 6 gears): f_w = v/(2πR) with
/// R = 0.625 m and f_m = 120·f_w (the 120-tooth gear wheel); every gear's mean mesh force times
/// the pinion base radius r_b = 23·8 mm·cos 20°/2 carries the mean motor torque (docs/model.md
/// §2–4; within 1 %); every bearing's life is its distance over its Miner damage; the duty
/// cycle of every bearing (recorded from the settle time, like the lives) has time shares
/// adding to 1, the rotor's revolutions (120/23 per wheel revolution, within 1 %) and a header
/// naming the bearing.
#[test]
fn summary_gears_bearings_and_duty_cycles() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let (code, _, stderr) = locodyn(
        &[
            "run",
            "-q",
            "--out",
            out.to_str().unwrap(),
            "--set",
            "run.duration_s=0.4",
            "--set",
            "run.settle_time_s=0.1",
        ],
        dir.path(),
    );
    assert_eq!(code, 0, "{stderr}");
    let s = json(&out.join("summary.json"));
    let fw = s["wheel_rotation_hz"].as_f64().unwrap();
    let fw_expected = 80.0 / 3.6 / (2.0 * std::f64::consts::PI * 0.625);
    assert!(
        (fw / fw_expected - 1.0).abs() < 1e-12,
        "{fw} vs {fw_expected}"
    );
    let fm = s["mesh_frequency_hz"].as_f64().unwrap();
    assert!((fm / (120.0 * fw) - 1.0).abs() < 1e-12, "{fm}");
    let torque = s["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "motor_torque_nm")
        .map(|c| c["mean"].as_f64().unwrap())
        .expect("motor_torque_nm channel");
    let base_radius = 0.5 * 23.0 * 8e-3 * 20f64.to_radians().cos();
    let gears = s["gears"].as_array().unwrap();
    assert_eq!(gears.len(), 6);
    for (i, g) in gears.iter().enumerate() {
        assert_eq!(g["id"], (i + 1).to_string());
        let f = &g["mesh_force_n"];
        let mean = f["mean"].as_f64().unwrap();
        assert!(
            (mean * base_radius / torque - 1.0).abs() < 0.01,
            "gear {}: {mean} N × {base_radius} m vs {torque} N·m",
            i + 1
        );
        let (min, max, rms) = (
            f["min"].as_f64().unwrap(),
            f["max"].as_f64().unwrap(),
            f["rms"].as_f64().unwrap(),
        );
        assert!(min <= mean && mean <= max && rms >= mean.abs());
    }
    let bearings = s["bearings"].as_array().unwrap();
    assert_eq!(bearings.len(), 12);
    let distance_km = s["distance_m"].as_f64().unwrap() / 1e3;
    let stats_km = distance_km * (0.4 - 0.1) / 0.4;
    for (i, b) in bearings.iter().enumerate() {
        let (motor, end) = (i / 2 + 1, ["de", "nde"][i % 2]);
        assert_eq!(b["id"], format!("{motor}-{end}"));
        let designation = ["NU 2214 EG15", "NU 214 EG15"][i % 2];
        assert_eq!(b["designation"], designation);
        for method in ["lundberg_palmgren", "iso281"] {
            let m = &b[method];
            let damage = m["damage"].as_f64().unwrap();
            let life = m["life_km"].as_f64().unwrap();
            // Life mileage = distance of the statistics window per unit damage (docs/model.md §6).
            assert!(
                (life * damage / stats_km - 1.0).abs() < 1e-3,
                "{motor}-{end} {method}: {life} km × {damage} vs {stats_km} km"
            );
            assert!(
                m["mean_damage_ratio"].as_f64().unwrap() <= m["max_damage_ratio"].as_f64().unwrap()
            );
            assert!(m["life_revolutions"].as_f64().unwrap() > 0.0);
        }
        let duty = out.join(format!("duty_cycle_bearing_{motor}-{end}.csv"));
        let text = std::fs::read_to_string(&duty).unwrap();
        assert!(
            text.lines()
                .take(5)
                .any(|l| l.starts_with('#') && l.contains(designation)),
            "{}: header names the bearing",
            duty.display()
        );
        let rows = csv_rows(&duty);
        let sum = |name: &str| -> f64 {
            let c = column(&rows, name);
            rows[1..].iter().map(|r| r[c].parse::<f64>().unwrap()).sum()
        };
        let total = sum("time_fraction");
        assert!(
            (total - 1.0).abs() < 1e-6,
            "{}: time shares add to {total}",
            duty.display()
        );
        // The rotor turns 120/23 times per wheel revolution over the 0.3 s after settling.
        let revolutions = sum("revolutions");
        let expected = fw * 120.0 / 23.0 * (0.4 - 0.1);
        assert!(
            (revolutions / expected - 1.0).abs() < 0.01,
            "{}: {revolutions} revolutions vs {expected}",
            duty.display()
        );
    }
}

/// `init --preset healthy` writes a complete case without a flat that runs.
#[test]
fn init_preset_healthy_runs_without_a_flat() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, stderr) = locodyn(
        &["init", "--preset", "healthy", "-o", "healthy.toml"],
        dir.path(),
    );
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(dir.path().join("healthy.toml")).unwrap();
    assert!(
        text.lines().any(|l| l == "defects = []") && !text.contains("\n[[defects]]"),
        "no flat in the healthy preset"
    );
    let (code, _, stderr) = locodyn(
        &[
            "run",
            "healthy.toml",
            "-q",
            "--out",
            "h",
            "--set",
            "run.duration_s=0.3",
            "--set",
            "run.settle_time_s=0.1",
            "--set",
            "vehicle.locomotive.motor_bearings.model=linear",
        ],
        dir.path(),
    );
    assert_eq!(code, 0, "{stderr}");
    let resolved = std::fs::read_to_string(dir.path().join("h/case.toml")).unwrap();
    assert!(
        resolved.lines().any(|l| l == "defects = []") && !resolved.contains("\n[[defects]]"),
        "{resolved}"
    );
    assert_eq!(json(&dir.path().join("h/summary.json"))["case"], "healthy");
}

/// `bearing rating` against the NTN catalogue (docs/bearing.md §3: NU 2214 EG15 C = 160 kN,
/// C0 = 202 kN, Cu = 24.6 kN; NU 214 EG15 C = 119 kN; FTF 0.4239, BPFO 7.206, BPFI 9.794,
/// 2·BSF 6.414): C and C0 within 1 %, Cu within 0.5 %, the factors within 0.1 %
/// (docs/validation.md "Bearing"); `bearing presets` lists both.
#[test]
fn bearing_rating_and_presets_against_the_catalogue() {
    let dir = tempfile::tempdir().unwrap();
    let (code, stdout, stderr) = locodyn(
        &["bearing", "rating", "--preset", "NU2214EG15", "--json"],
        dir.path(),
    );
    assert_eq!(code, 0, "{stderr}");
    let r: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let near = |key: &str, want: f64, tol: f64| {
        let got = r[key].as_f64().unwrap_or_else(|| panic!("{key} in {r}"));
        assert!((got / want - 1.0).abs() < tol, "{key}: {got} vs {want}");
    };
    near("dynamic_rating_n", 160e3, 0.01);
    near("fatigue_limit_n", 24.6e3, 0.005);
    let f = &r["factors_per_shaft_frequency"];
    for (k, want) in [
        ("ftf", 0.4239),
        ("bpfo", 7.206),
        ("bpfi", 9.794),
        ("two_bsf", 6.414),
    ] {
        let got = f[k].as_f64().unwrap();
        assert!((got / want - 1.0).abs() < 1e-3, "{k}: {got} vs {want}");
    }
    let c0 = r
        .as_object()
        .unwrap()
        .iter()
        .find(|(k, _)| k.starts_with("static_rating"))
        .and_then(|(_, v)| v.as_f64())
        .expect("a static rating");
    assert!((c0 / 202e3 - 1.0).abs() < 0.01, "C0 {c0}");
    let (code, stdout, stderr) = locodyn(
        &["bearing", "rating", "--preset", "NU214EG15", "--json"],
        dir.path(),
    );
    assert_eq!(code, 0, "{stderr}");
    let r: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let c = r["dynamic_rating_n"].as_f64().unwrap();
    assert!((c / 119e3 - 1.0).abs() < 0.01, "NU 214 EG15 C {c}");
    let (code, stdout, stderr) = locodyn(&["bearing", "presets"], dir.path());
    assert_eq!(code, 0, "{stderr}");
    for d in ["NU 214 EG15", "NU 2214 EG15"] {
        assert!(stdout.contains(d), "{stdout}");
    }
}

/// `study paper` expands to the paper's 10 cases (healthy and 0–50 mm at 80 km/h, 30 mm at
/// 40–70 km/h; docs/studies.md), and its 30 mm, 80 km/h case gives the numbers of `run` with
/// the same settings, bit for bit.
#[test]
fn paper_study_has_ten_cases_with_the_numbers_of_run() {
    let dir = tempfile::tempdir().unwrap();
    let short = [
        "--set",
        "run.duration_s=0.25",
        "--set",
        "run.settle_time_s=0.05",
        "--set",
        "vehicle.locomotive.motor_bearings.model=linear",
    ];
    let mut args = vec!["study", "paper", "--out", "paper", "-q", "-j", "2"];
    args.extend(short);
    let (code, _, stderr) = locodyn(&args, dir.path());
    assert_eq!(code, 0, "{stderr}");
    let rows = csv_rows(&dir.path().join("paper/study.csv"));
    assert_eq!(rows.len() - 1, 10, "ten cases");
    let (v, l, case) = (
        column(&rows, "speed_kmh"),
        column(&rows, "flat_length_mm"),
        column(&rows, "case"),
    );
    let mut points: Vec<(String, String)> = rows[1..]
        .iter()
        .map(|r| (r[l].clone(), r[v].clone()))
        .collect();
    points.sort();
    points.dedup();
    let want: Vec<(String, String)> = [
        ("0", "80"),
        ("10", "80"),
        ("20", "80"),
        ("30", "40"),
        ("30", "50"),
        ("30", "60"),
        ("30", "70"),
        ("30", "80"),
        ("40", "80"),
        ("50", "80"),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    assert_eq!(points, want, "the paper's grid points");
    let row = rows[1..]
        .iter()
        .find(|r| r[l] == "30" && r[v] == "80")
        .unwrap();
    let study = json(
        &dir.path()
            .join("paper/cases")
            .join(&row[case])
            .join("summary.json"),
    );
    let mut args = vec!["run", "-q", "--out", "single"];
    args.extend(short);
    let (code, _, stderr) = locodyn(&args, dir.path());
    assert_eq!(code, 0, "{stderr}");
    let single = json(&dir.path().join("single/summary.json"));
    for key in [
        "wheels",
        "gears",
        "bearings",
        "channels",
        "mesh_frequency_hz",
        "distance_m",
    ] {
        assert_eq!(study[key], single[key], "{key}");
    }
}

/// A study with `seeds = 2`: `paired` (the default) gives every grid point the same two track
/// samples, `seed_mode = "per-case"` a different sample for every case; `--seeds 3` overrides
/// the file's count. Seeds are the study seed's SplitMix64 derivation (checked against the
/// published vector in the library), here only their pattern.
#[test]
fn seed_modes_and_the_seeds_flag() {
    let dir = tempfile::tempdir().unwrap();
    let study = |mode: &str| {
        format!(
            "name = \"seeded\"\nseeds = 2\n{mode}\
             set = [\"run.duration_s=0.2\", \"run.settle_time_s=0.05\", \
                    \"vehicle.locomotive.motor_bearings.model=linear\"]\n\
             [grid]\n\"run.speed_kmh\" = [60, 80]\n"
        )
    };
    std::fs::write(dir.path().join("paired.toml"), study("")).unwrap();
    std::fs::write(
        dir.path().join("per-case.toml"),
        study("seed_mode = \"per-case\"\n"),
    )
    .unwrap();
    let seeds_of = |file: &str, out: &str, extra: &[&str]| -> Vec<(String, String)> {
        let mut args = vec!["study", file, "--out", out, "-q", "-j", "2"];
        args.extend(extra);
        let (code, _, stderr) = locodyn(&args, dir.path());
        assert_eq!(code, 0, "{file}: {stderr}");
        let rows = csv_rows(&dir.path().join(out).join("study.csv"));
        let (v, s) = (
            column(&rows, "speed_kmh"),
            column(&rows, "irregularity_seed"),
        );
        rows[1..]
            .iter()
            .map(|r| (r[v].clone(), r[s].clone()))
            .collect()
    };
    let paired = seeds_of("paired.toml", "p", &[]);
    assert_eq!(paired.len(), 4);
    let at = |rows: &[(String, String)], v: &str| -> Vec<String> {
        let mut s: Vec<String> = rows
            .iter()
            .filter(|r| r.0 == v)
            .map(|r| r.1.clone())
            .collect();
        s.sort();
        s
    };
    assert_eq!(
        at(&paired, "60"),
        at(&paired, "80"),
        "paired: the same samples"
    );
    assert_ne!(at(&paired, "60")[0], at(&paired, "60")[1]);
    let per_case = seeds_of("per-case.toml", "c", &[]);
    let mut all: Vec<String> = per_case.iter().map(|r| r.1.clone()).collect();
    all.sort();
    all.dedup();
    assert_eq!(all.len(), 4, "per-case: a sample per case: {per_case:?}");
    let three = seeds_of("paired.toml", "t", &["--seeds", "3"]);
    assert_eq!(three.len(), 6, "--seeds 3 overrides seeds = 2");
    assert_eq!(at(&three, "60"), at(&three, "80"));
}

/// A Slurm array `--array=10-14:2` (tasks 10, 12, 14: MIN 10, STEP 2, COUNT 3) takes shards
/// 1/3, 2/3, 3/3 from the environment; the three shards written into one shared folder are
/// joined by `merge DIR` into the table of the study run whole.
#[test]
fn slurm_step_shards_and_a_shared_folder_merge() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("s.toml"),
        "name = \"s\"\n\
         set = [\"run.duration_s=0.2\", \"run.settle_time_s=0.05\", \
                \"vehicle.locomotive.motor_bearings.model=linear\"]\n\
         [grid]\n\"defects.0.length_mm\" = [0, 20, 40]\n\"run.speed_kmh\" = [60, 80]\n",
    )
    .unwrap();
    let (code, _, stderr) = locodyn(&["study", "s.toml", "--out", "whole", "-q"], dir.path());
    assert_eq!(code, 0, "{stderr}");
    for (task, held) in [
        ("10", ["s_0000", "s_0003"]),
        ("12", ["s_0001", "s_0004"]),
        ("14", ["s_0002", "s_0005"]),
    ] {
        let env = [
            ("SLURM_ARRAY_TASK_ID", task),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ];
        let out = format!("shard-{task}");
        let (code, _, stderr) =
            locodyn_env(&["study", "s.toml", "--out", &out, "-q"], dir.path(), &env);
        assert_eq!(code, 0, "task {task}: {stderr}");
        let mut cases: Vec<String> = std::fs::read_dir(dir.path().join(&out).join("cases"))
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        cases.sort();
        assert_eq!(cases, held, "task {task}");
        // On a shared file system every task writes its cases into the same folder.
        let (code, _, stderr) = locodyn_env(
            &["study", "s.toml", "--out", "shared", "--resume", "-q"],
            dir.path(),
            &env,
        );
        assert_eq!(code, 0, "task {task} into the shared folder: {stderr}");
    }
    let (code, _, stderr) = locodyn(&["merge", "shared", "-q"], dir.path());
    assert_eq!(code, 0, "{stderr}");
    for f in ["study.csv", "points.csv"] {
        assert_eq!(
            std::fs::read(dir.path().join("shared").join(f)).unwrap(),
            std::fs::read(dir.path().join("whole").join(f)).unwrap(),
            "{f}"
        );
    }
}

/// The static-equilibrium guard: a Newton limit too small to converge stops the command with
/// exit 3 before the run, at t = 0, naming the solve and its key, and nothing is written.
#[test]
fn static_solve_guard_stops_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let (code, stdout, stderr) = locodyn(
        &[
            "run",
            "--out",
            "static",
            "--set",
            "numerics.static_max_iterations=1",
            "--set",
            "run.duration_s=0.3",
            "--set",
            "run.settle_time_s=0.1",
        ],
        dir.path(),
    );
    assert_eq!(code, 3, "{stderr}");
    for n in [
        "numerical failure at t = 0.000000 s",
        "static equilibrium did not converge in 1 Newton iterations",
        "numerics.static_max_iterations",
    ] {
        assert!(stderr.contains(n), "names {n}: {stderr}");
    }
    assert!(stdout.is_empty() && !dir.path().join("static").exists());
    let left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert!(left.is_empty(), "nothing written: {left:?}");
}

/// `run.speed_kmh` allows any speed above 0: at 20 km/h the locomotive's static equilibrium
/// converges (it used to exit 3 below about 31.5 km/h, when the Newton solve took steps that
/// raised its residual and cycled between two states; see `static_equilibrium`).
#[test]
fn the_locomotive_runs_at_20_kmh() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, stderr) = locodyn(
        &[
            "run",
            "-q",
            "--out",
            "slow",
            "--set",
            "run.speed_kmh=20",
            "--set",
            "run.duration_s=0.2",
            "--set",
            "run.settle_time_s=0.1",
            "--set",
            "vehicle.locomotive.motor_bearings.model=linear",
        ],
        dir.path(),
    );
    assert_eq!(code, 0, "{stderr}");
}
