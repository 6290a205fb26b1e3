//! The Sainsot fillet-foundation fit (Sainsot, Velex & Duverger 2004) was fitted on
//! h_f = r_f/r_int 1.4–7 and θ_f 0.01–0.12 rad (docs/dynamics.md §4.3). The default 23-tooth
//! pinion has θ_f ≈ 0.131 rad, so `locodyn run` and `locodyn gear tvms` warn on stderr, once
//! for the one gear pair the six motors share; a single-wheel run (no gear) does not.

mod common;

use common::locodyn;

fn sainsot_lines(stderr: &str) -> Vec<&str> {
    stderr.lines().filter(|l| l.contains("Sainsot")).collect()
}

#[test]
fn run_warns_once_about_the_pinion_fillet_fit() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = locodyn(
        &[
            "run",
            "--quiet",
            "--out",
            "loco",
            "--set",
            "run.duration_s=0.3",
            "--set",
            "run.settle_time_s=0.1",
        ],
        dir.path(),
    );
    assert_eq!(code, 0, "{err}");
    let lines = sainsot_lines(&err);
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].starts_with("warning: "), "{err}");
    assert!(
        lines[0].contains("pinion") && lines[0].contains("θ_f = 0.13"),
        "{err}"
    );

    let (code, _, err) = locodyn(
        &[
            "run",
            "--quiet",
            "--out",
            "wheel",
            "--set",
            "vehicle.model=single-wheel",
            "--set",
            "run.duration_s=0.3",
            "--set",
            "run.settle_time_s=0.1",
        ],
        dir.path(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(sainsot_lines(&err).is_empty(), "{err}");
}

#[test]
fn gear_tvms_warns_and_lists_the_warning_in_its_summary() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = locodyn(&["gear", "tvms", "--json", "--out", "g"], dir.path());
    assert_eq!(code, 0, "{err}");
    let lines = sainsot_lines(&err);
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].starts_with("warning: ") && lines[0].contains("pinion"));
    let summary: serde_json::Value = serde_json::from_str(&out).unwrap();
    let listed = summary["warnings"].as_array().unwrap();
    assert_eq!(listed.len(), 1, "{summary}");
    assert!(lines[0].ends_with(listed[0].as_str().unwrap()));
}
