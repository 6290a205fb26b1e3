//! `summary.json` against fixtures written by the code before the typed summary
//! (`tests/fixtures/`, produced by `locodyn run --set run.duration_s=1` and the same with
//! `--set vehicle.model=single-wheel`): the same JSON value, every key and every number, except
//! the timings in `performance`.

use std::path::Path;
use std::process::Command;

fn run(args: &[&str], out: &Path) -> serde_json::Value {
    let o = Command::new(env!("CARGO_BIN_EXE_locodyn"))
        .arg("run")
        .args(args)
        .args(["-q", "--out", out.to_str().unwrap()])
        .output()
        .expect("run locodyn");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

fn fixture(name: &str) -> serde_json::Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn compare(mut now: serde_json::Value, mut then: serde_json::Value) {
    // The typed summary reads both back.
    for v in [&now, &then] {
        let typed: locodyn::summary::Summary = serde_json::from_value(v.clone()).unwrap();
        assert!(!typed.wheels.is_empty());
    }
    let (p_now, p_then) = (
        now.as_object_mut().unwrap().remove("performance").unwrap(),
        then.as_object_mut().unwrap().remove("performance").unwrap(),
    );
    assert_eq!(p_now["vehicle_steps"], p_then["vehicle_steps"]);
    assert!(p_now["wall_s"].is_number() && p_now["real_time_factor"].is_number());
    // Keys added since the fixtures were written (docs/architecture.md: keys are added freely,
    // never renamed): the warnings and the ISO 281 basic life of every bearing. Everything else
    // is compared.
    let warnings = now.as_object_mut().unwrap().remove("warnings").unwrap();
    assert!(warnings.is_array());
    if let Some(bearings) = now["bearings"].as_array_mut() {
        for b in bearings {
            assert!(
                b["iso281_basic"]["life_km"].is_number() || b["iso281_basic"]["life_km"].is_null()
            );
            b.as_object_mut().unwrap().remove("iso281_basic");
        }
    }
    // Key numbers first, for a readable failure.
    for key in ["distance_m", "wheel_rotation_hz", "mesh_frequency_hz"] {
        assert_eq!(now[key], then[key], "{key}");
    }
    assert_eq!(now["wheels"], then["wheels"], "wheels");
    assert_eq!(now["gears"], then["gears"], "gears");
    assert_eq!(now["bearings"], then["bearings"], "bearings");
    assert_eq!(now["channels"], then["channels"], "channels");
    assert_eq!(now, then, "the whole summary");
}

#[test]
fn locomotive_summary_matches_the_fixture() {
    let dir = tempfile::tempdir().unwrap();
    let now = run(&["--set", "run.duration_s=1"], &dir.path().join("loco"));
    compare(now, fixture("summary-reference-1s.json"));
}

#[test]
fn single_wheel_summary_matches_the_fixture() {
    let dir = tempfile::tempdir().unwrap();
    let now = run(
        &[
            "--set",
            "vehicle.model=single-wheel",
            "--set",
            "run.duration_s=1",
        ],
        &dir.path().join("sw"),
    );
    compare(now, fixture("summary-single-wheel-1s.json"));
}
