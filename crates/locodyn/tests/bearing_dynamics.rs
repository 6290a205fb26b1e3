//! Behaviour of the roller–cage dynamics model of the traction-motor bearing against references:
//! the static load distribution (docs/bearing.md §5.4, NSK/Stribeck 4.08), pure-rolling kinematics
//! (docs/bearing.md §4.4 and the NTN catalogue factors of §3), the skidding behaviour required by
//! docs/model.md §5 / docs/validation.md "Bearing → Dynamics", momentum balance, convergence in the
//! bearing substep and stability far beyond the explicit limit.
//!
//! Geometry: NU 214 EG15 (docs/bearing.md §3): Z = 17, D_w = 15, L_we = 14.4, L_w = 16, D_pw = 98.5 mm.

use locodyn::Error;
use locodyn::bearing::BearingGeometry;
use locodyn::bearing::dynamics::{
    BearingDynamicsParams, LINE_CONTACT_EXPONENT, RingForces, RingMotion, RollerBearing,
};
use locodyn::bearing::traction::TractionCurve;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

const DT: f64 = 5e-5;

fn nu214(clearance_m: f64) -> BearingGeometry {
    BearingGeometry {
        roller_count: 17,
        rows: 1,
        roller_diameter_m: 15e-3,
        effective_length_m: 14.4e-3,
        roller_length_m: 16e-3,
        pitch_diameter_m: 98.5e-3,
        contact_angle_rad: 0.0,
        diametral_clearance_m: clearance_m,
    }
}

fn gamma() -> f64 {
    15.0 / 98.5
}

/// K_e of ISO/TS 16281 for the whole roller, 35 948·L_we^(8/9) N/mm^(10/9), in SI (the value
/// docs/bearing.md §5.4's table was computed with).
fn iso_ts_stiffness() -> f64 {
    35_948.0 * 14.4f64.powf(8.0 / 9.0) * 1e3f64.powf(LINE_CONTACT_EXPONENT)
}

/// Parameters with every friction and drag source and gravity switched off.
fn frictionless(geometry: &BearingGeometry) -> BearingDynamicsParams {
    let mut p = BearingDynamicsParams::for_geometry(geometry);
    p.traction = TractionCurve::frictionless();
    p.pocket_friction = 0.0;
    p.roller_drag_n_s_per_m = 0.0;
    p.cage_drag_n_m_s = 0.0;
    p.gravity_m_s2 = [0.0, 0.0];
    p
}

fn still(x: f64, z: f64, inner: f64, outer: f64) -> RingMotion {
    RingMotion {
        displacement_m: [x, z],
        velocity_m_s: [0.0, 0.0],
        inner_speed_rad_s: inner,
        outer_speed_rad_s: outer,
    }
}

/// Runs `steps` vehicle steps at constant ring motion; returns the mean cage speed and the mean
/// slip ratio over the last `average` steps.
fn run_steady(
    b: &mut RollerBearing,
    m: &RingMotion,
    steps: usize,
    average: usize,
    substeps: usize,
) -> (f64, f64) {
    let (mut cage, mut slip) = (0.0, 0.0);
    for k in 0..steps {
        b.advance(DT, substeps, m, m).expect("bearing step");
        if k + average >= steps {
            cage += b.cage_speed_rad_s();
            slip += b.slip_ratio();
        }
    }
    (cage / average as f64, slip / average as f64)
}

