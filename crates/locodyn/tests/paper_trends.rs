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
/// rise from 0 to 20 mm), while flats up to 20 mm (depth ≤ 0.04 mm) leave it within 5e-4.
///
/// Why 5e-4 here and not the 1e-4 this test once had: in a 1.2 s statistics window at one
/// bearing substep the rollers' stick–slip is sensitive to any perturbation, so a flat that
/// changes no force moves the damage by a few 1e-5 of either sign (measured: 0.5, 1, 2 and 5 mm
/// flats, whose wheel-force RMS changes by ≤ 3e-7, move the L–P damage by +1.4e-5, +4.6e-5,
/// −2.8e-5, +4.5e-5 and ISO by −1.5e-5, −2.0e-5, −0.5e-5, −1.9e-5). On top of that floor the
/// 10 mm flat adds a real, deterministic +1.30e-4 (L–P; ISO −3.7e-5) and the 20 mm flat +1.5e-4
/// / +1.3e-4: more than 1e-4, less than 5e-4. The 1e-4 claim holds for the 10 s runs of the
/// paper study (10 mm: +2.3e-5 L–P), checked in `readme_tables.rs`. Every step from 20 mm on
/// rises by more than 1e-3, twenty times that floor.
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
    for (l, x) in [(10, &p[1]), (20, &p[2])] {
        let (dlp, diso) = (x.lp / p[0].lp - 1.0, x.iso / p[0].iso - 1.0);
        eprintln!("{l} mm vs healthy: L-P {dlp:+.3e}, ISO {diso:+.3e}");
        assert!(
            dlp.abs() < 5e-4 && diso.abs() < 5e-4,
            "{l} mm: {dlp:e}, {diso:e}"
        );
    }
    for w in p[2..].windows(2) {
        assert!(
            w[1].lp / w[0].lp - 1.0 > 1e-3 && w[1].iso / w[0].iso - 1.0 > 1e-3,
            "damage rises with the flat length from 20 mm on"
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
