//! Track, contact and wheel-flat checks of docs/validation.md against closed forms.

use locodyn::case::{Case, DefectCase, DefectKind, IrregularityKind, VehicleModel};
use locodyn::simulation::{ExternalInputs, Simulation};
use locodyn::solver::SecondOrderModel;
use locodyn::solver::zhai::{State, Zhai};
use locodyn::track::{BallastedTrack, TrackParams};

/// The single-wheel flat-impact case of the validation (docs/validation.md) (the locomotive is the default vehicle).
fn single_wheel_case() -> Case {
    let mut c = Case::default();
    c.vehicle.model = VehicleModel::SingleWheel;
    c.irregularity.kind = IrregularityKind::None; // the flat alone
    c
}

fn healthy_case() -> Case {
    let mut c = single_wheel_case();
    c.defects.clear();
    c
}

/// Static rail deflection under the wheel from the static equilibrium of the coupled model.
fn static_rail_deflection(case: &Case) -> (f64, f64) {
    let sim = Simulation::from_case(case, &ExternalInputs::default()).unwrap();
    let c = sim.system.contacts()[0];
    (c.rail_displacement_m, sim.static_wheel_forces_n[0])
}

/// docs/validation.md "Track": static deflection under a single wheel load against the beam on
/// elastic foundation, w0 = P·β/(2k), β = (k/(4EI))^(1/4), k = pad, ballast and subgrade in
/// series per sleeper spacing (Timoshenko; Winkler foundation). Ballast shear off, because the
/// Winkler formula has none. Discrete supports: stiffer at a sleeper, softer between sleepers.
#[test]
fn beam_on_elastic_foundation_static_deflection() {
    let mut case = healthy_case();
    case.track.ballast_shear_stiffness_n_m = 0.0;
    case.track.rail_min_wavelength_m = 0.3;
    case.numerics.time_step_s = 1e-5; // Zhai stability with modes up to 23 kHz
    let p = case.track.to_params();
    let k = p.foundation_modulus_n_m2();
    let beta = (k / (4.0 * p.bending_stiffness_n_m2())).powf(0.25);
    let (w_at_sleeper, load) = static_rail_deflection(&case);
    let w0 = load * beta / (2.0 * k);
    let err = w_at_sleeper / w0 - 1.0;
    assert!(
        err.abs() < 0.05,
        "at a sleeper: {w_at_sleeper} m vs BOEF {w0} m ({err:+.3})"
    );
    // The static load equals the wheel weight: (1200 + 11300) kg · g.
    assert!(
        (load / (12500.0 * 9.80665) - 1.0).abs() < 1e-6,
        "static wheel load {load}"
    );
}

/// Static deflection converges in the number of rail modes (shortest wavelength).
#[test]
fn static_deflection_converges_in_modes() {
    let mut w = Vec::new();
    for lmin in [2.18, 1.09, 0.545] {
        let mut case = healthy_case();
        case.track.rail_min_wavelength_m = lmin;
        case.numerics.time_step_s = 1e-5;
        w.push(static_rail_deflection(&case).0);
    }
    let d1 = (w[1] - w[0]).abs();
    let d2 = (w[2] - w[1]).abs();
    assert!(d2 < 0.5 * d1, "differences must shrink: {w:?}");
    assert!(d2 / w[2] < 0.02, "{w:?}");
}

struct TrackOnly(BallastedTrack);

