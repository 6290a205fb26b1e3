//! Failures of the traction gear name the gear, what went wrong and the keys to change: a gear
//! wheel larger than the wheel is refused before anything is computed (exit 2), and a static
//! equilibrium that the gear mesh prevents names the gear and its keys, not the time step
//! (exit 3).

use std::path::Path;
use std::process::Command;

fn run(dir: &Path, set: &[&str]) -> (i32, String) {
    let out = dir.join("out");
    let mut args = vec![
        "run".to_string(),
        "--out".into(),
        out.to_str().unwrap().into(),
        "--set".into(),
        "run.duration_s=0.3".into(),
        "--set".into(),
        "run.settle_time_s=0.1".into(),
    ];
    for s in set {
        args.push("--set".into());
        args.push(s.to_string());
    }
    let o = Command::new(env!("CARGO_BIN_EXE_locodyn"))
        .args(&args)
        .output()
        .expect("run locodyn");
    assert!(!out.exists(), "nothing is written on a failure");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A 100 mm module makes the 120-tooth gear 12 m across on a 1.25 m wheel: exit 2 naming
/// the key, the tip and wheel radii and the largest module that clears the rail
/// (r_a2 = m·(z2/2 + h_a*) < R: m < 625/61 = 10.25 mm).
#[test]
fn a_gear_larger_than_the_wheel_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (code, err) = run(dir.path(), &["vehicle.locomotive.gear.module_mm=100"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("`vehicle.locomotive.gear.module_mm` = 100"),
        "{err}"
    );
    assert!(err.contains("module < 10.25 mm"), "{err}");
    let (code, err) = run(dir.path(), &["vehicle.locomotive.gear.teeth_pinion=5"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("vehicle.locomotive.gear.pinion_bore_radius_mm"),
        "{err}"
    );
}

/// A 10 µm tooth profile waviness over 5 mm leaves the static solve without a balance: the
/// message names the gear's mesh and its keys, and says a smaller time step does not help.
#[test]
fn a_gear_that_prevents_the_static_equilibrium_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let (code, err) = run(
        dir.path(),
        &[
            "vehicle.locomotive.gear.profile_waviness_um=10",
            "vehicle.locomotive.gear.profile_waviness_wavelength_mm=5",
        ],
    );
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("static equilibrium did not converge"), "{err}");
    assert!(err.contains("gear ") && err.contains("'s mesh"), "{err}");
    assert!(err.contains("profile_waviness_um = 10"), "{err}");
    assert!(err.contains("a smaller time step does not help"), "{err}");
}
