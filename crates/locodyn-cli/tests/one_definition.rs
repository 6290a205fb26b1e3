//! One definition per parameter: the range used by validation, the default and range written by
//! `locodyn init`, and the calculators' flag defaults and range checks all come from the
//! parameter's single definition (its `ParamDoc` and its struct's `Default`). Expected values
//! come from that definition (`locodyn::case::param_doc`, `Case::default()`), never from
//! literals repeated here — except the gear face width, whose numbers are spelled out once as
//! the worked example (140 mm: GearParams default, estimate within 120–150 mm, docs/dynamics.md
//! §3.4; range (1, 2000] mm).

use std::path::Path;
use std::process::Command;

use locodyn::case::{Case, param_doc};
use locodyn::params::check_value;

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

/// Every documented key with its `init` comment: (key path, "# (...)" meta line, value).
fn init_entries(text: &str) -> Vec<(String, String, String)> {
    let mut out = Vec::new();
    let mut table = String::new();
    let mut array = false;
    let mut meta = String::new();
    for line in text.lines() {
        let t = line.trim();
        if let Some(n) = t.strip_prefix("[[").and_then(|s| s.strip_suffix("]]")) {
            (table, array) = (n.to_string(), true);
        } else if let Some(n) = t.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
            (table, array) = (n.to_string(), false);
        } else if t.starts_with("# (") {
            meta = t.to_string();
        } else if let Some((k, v)) = t.split_once(" = ")
            && !t.starts_with('#')
        {
            let path = match (table.is_empty(), array) {
                (true, _) => k.to_string(),
                (false, true) => format!("{table}[].{k}"),
                (false, false) => format!("{table}.{k}"),
            };
            out.push((path, std::mem::take(&mut meta), v.to_string()));
        }
    }
    out
}

fn set_at(v: &mut toml::Value, path: &str, x: f64) {
    let mut node = v;
    for part in path.split('.') {
        let (name, item) = match part.strip_suffix("[]") {
            Some(n) => (n, true),
            None => (part, false),
        };
        node = node.get_mut(name).unwrap();
        if item {
            node = node.get_mut(0).unwrap();
        }
    }
    *node = match node {
        toml::Value::Array(_) => toml::Value::Array(vec![toml::Value::Float(x)]),
        toml::Value::Integer(_) if x.fract() == 0.0 && x.abs() < 9e18 => {
            toml::Value::Integer(x as i64)
        }
        _ => toml::Value::Float(x),
    };
}

/// For every key: `init` writes the default of `Case::default()` and exactly the documented
/// range and source; validation accepts the inclusive bounds, rejects the exclusive bound and
/// a value past the maximum, and its message names the key, the value, the range and the unit.
#[test]
fn init_and_validation_read_one_definition() {
    let dir = tempfile::tempdir().unwrap();
    let (code, init, stderr) = locodyn(&["init"], dir.path());
    assert_eq!(code, 0, "{stderr}");
    let defaults = toml::Value::try_from(Case::default()).unwrap();
    let entries = init_entries(&init);
    assert!(entries.len() > 140, "{} keys", entries.len());
    let mut ranged = 0;
    for (path, meta, value) in &entries {
        let doc = param_doc(path).unwrap_or_else(|| panic!("{path}: undocumented"));
        // Default.
        let mut node = &defaults;
        for part in path.split('.') {
            node = match part.strip_suffix("[]") {
                Some(n) => &node[n][0],
                None => &node[part],
            };
        }
        if let Ok(t) = toml::from_str::<toml::Table>(&format!("v = {value}")) {
            assert_eq!(&t["v"], node, "{path}: value written");
        }
        assert!(meta.contains(&format!("default {node}")), "{path}: {meta}");
        // Range and source.
        if doc.has_range() {
            assert!(
                meta.contains(&format!("; allowed {};", doc.range_ascii()))
                    || meta.ends_with(&format!("; allowed {})", doc.range_ascii())),
                "{path}: {meta}"
            );
        } else {
            assert!(!meta.contains("allowed"), "{path}: {meta}");
        }
        if doc.source != "-" {
            assert!(
                meta.contains(&format!("source: {}", doc.source)),
                "{path}: {meta}"
            );
        }
        // Validation at the bounds (the range check of Case::validate).
        if !doc.has_range() {
            continue;
        }
        ranged += 1;
        let check = |x: f64| {
            let mut v = defaults.clone();
            set_at(&mut v, path, x);
            check_value::<Case>(&v, "")
        };
        let key_shown = path.replace("[]", "[0]");
        let bad = |x: f64| {
            let e = check(x).expect_err(&format!("{path} = {x} accepted"));
            let msg = e.to_string();
            assert!(msg.contains(&key_shown), "{path}: {msg}");
            assert!(msg.contains(&doc.range_text()), "{path}: {msg}");
        };
        if doc.min_inclusive {
            assert!(check(doc.min).is_ok(), "{path} = {} rejected", doc.min);
        } else {
            bad(doc.min);
        }
        if doc.max_inclusive {
            assert!(check(doc.max).is_ok(), "{path} = {} rejected", doc.max);
        }
        if doc.max < 1e18 {
            bad(doc.max + doc.max.abs().max(1.0));
        }
    }
    assert!(ranged > 130, "{ranged} keys with a range");
}