/// Radial displacement Z (m, downward) at which the frictionless bearing carries a downward
/// radial load `load_n` on its inner ring (bisection on the model's own resultant).
fn displacement_for_load(b: &mut RollerBearing, load_n: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 200e-6);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let f = b.forces_at(&still(0.0, mid, 0.0, 0.0));
        if -f.inner_force_n[1] < load_n {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Static check (docs/validation.md "Bearing → Dynamics": with friction off the ring resultant
/// balances the applied load) against the load distribution of docs/bearing.md §5.4 (NU 214 EG15,
/// ISO/TS K_e, F_r = 10 kN, a roller on the load line): δ_r, Q_max and Q_max·Z/F_r for
/// diametral clearances 0, 0.02 and 0.05 mm, and Stribeck's Q_max ≈ 4.08·F_r/Z for zero
/// clearance (NSK catalogue, line contact).
#[test]
fn static_load_distribution_matches_bearing_md_5_4() {
    let table = [
        // clearance mm, δ_r mm, Q_max N, Q_max·Z/F_r
        (0.0, 0.0104, 2405.0, 4.09),
        (0.02, 0.0226, 2984.0, 5.07),
        (0.05, 0.0395, 3494.0, 5.94),
    ];
    for &(e_mm, delta_mm, q_max_ref, ratio_ref) in &table {
        let g = nu214(e_mm * 1e-3);
        let mut p = frictionless(&g);
        p.contact_stiffness_n_per_m10_9 = iso_ts_stiffness();
        let mut b = RollerBearing::new(&g, &p).unwrap();
        b.initialise(0.0, 0.0).unwrap();
        b.set_cage_angle(FRAC_PI_2); // roller 0 at the bottom, on the load line
        let fr = 10_000.0;
        let z = displacement_for_load(&mut b, fr);
        let f = b.forces_at(&still(0.0, z, 0.0, 0.0));
        let q_max = b.inner_loads_n().iter().cloned().fold(0.0, f64::max);
        let ratio = q_max * 17.0 / fr;
        // docs/bearing.md gives three significant figures: ±1 % (δ_r to ±0.5 of its last digit).
        assert!(
            (z * 1e3 - delta_mm).abs() <= 0.5e-4 + 1e-9,
            "e {e_mm}: δ_r {} mm",
            z * 1e3
        );
        assert!(
            (q_max / q_max_ref - 1.0).abs() < 0.01,
            "e {e_mm}: Q_max {q_max}"
        );
        assert!(
            (ratio / ratio_ref - 1.0).abs() < 0.01,
            "e {e_mm}: ratio {ratio}"
        );
        assert_eq!(
            b.inner_loads_n()[0],
            q_max,
            "the roller on the load line carries most"
        );
        // Symmetric about the load line: no x force; outer ring gets the opposite force.
        assert!(f.inner_force_n[0].abs() < 1e-6 * fr);
        assert!((f.outer_force_n[1] + f.inner_force_n[1]).abs() < 1e-9 * fr);
        assert!((f.inner_force_n[1] + fr).abs() < 1e-6 * fr);
        if e_mm == 0.0 {
            assert!((ratio - 4.08).abs() < 0.02, "Stribeck/NSK 4.08: {ratio}");
        }
    }
}

/// With friction off and the rollers at rest, the inner-ring force for an arbitrary
/// displacement (X, Z) equals −Σ Q_j n_j with Q_j = K_e (X cos σ_j + Z sin σ_j − e/2)^(10/9)
/// (docs/model.md §5), evaluated here independently; the outer ring gets the opposite.
#[test]
fn frictionless_resultant_equals_closed_form_sum_of_roller_loads() {
    let e = 30e-6;
    let g = nu214(e);
    let p = frictionless(&g);
    let mut b = RollerBearing::new(&g, &p).unwrap();
    b.initialise(0.0, 0.0).unwrap();
    b.set_cage_angle(0.3);
    let (x, z) = (-18e-6, 27e-6);
    let f = b.forces_at(&still(x, z, 0.0, 0.0));
    let (mut fx, mut fz) = (0.0, 0.0);
    for j in 0..17 {
        let s = 0.3 + TAU * j as f64 / 17.0;
        let d = x * s.cos() + z * s.sin() - e / 2.0;
        let q = if d > 0.0 {
            p.contact_stiffness_n_per_m10_9 * d.powf(10.0 / 9.0)
        } else {
            0.0
        };
        assert!(
            (b.inner_loads_n()[j] - q).abs() <= 1e-12 * q.max(1.0),
            "roller {j}"
        );
        assert!((b.roller_azimuth_rad(j) - s.rem_euclid(TAU)).abs() < 1e-12);
        fx -= q * s.cos();
        fz -= q * s.sin();
    }
    let scale = fx.hypot(fz);
    assert!(scale > 1000.0);
    assert!((f.inner_force_n[0] - fx).abs() < 1e-12 * scale);
    assert!((f.inner_force_n[1] - fz).abs() < 1e-12 * scale);
    assert!((f.outer_force_n[0] + fx).abs() < 1e-12 * scale);
    assert!((f.outer_force_n[1] + fz).abs() < 1e-12 * scale);
    // The restoring force opposes the displacement.
    assert!(fx * x + fz * z < 0.0);
}

/// Pure rolling is an equilibrium (docs/model.md §5) and has the catalogue kinematics (docs/bearing.md
/// §4.4; NTN factors for NU 214 EG15, docs/bearing.md §3: FTF 0.4239, 2·BSF 6.414 per shaft
/// revolution): without drag and gravity, a loaded bearing initialised at pure rolling keeps
/// its speeds, transmits no traction, and its loads follow the static distribution.
#[test]
fn pure_rolling_is_an_equilibrium_with_catalogue_kinematics() {
    let g = nu214(20e-6);
    let mut p = BearingDynamicsParams::for_geometry(&g);
    p.roller_drag_n_s_per_m = 0.0;
    p.cage_drag_n_m_s = 0.0;
    p.gravity_m_s2 = [0.0, 0.0];
    let wi = 300.0;
    let m = still(0.0, 22.6e-6, wi, 0.0);
    let mut b = RollerBearing::new(&g, &p).unwrap();
    b.initialise(wi, 0.0).unwrap();
    let static_force = b.forces_at(&m);
    let cage0 = b.cage_speed_rad_s();
    assert!(
        (cage0 / wi - 0.4239).abs() < 0.4239e-3,
        "FTF {}",
        cage0 / wi
    );
    assert!((cage0 - wi * (1.0 - gamma()) / 2.0).abs() < 1e-12 * wi);
    for _ in 0..200 {
        b.advance(DT, 5, &m, &m).unwrap();
    }
    assert!((b.cage_speed_rad_s() / cage0 - 1.0).abs() < 1e-10);
    for (&o, &s) in b.orbital_speeds_rad_s().iter().zip(b.spin_speeds_rad_s()) {
        assert!((o / cage0 - 1.0).abs() < 1e-10);
        let two_bsf = 2.0 * (o - s) / wi;
        assert!((two_bsf - 6.414).abs() < 6.414e-3, "2·BSF {two_bsf}");
    }
    for (&fi, &fo) in b.inner_friction_n().iter().zip(b.outer_friction_n()) {
        assert!(fi.abs() < 1e-6 && fo.abs() < 1e-6);
    }
    assert!(b.slip_ratio().abs() < 1e-10);
    assert!(b.pocket_forces_n().iter().all(|&f| f == 0.0));
    // The loads are those of the static distribution at the rollers' new azimuths.
    let f = b.forces();
    let (mut fx, mut fz) = (0.0, 0.0);
    for j in 0..17 {
        let s = b.roller_azimuth_rad(j);
        let d = 22.6e-6 * s.sin() - 10e-6;
        let q = if d > 0.0 {
            p.contact_stiffness_n_per_m10_9 * d.powf(10.0 / 9.0)
        } else {
            0.0
        };
        assert!(
            (b.inner_loads_n()[j] - q).abs() < 1e-9 * 3000.0,
            "roller {j}"
        );
        fx -= q * s.cos();
        fz -= q * s.sin();
    }
    assert!((f.inner_force_n[0] - fx).abs() < 1e-6 && (f.inner_force_n[1] - fz).abs() < 1e-6);
    assert!((f.inner_force_n[1] / static_force.inner_force_n[1] - 1.0).abs() < 0.05);
}

/// Outer-ring rotation (docs/bearing.md §4.4: FTF = f_o(1 + γ)/2), and both rings turning: the pure
/// rolling cage speed (ω_i R_i + ω_o R_o)/(2R_m) is kept.
#[test]
fn pure_rolling_with_rotating_outer_ring() {
    let g = nu214(20e-6);
    let mut p = BearingDynamicsParams::for_geometry(&g);
    p.roller_drag_n_s_per_m = 0.0;
    p.cage_drag_n_m_s = 0.0;
    p.gravity_m_s2 = [0.0, 0.0];
    for &(wi, wo) in &[(0.0, 100.0), (250.0, -40.0)] {
        let m = still(5e-6, 20e-6, wi, wo);
        let mut b = RollerBearing::new(&g, &p).unwrap();
        b.initialise(wi, wo).unwrap();
        let expected = (wi * (1.0 - gamma()) + wo * (1.0 + gamma())) / 2.0;
        assert!((b.cage_speed_rad_s() - expected).abs() < 1e-12 * 300.0);
        for _ in 0..100 {
            b.advance(DT, 5, &m, &m).unwrap();
        }
        assert!((b.cage_speed_rad_s() - expected).abs() < 1e-9 * 300.0);
    }
}

/// An unloaded bearing skids (docs/model.md §5, docs/validation.md): no roller touches the inner race,
/// drag slows rollers and cage, the cage lags the pure-rolling speed ever more, and stays
/// bounded (positive, below pure rolling).
#[test]
fn unloaded_bearing_skids_and_the_cage_lags() {
    let g = nu214(40e-6);
    let p = BearingDynamicsParams::for_geometry(&g);
    let wi = 300.0;
    let m = still(0.0, 0.0, wi, 0.0);
    let mut b = RollerBearing::new(&g, &p).unwrap();
    b.initialise(wi, 0.0).unwrap();
    let pure = b.pure_rolling_cage_speed(wi, 0.0);
    let mut slips = vec![];
    for _ in 0..4 {
        for _ in 0..500 {
            b.advance(DT, 5, &m, &m).unwrap();
        }
        assert!(b.inner_loads_n().iter().all(|&q| q == 0.0));
        assert!(b.cage_speed_rad_s() > 0.0 && b.cage_speed_rad_s() < pure);
        slips.push(b.slip_ratio());
    }
    assert!(slips.windows(2).all(|w| w[1] > w[0]), "{slips:?}");
    assert!(slips[3] > 0.02, "slip after 0.1 s: {slips:?}");
    // The inner ring feels no friction torque; the rollers are not in contact with it.
    assert_eq!(b.forces().inner_torque_n_m, 0.0);
}

/// Under steady radial load and constant speed the cage settles near ω_i(1 − γ)/2 (docs/model.md §5,
/// docs/validation.md), even from rest: the loaded rollers are driven by the inner race and push the
/// cage. The loaded bearing's slip is far below the unloaded one's.
#[test]
fn loaded_cage_settles_near_pure_rolling_from_rest() {
    let g = nu214(20e-6);
    let p = BearingDynamicsParams::for_geometry(&g);
    for &wi in &[300.0, -300.0] {
        let m = still(0.0, 22.6e-6, wi, 0.0);
        let mut b = RollerBearing::new(&g, &p).unwrap();
        b.initialise(wi, 0.0).unwrap();
        b.set_speeds(0.0, 0.0, 0.0);
        let (cage, slip) = run_steady(&mut b, &m, 1000, 400, 5);
        let pure = wi * (1.0 - gamma()) / 2.0;
        assert!(
            (cage / pure - 1.0).abs() < 0.01,
            "ω_i {wi}: cage {cage} vs {pure}"
        );
        assert!(slip.abs() < 0.01, "slip {slip}");
        // Load ≈ 10 kN on the inner ring, held upwards.
        let f = b.forces();
        assert!(f.inner_force_n[1] < -9_000.0 && f.inner_force_n[1] > -12_000.0);
    }
}

/// Sign conventions: x forward, z downward, azimuth from +x towards +z, speeds positive in that
/// sense. A downward displacement loads the bottom rollers (σ ≈ π/2) and the bearing pushes the
/// inner ring up; a forward one loads the front (σ ≈ 0); a mirrored rotation mirrors the cage;
/// the friction torque on the inner ring opposes its rotation.
#[test]
fn sign_conventions() {
    let g = nu214(20e-6);
    let p = BearingDynamicsParams::for_geometry(&g);
    let pitch = TAU / 17.0;
    for &(x, z, load_dir) in &[
        (0.0, 25e-6, FRAC_PI_2),
        (25e-6, 0.0, 0.0),
        (0.0, -25e-6, 1.5 * PI),
    ] {
        let mut b = RollerBearing::new(&g, &p).unwrap();
        b.initialise(300.0, 0.0).unwrap();
        let f = b.forces_at(&still(x, z, 300.0, 0.0));
        let (jmax, _) = b
            .inner_loads_n()
            .iter()
            .enumerate()
            .fold((0, 0.0), |a, (j, &q)| if q > a.1 { (j, q) } else { a });
        let az = b.roller_azimuth_rad(jmax);
        let diff = (az - load_dir + PI).rem_euclid(TAU) - PI;
        assert!(
            diff.abs() <= 0.5 * pitch + 1e-9,
            "most loaded at {az}, load at {load_dir}"
        );
        assert!(f.inner_force_n[0] * x + f.inner_force_n[1] * z < 0.0);
        assert!(f.outer_force_n[0] * x + f.outer_force_n[1] * z > 0.0);
    }
    // Mirror symmetry x → −x: reversed rotation, roller set and load symmetric about the
    // vertical, so cage speed and friction torque change sign only.
    let q = p.clone();
    let mut results = vec![];
    for &wi in &[300.0, -300.0] {
        let m = still(0.0, 22.6e-6, wi, 0.0);
        let mut b = RollerBearing::new(&g, &q).unwrap();
        b.initialise(wi, 0.0).unwrap();
        b.set_cage_angle(FRAC_PI_2); // roller set symmetric about the vertical
        let mut torque = 0.0;
        for _ in 0..100 {
            torque += b.advance(DT, 5, &m, &m).unwrap().inner_torque_n_m;
        }
        assert!(
            torque * wi < 0.0,
            "friction torque opposes ω_i = {wi}: {torque}"
        );
        results.push((b.cage_speed_rad_s(), torque));
    }
    assert!(results[0].0 > 0.0);
    assert!((results[0].0 + results[1].0).abs() < 1e-6 * results[0].0.abs());
    assert!((results[0].1 + results[1].1).abs() < 1e-6 * results[0].1.abs());
}

/// Gravity acts along the orbit with the sign of the frame: with the bearing at rest and no
/// contacts, a roller at the front (σ = 0, tangent +z = down) starts to orbit forwards at
/// σ̈ = g/R_m, one near the rear backwards.
#[test]
fn gravity_accelerates_the_front_roller_downwards() {
    let g = nu214(40e-6);
    let mut p = BearingDynamicsParams::for_geometry(&g);
    p.pocket_clearance_m = 4e-3; // no pocket contact within the step
    p.roller_drag_n_s_per_m = 0.0;
    let mut b = RollerBearing::new(&g, &p).unwrap();
    b.initialise(0.0, 0.0).unwrap();
    b.set_cage_angle(0.0);
    let m = still(0.0, 0.0, 0.0, 0.0);
    b.advance(1e-5, 10, &m, &m).unwrap();
    let expected = 9.80665 / (0.5 * 98.5e-3) * 1e-5;
    let om = b.orbital_speeds_rad_s();
    assert!(
        (om[0] / expected - 1.0).abs() < 1e-3,
        "{} vs {expected}",
        om[0]
    );
    // Roller 8 sits at σ = 16π/17, at the rear just below the horizontal; its tangent points
    // backwards and up, so gravity turns it the other way.
    assert!(om[8] < 0.0);
}

/// Angular momentum of rollers and cage about the axis changes only by the torques the rings
/// (and the drag, booked on the outer ring) exert: ΔL = −∫(T_inner + T_outer) dt, gravity off.
/// The inner ring speeds up from 300 to 360 rad/s in 20 ms under load, so the traction
/// accelerates rollers and cage. Checks the sign consistency of the roller equations and of
/// the ring outputs (a sign slip would be an O(1) mismatch). The integral uses the step means
/// (trapezoidal rule over the substep ends), which miss part of the impulse of traction
/// transients shorter than a substep (rollers entering the load zone, pocket impacts): the
/// mismatch shrinks as the substeps resolve them.
#[test]
fn angular_momentum_balance() {
    let g = nu214(20e-6);
    let mut p = BearingDynamicsParams::for_geometry(&g);
    p.gravity_m_s2 = [0.0, 0.0];
    let mut mismatch = vec![];
    for &n in &[5usize, 50] {
        let mut b = RollerBearing::new(&g, &p).unwrap();
        b.initialise(300.0, 0.0).unwrap();
        let l0 = b.angular_momentum_kg_m2_s();
        let motion = |t: f64| still(3e-6, 22.6e-6, 300.0 + 3000.0 * t, 0.0);
        let mut impulse = 0.0;
        for k in 0..400 {
            let t = k as f64 * DT;
            b.advance(DT, n, &motion(t), &motion(t + DT)).unwrap();
            let f = b.mean_forces();
            impulse += (f.inner_torque_n_m + f.outer_torque_n_m) * DT;
        }
        let dl = b.angular_momentum_kg_m2_s() - l0;
        // The roller set and cage (I ≈ 1.8·10⁻³ kg·m²) follow the cage speed, +25 rad/s.
        assert!(dl > 0.03, "the test must exchange momentum: {dl}");
        mismatch.push(((dl + impulse) / dl).abs());
    }
    assert!(
        mismatch[0] < 0.05 && mismatch[1] < 5e-3 && mismatch[1] < mismatch[0] / 5.0,
        "{mismatch:?}"
    );
}

/// Vibrating ring motion used by the convergence studies: 10 kN static load, ±2 µm at 200 Hz
/// vertically, ±3 µm at 150 Hz longitudinally, ω_i = 300 ± 5 rad/s.
fn vibrating(t: f64) -> RingMotion {
    let (w1, w2) = (TAU * 200.0, TAU * 150.0);
    RingMotion {
        displacement_m: [3e-6 * (w2 * t).sin(), 22.6e-6 + 2e-6 * (w1 * t).sin()],
        velocity_m_s: [3e-6 * w2 * (w2 * t).cos(), 2e-6 * w1 * (w1 * t).cos()],
        inner_speed_rad_s: 300.0 + 5.0 * (w2 * t).sin(),
        outer_speed_rad_s: 0.0,
    }
}

struct History {
    loads: Vec<Vec<f64>>,
    friction: Vec<f64>,
    mean_force: Vec<RingForces>,
    cage: Vec<f64>,
    damage_load: f64,
}

fn history(substeps: usize, steps: usize) -> History {
    let g = nu214(20e-6);
    let p = BearingDynamicsParams::for_geometry(&g);
    let mut b = RollerBearing::new(&g, &p).unwrap();
    b.initialise(300.0, 0.0).unwrap();
    let mut h = History {
        loads: vec![],
        friction: vec![],
        mean_force: vec![],
        cage: vec![],
        damage_load: 0.0,
    };
    let mut q4 = 0.0;
    for k in 0..steps {
        let t = k as f64 * DT;
        b.advance(DT, substeps, &vibrating(t), &vibrating(t + DT))
            .unwrap();
        h.loads.push(b.inner_loads_n().to_vec());
        h.friction
            .push(b.inner_friction_n().iter().map(|f| f.abs()).sum());
        h.mean_force.push(b.mean_forces());
        h.cage.push(b.cage_speed_rad_s());
        q4 += b.inner_loads_n().iter().map(|q| q.powi(4)).sum::<f64>() / 17.0;
    }
    // Lundberg–Palmgren equivalent load of the rotating ring over the run (docs/bearing.md §5.2).
    h.damage_load = (q4 / steps as f64).powf(0.25);
    h
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Convergence in the bearing substep (docs/validation.md "Integrators": order on the real model).
/// Over 1 ms from pure rolling (before the rattling cage makes trajectories sensitive to every
/// impact), roller loads and traction forces converge to the 64-substep reference (second
/// order for the loads and, between load-zone entries, for the traction), and the
/// damage-relevant equivalent load agrees to 10⁻⁵ already at one substep.
#[test]
fn roller_forces_and_cage_speed_converge_in_the_substep() {
    let steps = 20;
    let reference = history(64, steps);
    let mut errors = vec![];
    for &n in &[1usize, 2, 4, 8, 16] {
        let h = history(n, steps);
        let eq = h
            .loads
            .iter()
            .zip(&reference.loads)
            .map(|(a, b)| max_abs_diff(a, b))
            .fold(0.0, f64::max);
        let ef = max_abs_diff(&h.friction, &reference.friction);
        let mut diffs: Vec<f64> = h
            .friction
            .iter()
            .zip(&reference.friction)
            .map(|(a, b)| (a - b).abs())
            .collect();
        diffs.sort_by(f64::total_cmp);
        let median = diffs[diffs.len() / 2];
        let ec = max_abs_diff(&h.cage, &reference.cage);
        let ed = (h.damage_load / reference.damage_load - 1.0).abs();
        assert!(
            ed < 1e-5,
            "n {n}: equivalent load {} vs {}",
            h.damage_load,
            reference.damage_load
        );
        errors.push((n, eq, ef, ec, median));
    }
    let q_max = reference
        .loads
        .iter()
        .flatten()
        .cloned()
        .fold(0.0, f64::max);
    let (first, last) = (errors[0], errors[errors.len() - 1]);
    // Sixteen-fold refinement: second order would give 256×, first order 16×.
    assert!(first.1 / last.1 > 60.0, "loads {errors:?}");
    assert!(
        errors.windows(2).all(|w| w[1].1 < w[0].1),
        "loads not monotone: {errors:?}"
    );
    assert!(last.1 < 1e-6 * q_max, "{errors:?}");
    // Traction: the largest error sits at a roller entering the load zone, a transient of a few
    // 10 µs that the coarse substeps do not resolve: at least first order there (peak ≈ 16 N).
    assert!(
        first.2 / last.2 > 16.0 && last.2 < 1.0,
        "friction {errors:?}"
    );
    // Between such events (median over the steps) the traction converges at second order.
    let medians: Vec<f64> = errors.iter().map(|e| e.4).collect();
    let ratio = (medians[0] / medians[medians.len() - 1]).powf(0.25);
    assert!(
        ratio > 3.5,
        "median friction errors {medians:?}: {ratio} per halving"
    );
    // The cage is untouched by the roller set in this first millisecond: exact to rounding.
    assert!(errors.iter().all(|e| e.3 < 1e-9));
}

/// Over a longer run (50 ms, cage rattling in its pockets) trajectories of individual impacts
/// differ between substep sizes, but what the life methods and the vehicle use does not: the
/// equivalent roller load agrees to 10⁻⁴, the mean cage speed and the mean resultant to 0.1 %
/// between 1, 2 and 5 substeps and the 20-substep reference.
#[test]
fn statistics_converge_over_a_rattling_run() {
    let steps = 1000;
    let reference = history(20, steps);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    for &n in &[1usize, 2, 5] {
        let h = history(n, steps);
        let fz: Vec<f64> = h.mean_force.iter().map(|f| f.inner_force_n[1]).collect();
        let fz_ref: Vec<f64> = reference
            .mean_force
            .iter()
            .map(|f| f.inner_force_n[1])
            .collect();
        assert!((h.damage_load / reference.damage_load - 1.0).abs() < 1e-4);
        assert!((mean(&h.cage) / mean(&reference.cage) - 1.0).abs() < 1e-3);
        // The resultant is modulated by the roller passage (±2.5 % at Z·f_cage ≈ 340 Hz); over
        // ~17 passages a different cage phase leaves up to ~amplitude/(π·17) ≈ 5·10⁻⁴ in the mean.
        assert!((mean(&fz) / mean(&fz_ref) - 1.0).abs() < 1e-3);
    }
}

/// Stiff stability in the model: at one substep per vehicle step (h = 5·10⁻⁵ s, where the spin
/// eigenvalue gives |hλ| ~ 10³ and explicit RK4 needs |hλ| < 2.8) a bearing under 30 kN started
/// from rest stays bounded, settles near pure rolling and carries the same loads as with
/// 5 substeps.
#[test]
fn stable_far_beyond_the_explicit_limit() {
    let g = nu214(20e-6);
    let p = BearingDynamicsParams::for_geometry(&g);
    let m = still(0.0, 40e-6, 300.0, 0.0);
    let mut results = vec![];
    for &n in &[1usize, 5] {
        let mut b = RollerBearing::new(&g, &p).unwrap();
        b.initialise(300.0, 0.0).unwrap();
        b.set_speeds(0.0, 0.0, 0.0);
        let (cage, _) = run_steady(&mut b, &m, 1000, 400, n);
        let pure = b.pure_rolling_cage_speed(300.0, 0.0);
        assert!((cage / pure - 1.0).abs() < 0.01, "n {n}: cage {cage}");
        let q: f64 = b.inner_loads_n().iter().sum();
        assert!(
            b.orbital_speeds_rad_s()
                .iter()
                .all(|v| v.is_finite() && v.abs() < 2.0 * pure)
        );
        results.push((q, b.forces().inner_force_n[1]));
    }
    assert!(results[0].1 < -25_000.0);
    assert!(
        (results[0].1 / results[1].1 - 1.0).abs() < 5e-3,
        "{results:?}"
    );
}

/// Two rows carry twice the load of one at the same displacement (each roller position holds
/// `rows` identical rollers); per-roller loads are those of a single roller.
#[test]
fn double_row_doubles_the_resultant() {
    let g1 = nu214(20e-6);
    let mut g2 = g1.clone();
    g2.rows = 2;
    let p = frictionless(&g1);
    let mut b1 = RollerBearing::new(&g1, &p).unwrap();
    let mut b2 = RollerBearing::new(&g2, &p).unwrap();
    b1.initialise(0.0, 0.0).unwrap();
    b2.initialise(0.0, 0.0).unwrap();
    let m = still(4e-6, 25e-6, 0.0, 0.0);
    let (f1, f2) = (b1.forces_at(&m), b2.forces_at(&m));
    assert!((f2.inner_force_n[1] / f1.inner_force_n[1] - 2.0).abs() < 1e-12);
    assert_eq!(b1.inner_loads_n(), b2.inner_loads_n());
}

/// Bad input is refused with the key, the value and the allowed range.
#[test]
fn invalid_input_is_refused() {
    let g = nu214(20e-6);
    let p = BearingDynamicsParams::for_geometry(&g);
    let mut bad = p.clone();
    bad.pocket_stiffness_n_per_m = -1.0;
    assert!(matches!(
        RollerBearing::new(&g, &bad),
        Err(Error::InvalidInput { .. })
    ));
    let mut bad = p.clone();
    bad.roller_mass_kg = f64::NAN;
    assert!(matches!(
        RollerBearing::new(&g, &bad),
        Err(Error::InvalidInput { .. })
    ));
    let mut gb = g.clone();
    gb.contact_angle_rad = 0.2;
    assert!(matches!(
        RollerBearing::new(&gb, &p),
        Err(Error::InvalidInput { .. })
    ));
    let mut gb = g.clone();
    gb.roller_count = 1;
    assert!(matches!(
        RollerBearing::new(&gb, &p),
        Err(Error::InvalidInput { .. })
    ));
    let mut b = RollerBearing::new(&g, &p).unwrap();
    let m = still(0.0, 0.0, 0.0, 0.0);
    assert!(matches!(
        b.advance(0.0, 5, &m, &m),
        Err(Error::InvalidInput { .. })
    ));
    assert!(matches!(
        b.advance(DT, 0, &m, &m),
        Err(Error::InvalidInput { .. })
    ));
    assert!(matches!(
        b.initialise(f64::INFINITY, 0.0),
        Err(Error::InvalidInput { .. })
    ));
    match RollerBearing::new(&g, &bad) {
        Err(e) => assert!(e.to_string().contains("roller_mass_kg") && e.to_string().contains("kg")),
        Ok(_) => panic!("accepted a NaN mass"),
    }
    // An unphysical ring displacement is reported as a numerical failure, not silently used.
    assert!(matches!(
        b.advance(
            DT,
            5,
            &still(0.0, 1e-3, 0.0, 0.0),
            &still(0.0, 1e-3, 0.0, 0.0)
        ),
        Err(Error::Numerical { .. })
    ));
}