impl SecondOrderModel for TrackOnly {
    fn dof(&self) -> usize {
        self.0.dof()
    }
    fn accelerations(
        &mut self,
        _t: f64,
        x: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> locodyn::Result<()> {
        self.0.accelerations(x, v, a);
        Ok(())
    }
}

/// docs/validation.md "Track": pinned–pinned resonance of the discretely supported rail near
/// (π/l_s)²·√(EI/m)/(2π) (Euler beam): the point receptance midway between sleepers peaks there,
/// while at a sleeper it does not.
#[test]
fn pinned_pinned_resonance() {
    let p = TrackParams {
        rail_min_wavelength_m: 0.545 * 2.0 / 3.0,
        sleeper_count: 64,
        ..TrackParams::default()
    };
    let f_pp = (std::f64::consts::PI / p.sleeper_spacing_m).powi(2)
        * (p.bending_stiffness_n_m2() / p.rail_mass_kg_m).sqrt()
        / (2.0 * std::f64::consts::PI);
    let response = |x_m: f64| -> (f64, f64) {
        let dt = 1e-5;
        let samples = rail_impulse_response(&p, x_m, dt, 4000);
        // Direct DFT magnitude at 1..3 kHz, the largest peak.
        let mut best = (0.0, 0.0);
        let mut f = 1000.0;
        while f <= 3000.0 {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, y) in samples.iter().enumerate() {
                let ph = 2.0 * std::f64::consts::PI * f * i as f64 * dt;
                re += y * ph.cos();
                im += y * ph.sin();
            }
            let mag = (re * re + im * im).sqrt();
            if mag > best.1 {
                best = (f, mag);
            }
            f += 5.0;
        }
        best
    };
    let (f_mid, m_mid) = response(0.5 * p.sleeper_spacing_m);
    let (_, m_sleeper) = response(0.0);
    assert!(
        (f_mid / f_pp - 1.0).abs() < 0.03,
        "peak {f_mid} Hz vs pinned-pinned {f_pp} Hz"
    );
    assert!(
        m_mid > 3.0 * m_sleeper,
        "the peak is a mid-span resonance: {m_mid} vs {m_sleeper}"
    );
}

fn flat_case(length_mm: f64, speed_kmh: f64) -> Case {
    let mut c = single_wheel_case();
    c.run.speed_kmh = speed_kmh;
    c.run.duration_s = 0.6;
    c.run.settle_time_s = 0.0;
    c.defects = vec![DefectCase {
        wheel: 1,
        kind: DefectKind::RoundedFlat,
        length_mm,
        start_angle_deg: 30.0,
        ..DefectCase::default()
    }];
    c
}

fn force_extremes(case: &Case) -> (f64, f64) {
    let mut sim = Simulation::from_case(case, &ExternalInputs::default()).unwrap();
    let out = sim.run(&mut |_| {}).unwrap();
    let s = out.stats[0];
    (s.min, s.max)
}

/// docs/validation.md "Wheel–rail contact and flat": on a rigid track a haversine flat with
/// D = L²/(16R) first loses contact at V_c = √(8·R·P0/m_u)/π whatever its length (from the
/// curvature demand (D/2)(2πV/L)² = P0/m_u); with track compliance the threshold rises. On the
/// default (compliant) track the wheel keeps contact at V_c for 40 and 60 mm flats, and a long
/// 120 mm flat, which excites the wheel–track resonance harder, loses it by 3·V_c.
#[test]
fn flat_contact_loss_threshold_rises_with_track_compliance() {
    let m_u: f64 = 1200.0;
    let p0 = 12500.0 * 9.80665;
    let v_c = (8.0 * 0.625 * p0 / m_u).sqrt() / std::f64::consts::PI;
    assert!((v_c * 3.6 - 25.9).abs() < 0.1, "V_c = {} km/h", v_c * 3.6);
    for length_mm in [40.0, 60.0] {
        let (min, _) = force_extremes(&flat_case(length_mm, v_c * 3.6));
        assert!(
            min > 0.5 * p0,
            "L = {length_mm} mm keeps contact at V_c: min {min} N"
        );
    }
    let (min, _) = force_extremes(&flat_case(120.0, 3.0 * v_c * 3.6));
    assert_eq!(min, 0.0, "a 120 mm flat loses contact at 3 V_c");
}