/// The worked example of the maintainer's count (the gear face width was written in 11 places
/// with three ranges): default and range in `init`, validation at the boundary, and the
/// `gear tvms` flag default and range check are one.
#[test]
fn gear_face_width_has_one_definition() {
    let dir = tempfile::tempdir().unwrap();
    let (_, init, _) = locodyn(&["init"], dir.path());
    let entries = init_entries(&init);
    let (_, meta, value) = entries
        .iter()
        .find(|(p, _, _)| p == "vehicle.locomotive.gear.face_width_mm")
        .unwrap();
    assert_eq!(value, "140.0");
    assert!(
        meta.contains("default 140.0; allowed > 1 and <= 2000;"),
        "{meta}"
    );

    let key = "vehicle.locomotive.gear.face_width_mm";
    // In a case file (a dotted key) and through --set: the boundary 1 mm is excluded.
    let e = Case::from_toml_str(&format!("{key} = 1.0"), &[]).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains(key) && msg.contains("> 1 and ≤ 2000 mm"),
        "{msg}"
    );
    let e = Case::from_toml_str("", &[format!("{key}=1.0")]).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains(key) && msg.contains("> 1 and ≤ 2000 mm"),
        "{msg}"
    );
    assert!(Case::from_toml_str("", &[format!("{key}=2000")]).is_ok());
    assert!(Case::from_toml_str("", &[format!("{key}=2000.5")]).is_err());

    let (code, help, _) = locodyn(&["gear", "tvms", "--help"], dir.path());
    assert_eq!(code, 0);
    let line = help
        .lines()
        .skip_while(|l| !l.contains("--face-width-mm"))
        .take_while(|l| !l.trim_start().starts_with("--bore-pinion-mm"))
        .collect::<String>();
    assert!(line.contains("[default: 140]"), "{line}");
    let out = dir.path().join("t");
    let (code, _, stderr) = locodyn(
        &[
            "gear",
            "tvms",
            "--face-width-mm",
            "1",
            "--out",
            out.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("--face-width-mm") && stderr.contains("> 1 and ≤ 2000 mm"),
        "{stderr}"
    );
    assert!(stderr.contains(key), "{stderr}");
}

/// The calculators' flag defaults are the library defaults (read through the same
/// definitions as `init`): `gear tvms`, `bearing life`, `track irregularity`.
#[test]
fn calculator_defaults_are_the_library_defaults() {
    let dir = tempfile::tempdir().unwrap();
    let d = |key: &str| -> String {
        let v = toml::Value::try_from(Case::default()).unwrap();
        let mut node = &v;
        for part in key.split('.') {
            node = &node[part];
        }
        match node {
            toml::Value::Float(f) => format!("{f}"),
            other => other.to_string().trim_matches('"').to_string(),
        }
    };
    let flag_default = |cmd: &[&str], flag: &str| -> String {
        let mut args = cmd.to_vec();
        args.push("--help");
        let (code, help, _) = locodyn(&args, dir.path());
        assert_eq!(code, 0);
        let mut lines = help
            .lines()
            .skip_while(|l| !l.trim_start().starts_with(flag));
        let mut text = lines.next().unwrap_or_default().to_string();
        for l in lines {
            if l.trim_start().starts_with("--") {
                break;
            }
            text.push_str(l);
        }
        let start = text
            .find("[default: ")
            .unwrap_or_else(|| panic!("{flag}: {text}"))
            + 10;
        text[start..].split(']').next().unwrap().to_string()
    };
    let g = "vehicle.locomotive.gear";
    for (flag, key) in [
        ("--module-mm", format!("{g}.module_mm")),
        ("--teeth-pinion", format!("{g}.teeth_pinion")),
        ("--teeth-gear", format!("{g}.teeth_gear")),
        ("--pressure-angle-deg", format!("{g}.pressure_angle_deg")),
        ("--addendum-coeff", format!("{g}.addendum_coefficient")),
        ("--clearance-coeff", format!("{g}.clearance_coefficient")),
        ("--face-width-mm", format!("{g}.face_width_mm")),
        ("--poisson-ratio", format!("{g}.poisson_ratio")),
        ("--speed-kmh", "run.speed_kmh".into()),
        (
            "--samples-per-pitch",
            "numerics.tvms_samples_per_pitch".into(),
        ),
        (
            "--quadrature-points",
            "numerics.tvms_quadrature_points".into(),
        ),
    ] {
        assert_eq!(flag_default(&["gear", "tvms"], flag), d(&key), "{flag}");
    }
    let mb = "vehicle.locomotive.motor_bearings";
    for (flag, key) in [
        ("--reliability-percent", format!("{mb}.reliability_percent")),
        ("--lambda", format!("{mb}.lundberg_palmgren_lambda")),
    ] {
        assert_eq!(flag_default(&["bearing", "life"], flag), d(&key), "{flag}");
    }
    for (flag, key) in [
        ("--spectrum", "irregularity.spectrum"),
        ("--min-wavelength-m", "irregularity.min_wavelength_m"),
        ("--max-wavelength-m", "irregularity.max_wavelength_m"),
        ("--seed", "irregularity.seed"),
    ] {
        assert_eq!(
            flag_default(&["track", "irregularity"], flag),
            d(key),
            "{flag}"
        );
    }
    // Range checks of the calculators use the same ranges (λ: one range (0, 1.5]).
    let doc = param_doc(&format!("{mb}.lundberg_palmgren_lambda")).unwrap();
    let (code, _, stderr) = locodyn(
        &[
            "bearing",
            "life",
            "--preset",
            "NU214EG15",
            "--radial-load-n",
            "1e4",
            "--speed-rpm",
            "1000",
            "--lambda",
            "1.6",
        ],
        dir.path(),
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains(&doc.range_text()), "{stderr}");
}
