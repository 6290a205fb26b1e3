//! The paper's trends on a reduced study (docs/model.md §8): shorter runs (1.5 s, 1.2 s of
//! statistics, about 7 wheel revolutions at 80 km/h) and one bearing substep (converged to
//! 0.1 %, docs/convergence.md), otherwise the reference case.

use locodyn::case::Case;
use locodyn::simulation::{ExternalInputs, Simulation};

struct Point {
    lp: f64,
    iso: f64,
    life_lp_km: f64,
    wheel_rms: f64,
    mesh_rms: f64,
}

fn point(length_mm: f64, speed_kmh: f64) -> Point {
    let mut c = Case::default();
    c.run.duration_s = 1.5;
    c.run.settle_time_s = 0.3;
    c.run.speed_kmh = speed_kmh;
    c.numerics.bearing_substeps = 1;
    if length_mm > 0.0 {
        c.defects[0].length_mm = length_mm;
    } else {
        c.defects.clear();
    }
    let out = Simulation::from_case(&c, &ExternalInputs::default())
        .unwrap()
        .run(&mut |_| {})
        .unwrap();
    let ch = |n: &str| out.stats[out.position(n).unwrap()].rms();
    // The drive end of motor 1 is the most damaged bearing of the flat wheelset.
    let d = out.bearings[0].damage;
    Point {
        lp: d.lundberg_palmgren.mean_damage_ratio(),
        iso: d.iso281.mean_damage_ratio(),
        life_lp_km: d.lundberg_palmgren.life_km(),
        wheel_rms: ch("wheel_1_rail_force_n"),
        mesh_rms: ch("gear_1_mesh_force_n"),
    }
}

/// Flat length 0–50 mm at 80 km/h: the mean damage ratio rises with the flat length for both
/// methods, markedly beyond 25–30 mm (the rise from 30 to 50 mm is more than five times the
/// rise from 0 to 20 mm); a 10 mm flat (depth 0.01 mm) changes it by less than 5 % of what
/// a 50 mm flat does.
#[test]
fn damage_rises_with_flat_length() {
    let p: Vec<Point> = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0]
        .iter()
        .map(|&l| point(l, 80.0))
        .collect();
    for (l, x) in [0, 10, 20, 30, 40, 50].iter().zip(&p) {
        eprintln!(
            "{l} mm: L-P {:.6e} ISO {:.6e} life {:.4e} km",
            x.lp, x.iso, x.life_lp_km
        );
    }
    // A 10 mm flat (depth 0.01 mm) is lost in the run-to-run spread: its change is below 5 % of
    // the 50 mm flat's (measured 0.4 % L–P, 0.05 % ISO, either sign).
    assert!((p[1].lp - p[0].lp).abs() < 0.05 * (p[5].lp - p[0].lp));
    assert!((p[1].iso - p[0].iso).abs() < 0.05 * (p[5].iso - p[0].iso));
    for w in p[1..].windows(2) {
        assert!(
            w[1].lp > w[0].lp && w[1].iso > w[0].iso,
            "damage rises with the flat length"
        );
    }
    assert!(p[5].lp - p[3].lp > 5.0 * (p[2].lp - p[0].lp).abs());
    assert!(p[5].iso - p[3].iso > 5.0 * (p[2].iso - p[0].iso).abs());
    assert!(p[5].life_lp_km < p[0].life_lp_km);
}

/// Speed 40–80 km/h with a 30 mm flat: life mileage falls with speed, the mesh force rises with
/// the traction torque, and the wheel–rail force RMS stays roughly stable (within 2 %).
#[test]
fn life_falls_with_speed() {
    let p: Vec<Point> = [40.0, 60.0, 80.0].iter().map(|&v| point(30.0, v)).collect();
    for w in p.windows(2) {
        assert!(w[1].life_lp_km < w[0].life_lp_km, "life falls with speed");
        assert!(w[1].mesh_rms > w[0].mesh_rms, "mesh force rises with speed");
    }
    let (lo, hi) = p.iter().fold((f64::INFINITY, 0.0_f64), |(a, b), x| {
        (a.min(x.wheel_rms), b.max(x.wheel_rms))
    });
    assert!(
        hi / lo - 1.0 < 0.02,
        "wheel–rail force RMS roughly stable: {lo} .. {hi} N"
    );
}