/// The rigid-track limit of the same threshold, from the production flat profile: on a rigid
/// track with a rigid contact the wheel centre follows the profile, so the contact force is
/// Q = P0 − m_u·d²Z_f/dt² with Z_f(α = V·t/R) from `WheelProfile` (z down; the drop into the
/// flat needs a downward acceleration). Bisection on V for min Q = 0 over the flat gives the
/// speed of first contact loss, which must be V_c = √(8·R·P0/m_u)/π = 25.9 km/h for every
/// length (docs/validation.md "Contact-loss threshold"): within 0.5 % for 20, 40, 60 and 120 mm
/// (x_L's arcsine mapping makes the profile slightly non-haversine in time; a wrong depth law
/// D = L²/(16R) or a wrong profile would move it by the ratio of depths).
#[test]
fn rigid_track_contact_loss_speed_from_the_flat_profile() {
    use locodyn::contact::defect::rounded_flat_depth_m;
    use locodyn::contact::{WheelDefect, WheelProfile};
    let (m_u, p0, r): (f64, f64, f64) = (1200.0, 12500.0 * 9.80665, 0.625);
    let v_c = (8.0 * r * p0 / m_u).sqrt() / std::f64::consts::PI;
    for length_mm in [20.0, 40.0, 60.0, 120.0] {
        let l = length_mm * 1e-3;
        let profile = WheelProfile::new(
            r,
            vec![WheelDefect::RoundedFlat {
                length_m: l,
                depth_m: rounded_flat_depth_m(l, r),
                start_angle_rad: 0.0,
            }],
            "flat",
        )
        .unwrap();
        let span = 2.0 * (l / (2.0 * r)).asin();
        // Smallest contact force over the flat at speed v (central differences in time).
        let min_force = |v: f64| {
            let omega = v / r;
            let dt = span / omega / 4000.0;
            let z = |t: f64| profile.radius_reduction_m(omega * t);
            (1..4000)
                .map(|i| {
                    let t = i as f64 * dt;
                    let acc = (z(t + dt) - 2.0 * z(t) + z(t - dt)) / (dt * dt);
                    p0 - m_u * acc
                })
                .fold(f64::INFINITY, f64::min)
        };
        let (mut lo, mut hi) = (0.5 * v_c, 2.0 * v_c);
        assert!(min_force(lo) > 0.0 && min_force(hi) < 0.0);
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if min_force(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        assert!(
            (lo / v_c - 1.0).abs() < 5e-3,
            "L = {length_mm} mm: contact lost from {} km/h, V_c = {} km/h",
            lo * 3.6,
            v_c * 3.6
        );
    }
}

/// The non-finite guard of the time loop: a state made non-finite where no contact sees it
/// first (the sprung mass's velocity set to NaN after the static solve; the contact guard
/// checks the wheel's compression, which is still finite at the first step) stops the run at
/// that step with a numerical failure naming the first non-finite channel, the time, and what
/// to change.
#[test]
fn non_finite_guard_names_the_channel_the_time_and_the_change() {
    let mut c = single_wheel_case();
    c.run.duration_s = 0.1;
    c.run.settle_time_s = 0.0;
    let mut sim = Simulation::from_case(&c, &ExternalInputs::default()).unwrap();
    sim.state.v[1] = f64::NAN;
    match sim.run(&mut |_| {}) {
        Err(locodyn::Error::Numerical {
            time_s,
            what,
            advice,
        }) => {
            assert!(
                time_s > 0.0 && time_s <= 2.0 * c.numerics.time_step_s,
                "stopped at the first steps: {time_s} s"
            );
            assert!(
                what.contains("non-finite") && what.contains("(first in `"),
                "names the channel: {what}"
            );
            assert!(advice.contains("numerics.time_step_s"), "{advice}");
        }
        other => panic!("expected the non-finite guard, got {:?}", other.map(|_| ())),
    }
}

/// The contact guard's advice follows the cause: a round wheel on a rough track (FRA class 6,
/// no defect anywhere) tripped by a guard 1 % above its static compression is told about the
/// irregularity, not about a defect it does not have; with the reference 30 mm flat the same
/// guard names the wheel's defect and its keys.
#[test]
fn contact_guard_advice_names_the_defect_only_where_there_is_one() {
    let advice_for = |case: &Case| {
        let mut sim = Simulation::from_case(case, &ExternalInputs::default()).unwrap();
        // 1 % above the static compression: the irregularity alone moves the force by ±4 %
        // (117–125 kN about 120 kN in 1 s), the compression by ±3 %.
        sim.system.max_compression_m = 1.01 * sim.system.contacts()[0].compression_m;
        match sim.run(&mut |_| {}) {
            Err(locodyn::Error::Numerical { what, advice, .. }) => {
                assert!(what.contains("wheel 1 compresses the rail"), "{what}");
                advice
            }
            other => panic!("expected the contact guard, got {:?}", other.map(|_| ())),
        }
    };
    let mut rough = healthy_case();
    rough.irregularity.kind = IrregularityKind::Spectrum;
    rough.run.duration_s = 1.0;
    rough.run.settle_time_s = 0.1;
    let advice = advice_for(&rough);
    assert!(advice.contains("no wheel has a defect"), "{advice}");
    assert!(advice.contains("irregularity.spectrum"), "{advice}");
    assert!(!advice.contains("defects[]"), "{advice}");
    let mut flat = rough.clone();
    flat.defects = Case::default().defects;
    let advice = advice_for(&flat);
    assert!(advice.contains("wheel 1's defect"), "{advice}");
    assert!(advice.contains("defects[].length_mm"), "{advice}");
}

/// The flat's impact repeats once per wheel revolution, at f_w = v/(2πR) (docs/validation.md).
#[test]
fn flat_impact_repeats_once_per_revolution() {
    let mut case = flat_case(40.0, 80.0);
    case.run.duration_s = 1.0;
    let mut sim = Simulation::from_case(&case, &ExternalInputs::default()).unwrap();
    let out = sim.run(&mut |_| {}).unwrap();
    let f = &out.data[0];
    let t = &out.time_s;
    let static_load = out.static_wheel_forces_n[0];
    // Times where the force first exceeds 1.5× static after a quiet spell.
    let mut hits = Vec::new();
    let mut last = -1.0;
    for (ti, fi) in t.iter().zip(f) {
        if *fi > 1.2 * static_load && ti - last > 0.05 {
            hits.push(*ti);
            last = *ti;
        }
        if *fi > 1.2 * static_load {
            last = *ti;
        }
    }
    let period = 2.0 * std::f64::consts::PI * 0.625 / (80.0 / 3.6);
    assert!(hits.len() >= 4, "impacts {hits:?}");
    for w in hits.windows(2) {
        assert!(
            ((w[1] - w[0]) / period - 1.0).abs() < 0.01,
            "spacing {} vs {period}",
            w[1] - w[0]
        );
    }
}

/// Peak and minimum wheel–rail force over at least three flat impacts (after 0.2 s settling),
/// on the default track, for the issue-2 flat-impact case.
fn impact_extremes(length_mm: f64, speed_kmh: f64) -> (f64, f64) {
    let mut c = flat_case(length_mm, speed_kmh);
    let revolution_s = 2.0 * std::f64::consts::PI * 0.625 / (speed_kmh / 3.6);
    c.run.settle_time_s = 0.2;
    c.run.duration_s = 0.2 + 3.2 * revolution_s;
    force_extremes(&c)
}

/// Flat impact versus speed, 20–120 km/h, 40 and 60 mm rounded flats (D = L²/16R), default
/// track, 122.6 kN wheel load: the peak force rises with speed at every step and is higher for
/// the deeper flat; the minimum falls with speed and is lower for the deeper flat, which loses
/// contact first (at 140 km/h, where the 40 mm flat still keeps it). The table is printed for
/// README (`--nocapture`).
#[test]
fn flat_impact_versus_speed() {
    let speeds = [20.0, 40.0, 60.0, 80.0, 100.0, 120.0, 140.0];
    let mut table = Vec::new();
    for &v in &speeds {
        let a = impact_extremes(40.0, v);
        let b = impact_extremes(60.0, v);
        eprintln!(
            "| {v:.0} | {:.1} | {:.1} | {:.1} | {:.1} |",
            a.1 / 1e3,
            a.0 / 1e3,
            b.1 / 1e3,
            b.0 / 1e3
        );
        table.push((a, b));
    }
    let p0 = 12500.0 * 9.80665;
    for (i, (a, b)) in table.iter().enumerate() {
        assert!(
            b.1 > a.1 && b.0 < a.0,
            "at {} km/h the 60 mm flat is harsher",
            speeds[i]
        );
        assert!(a.1 > p0 && a.0 < p0);
    }
    for w in table.windows(2) {
        assert!(
            w[1].0.1 > w[0].0.1 && w[1].1.1 > w[0].1.1,
            "peaks rise with speed"
        );
        assert!(
            w[1].0.0 < w[0].0.0 || w[1].0.0 == 0.0,
            "minima fall with speed"
        );
    }
    let last = table[table.len() - 1];
    assert_eq!(last.1.0, 0.0, "the 60 mm flat loses contact at 140 km/h");
    assert!(last.0.0 > 0.0, "the 40 mm flat keeps contact at 140 km/h");
}

/// The rail's displacement at `x_m` (m) after each of `steps` Zhai steps of `dt_s` of the
/// track alone, after a unit impulse (1 N·s) there at t = 0: the shapes have unit modal mass,
/// so the impulse gives each mode the velocity of its shape at `x_m`.
fn rail_impulse_response(p: &TrackParams, x_m: f64, dt_s: f64, steps: usize) -> Vec<f64> {
    let mut model = TrackOnly(BallastedTrack::new(p.clone()).unwrap());
    let modes = model.0.mode_count();
    let mut shape = vec![0.0; modes];
    model.0.mode_shapes_at(x_m, &mut shape);
    let n = model.dof();
    let mut v = vec![0.0; n];
    v[..modes].copy_from_slice(&shape);
    let mut s = State::new(&mut model, 0.0, vec![0.0; n], v).unwrap();
    let mut z = Zhai::new(n);
    (0..steps)
        .map(|_| {
            z.step(&mut model, &mut s, dt_s).unwrap();
            BallastedTrack::rail_at(&shape, &s.x[..modes])
        })
        .collect()
}

/// Dynamic stiffness K(f) = F/w of the track alone at `x_m` (N/m, complex as (re, im)) at the
/// frequencies `f_hz`, from the rail's response to a unit impulse there: K = 1/H with the
/// receptance H(ω) = ∫ w(t) e^{−iωt} dt (the response has died out within `record_s`).
fn track_dynamic_stiffness(p: &TrackParams, x_m: f64, f_hz: &[f64]) -> Vec<(f64, f64)> {
    let (dt, record_s) = (2e-5, 1.0);
    let steps = (record_s / dt) as usize;
    // w(0) = 0, then the samples after each step.
    let w: Vec<f64> = std::iter::once(0.0)
        .chain(rail_impulse_response(p, x_m, dt, steps))
        .collect();
    f_hz.iter()
        .map(|f| {
            let om = 2.0 * std::f64::consts::PI * f;
            // Trapezoidal rule.
            let (mut re, mut im) = (0.0, 0.0);
            for (i, wi) in w.iter().enumerate() {
                let weight = if i == steps { 0.5 } else { 1.0 };
                let ph = om * i as f64 * dt;
                re += weight * wi * ph.cos() * dt;
                im -= weight * wi * ph.sin() * dt;
            }
            let d = re * re + im * im;
            (re / d, -im / d)
        })
        .collect()
}

/// The force `x` (sampled every `dt_s`) low-passed without phase shift: its spectrum is kept
/// below `f_pass_hz`, removed above `f_stop_hz` and tapered by a raised cosine between.
fn low_pass(x: &[f64], dt_s: f64, f_pass_hz: f64, f_stop_hz: f64) -> Vec<f64> {
    let n = x.len();
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let (fwd, inv) = (planner.plan_fft_forward(n), planner.plan_fft_inverse(n));
    let mut input = x.to_vec();
    let mut spectrum = fwd.make_output_vec();
    fwd.process(&mut input, &mut spectrum).unwrap();
    for (k, c) in spectrum.iter_mut().enumerate() {
        let f = k as f64 / (n as f64 * dt_s);
        let gain = if f <= f_pass_hz {
            1.0
        } else if f >= f_stop_hz {
            0.0
        } else {
            0.5 * (1.0 + (std::f64::consts::PI * (f - f_pass_hz) / (f_stop_hz - f_pass_hz)).cos())
        };
        *c *= gain / n as f64;
    }
    spectrum[0].im = 0.0;
    if n.is_multiple_of(2) {
        spectrum[n / 2].im = 0.0;
    }
    let mut out = inv.make_output_vec();
    inv.process(&mut spectrum, &mut out).unwrap();
    out
}

/// Jenkins' lumped track k_t − m_t·ω² + iω·c_t fitted to the model's track: stiffness and
/// mass by least squares on Re K, damping as the mean of Im K/ω, over 5–30 Hz (below the P2
/// resonance and the subgrade's at about 55 Hz). Returns (k_t N/m, m_t kg, c_t N·s/m, the
/// largest relative misfit of Re K).
fn lumped_track(p: &TrackParams) -> (f64, f64, f64, f64) {
    let f: Vec<f64> = (1..=6).map(|i| 5.0 * i as f64).collect();
    let k = track_dynamic_stiffness(p, 0.25 * p.sleeper_spacing_m, &f);
    let om2: Vec<f64> = f
        .iter()
        .map(|fi| (2.0 * std::f64::consts::PI * fi).powi(2))
        .collect();
    let n = f.len() as f64;
    let (sx, sy) = (om2.iter().sum::<f64>(), k.iter().map(|c| c.0).sum::<f64>());
    let sxx: f64 = om2.iter().map(|x| x * x).sum();
    let sxy: f64 = om2.iter().zip(&k).map(|(x, c)| x * c.0).sum();
    let m_t = -(n * sxy - sx * sy) / (n * sxx - sx * sx);
    let k_t = (sy + m_t * sx) / n;
    let c_t = om2.iter().zip(&k).map(|(x, c)| c.1 / x.sqrt()).sum::<f64>() / n;
    let misfit = om2
        .iter()
        .zip(&k)
        .map(|(x, c)| ((k_t - m_t * x) / c.0 - 1.0).abs())
        .fold(0.0, f64::max);
    (k_t, m_t, c_t, misfit)
}

/// docs/validation.md "Wheel–rail contact and flat": the P2 force of Jenkins et al. (1974),
/// P2 = P0 + 2α·V·√(m_u/(m_u+m_t))·[1 − c_t·π/(4√(k_t(m_u+m_t)))]·√(k_t·m_u) with 2α = 2πD/L
/// for a haversine flat, bounds the low-frequency part of the flat's impact.
///
/// The lumped track (k_t, m_t, c_t) is fitted to the model's own track receptance below the P2
/// resonance; its stiffness must equal the static one (P0 over the static rail deflection),
/// which checks the receptance against the static solve (measured: k_t = 92.8 MN/m against
/// 92.5 MN/m static, m_t = 341 kg, c_t = 55.1 kN·s/m, Re K within 0.3 % of the lumped
/// form). The simulated P2 is the peak of the
/// wheel–rail force low-passed without phase shift (raised-cosine taper from 1.5 to 3 times the
/// lumped P2 frequency √(k_t/(m_u+m_t))/2π, 39 Hz here), for flats of 20–60 mm at 10–120
/// km/h and of 100 mm up to 40 km/h (it loses contact at 80). Measured: it lies between 0.006 (20 mm, 80 km/h: a short flat hardly excites the
/// P2 mode, whose period is 26 ms) and 0.73 (60 and 100 mm at 10 km/h) of Jenkins' increment.
/// So the bound is close at low speed, where the flat is long against the P2 period.
#[test]
fn jenkins_p2_bounds_the_low_frequency_flat_force() {
    use std::f64::consts::PI;
    let healthy = healthy_case();
    let p = healthy.track.to_params();
    let (w0, p0) = static_rail_deflection(&healthy);
    let (k_t, m_t, c_t, misfit) = lumped_track(&p);
    assert!(
        (k_t / (p0 / w0) - 1.0).abs() < 0.01,
        "low-frequency dynamic stiffness {k_t:.4e} N/m vs static {:.4e} N/m",
        p0 / w0
    );
    assert!(
        misfit < 0.02,
        "the lumped track misfits Re K by {misfit:.3}"
    );
    assert!(
        (100.0..1000.0).contains(&m_t) && c_t > 0.0,
        "m_t {m_t} kg, c_t {c_t} N·s/m"
    );
    let m_u = 1200.0; // the single wheel's unsprung mass, kg
    let m = m_u + m_t;
    let f_p2 = (k_t / m).sqrt() / (2.0 * PI);
    let damping = 1.0 - c_t * PI / (4.0 * (k_t * m).sqrt());
    for speed_kmh in [10.0_f64, 20.0, 40.0, 80.0, 120.0] {
        let v = speed_kmh / 3.6;
        let mut last = 0.0;
        // Jenkins' force assumes contact: a 100 mm flat loses it from 80 km/h.
        let lengths: &[f64] = if speed_kmh <= 40.0 {
            &[20.0, 40.0, 60.0, 100.0]
        } else {
            &[20.0, 40.0, 60.0]
        };
        for &length_mm in lengths {
            let mut c = flat_case(length_mm, speed_kmh);
            // The first impact (the flat's edge reaches the rail at 30° of rotation) and 0.35 s
            // of its decay (about 14 P2 periods).
            c.run.duration_s = 2.0 * PI * 0.625 / v * 30.0 / 360.0 + 0.35;
            let mut sim = Simulation::from_case(&c, &ExternalInputs::default()).unwrap();
            let out = sim.run(&mut |_| {}).unwrap();
            assert!(
                out.stats[0].min > 0.0,
                "{length_mm} mm at {speed_kmh} km/h keeps contact"
            );
            let dynamic: Vec<f64> = out.data[0].iter().map(|f| f - p0).collect();
            let dt = out.time_s[1] - out.time_s[0];
            let low = low_pass(&dynamic, dt, 1.5 * f_p2, 3.0 * f_p2);
            let p2 = low.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let length = length_mm * 1e-3;
            let depth = length * length / (16.0 * 0.625);
            let two_alpha = 2.0 * PI * depth / length;
            let jenkins = two_alpha * v * (m_u / m).sqrt() * damping * (k_t * m_u).sqrt();
            assert!(
                p2 > 0.0 && p2 <= jenkins,
                "{length_mm} mm at {speed_kmh} km/h: P2 − P0 = {p2:.0} N, Jenkins {jenkins:.0} N"
            );
            assert!(
                p2 > last,
                "{length_mm} mm at {speed_kmh} km/h: P2 − P0 = {p2:.0} N, not above the shorter flat's {last:.0} N"
            );
            last = p2;
        }
    }
}
