//! Whole-system checks of the locomotive (docs/validation.md "Whole system").

use locodyn::case::Case;
use locodyn::constants::GRAVITY_M_S2;
use locodyn::signal::{SpectrumOptions, Window, amplitude_spectrum};
use locodyn::simulation::{ExternalInputs, RunOutput, Simulation};

fn run(case: &Case) -> RunOutput {
    Simulation::from_case(case, &ExternalInputs::default())
        .unwrap()
        .run(&mut |_| {})
        .unwrap()
}

/// A short run; vehicle checks use the linear motor-bearing springs (fast), the bearing checks
/// in `bearing_in_locomotive.rs` the roller model.
fn short(mut c: Case, duration_s: f64) -> Case {
    c.run.duration_s = duration_s;
    c.run.settle_time_s = 0.3;
    c.vehicle.locomotive.motor_bearings.model =
        locodyn::vehicle::motor_bearings::MotorBearingModel::Linear;
    c
}

fn healthy() -> Case {
    let mut c = Case::default();
    c.defects.clear();
    c
}

fn channel(out: &RunOutput, name: &str) -> usize {
    out.position(name)
        .unwrap_or_else(|| panic!("no channel {name}"))
}

fn rms(out: &RunOutput, name: &str) -> f64 {
    out.stats[channel(out, name)].rms()
}

fn mean(out: &RunOutput, name: &str) -> f64 {
    out.stats[channel(out, name)].mean()
}

/// The sum of the static wheel–rail forces equals the locomotive's weight (two wheels per
/// wheelset) to rounding, 1e-14 relative (docs/validation.md "Whole system"; Newton's first law).
#[test]
fn static_wheel_loads_carry_the_weight() {
    let case = Case::default();
    let sim = Simulation::from_case(&case, &ExternalInputs::default()).unwrap();
    let total: f64 = 2.0 * sim.static_wheel_forces_n.iter().sum::<f64>();
    let p = locodyn::simulation::locomotive_params(&case);
    let weight = p.total_mass_kg() * GRAVITY_M_S2;
    // Measured 1.1e-15 (five units in the last place of the sum's rounding); 1e-14 allows the
    // rounding of any summation order, while a missing force term would be ≥ 1e-3.
    assert!(
        (total / weight - 1.0).abs() < 1e-14,
        "{total} N vs weight {weight} N: {:e}",
        total / weight - 1.0
    );
    assert!(
        (p.total_mass_kg() - 150_000.0).abs() < 1.0,
        "HXD1C 150 t (25 t axle load) preset"
    );
}

/// Steady running on a smooth rail: the mean mesh force times the pinion base radius balances
/// the motor torque (within 1 %), and the creep forces of all wheels balance the running
/// resistance of locomotive and train (within 2 %): the torque path of docs/model.md §2–4.
#[test]
fn torque_and_creep_balance_in_steady_running() {
    let case = short(healthy(), 2.0);
    let out = run(&case);
    let p = locodyn::simulation::locomotive_params(&case);
    let loco = locodyn::vehicle::Locomotive::new(p.clone(), "vehicle.locomotive").unwrap();
    let torque = mean(&out, "motor_torque_nm");
    let rb1 = loco.pinion_base_radius_m();
    let mut creep_sum = 0.0;
    for w in 1..=6 {
        let mesh = mean(&out, &format!("gear_{w}_mesh_force_n"));
        assert!(
            (mesh * rb1 / torque - 1.0).abs() < 0.01,
            "gear {w}: {mesh} N·{rb1} m vs {torque} N·m"
        );
        creep_sum += 2.0 * mean(&out, &format!("wheel_{w}_creep_force_n"));
    }
    let resistance = p.resistance_n(p.speed_m_s);
    assert!(
        (creep_sum / resistance - 1.0).abs() < 0.02,
        "creep {creep_sum} N vs resistance {resistance} N"
    );
    let speed = mean(&out, "car_body_speed_m_s");
    assert!(
        (speed - p.speed_m_s).abs() < 0.01,
        "speed held: {speed} m/s"
    );
}

fn spectrum(out: &RunOutput, name: &str, dt: f64) -> locodyn::signal::Spectrum {
    spectrum_of(&out.data[channel(out, name)], dt)
}

/// Hann-windowed amplitude spectrum of `samples` taken every `dt` s, mean removed.
fn spectrum_of(samples: &[f64], dt: f64) -> locodyn::signal::Spectrum {
    amplitude_spectrum(
        samples,
        1.0 / dt,
        SpectrumOptions {
            window: Window::Hann,
            remove_mean: true,
        },
    )
    .unwrap()
}

/// f_w = v/(2πR) and f_m = z_gear·f_w appear as spectral lines at the computed values within the
/// spectral resolution (docs/validation.md "Frequencies"; paper: 5.7 Hz and 680.5 Hz at 80 km/h).
#[test]
fn wheel_and_mesh_frequencies_in_spectra() {
    // A smooth rail, so the flat's lines are not hidden in the irregularity's broadband content.
    let mut case = short(Case::default(), 3.0);
    case.irregularity.kind = locodyn::case::IrregularityKind::None;
    let out = run(&case);
    let fw = out.wheel_rotation_hz;
    let fm = out.mesh_frequency_hz.unwrap();
    assert!(
        (fw - 5.659).abs() < 1e-3 && (fm - 679.1).abs() < 0.1,
        "fw {fw} fm {fm}"
    );
    let s = spectrum(&out, "wheel_1_rail_force_n", case.output.interval_s);
    let df = s.resolution();
    for h in 1..=3 {
        let p = s.peak_near(h as f64 * fw, 1.5 * df).unwrap();
        assert!(
            p.local_maximum,
            "wheel force line at {h}·fw = {} Hz",
            h as f64 * fw
        );
        assert!((p.interpolated_frequency - h as f64 * fw).abs() <= df);
    }
    let m = spectrum(&out, "gear_1_mesh_force_n", case.output.interval_s);
    let p = m.peak_near(fm, 1.5 * df).unwrap();
    assert!(
        p.local_maximum && (p.interpolated_frequency - fm).abs() <= df,
        "mesh line {p:?}"
    );
    let floor =
        m.amplitude.iter().filter(|a| a.is_finite()).sum::<f64>() / m.amplitude.len() as f64;
    assert!(
        p.value > 20.0 * floor,
        "the mesh line stands out: {} vs mean {floor}",
        p.value
    );
}

/// Healthy versus a 30 mm rounded flat at 80 km/h (docs/model.md §8; paper: wheel–rail force RMS
/// +6.45 kN, mesh force RMS +0.26 kN, wheelset and motor respond at f_w and harmonics, car
/// body hardly changes).
#[test]
fn healthy_versus_flat_at_80kmh() {
    let h = run(&short(healthy(), 3.0));
    let f = run(&short(Case::default(), 3.0));
    let d = |n: &str| (rms(&f, n) - rms(&h, n), rms(&h, n));
    let (dw, _) = d("wheel_1_rail_force_n");
    let (dm, _) = d("gear_1_mesh_force_n");
    let (dws, ws0) = d("wheelset_1_acceleration_m_s2");
    let (dmo, mo0) = d("motor_1_acceleration_m_s2");
    let (dc, c0) = d("car_body_acceleration_m_s2");
    eprintln!(
        "ΔRMS wheel {dw:.1} N, mesh {dm:.1} N, wheelset acc {dws:.3}/{ws0:.3}, motor acc {dmo:.3}/{mo0:.3}, car body acc {dc:.5}/{c0:.5}"
    );
    assert!(
        dw > 0.0 && dm > 0.0,
        "the flat raises the wheel–rail and mesh force RMS"
    );
    assert!(
        dws / ws0 > 0.2 && dmo / mo0 > 0.05,
        "wheelset and motor respond"
    );
    assert!(
        dc.abs() < 1e-3 * dws && dc.abs() < 1e-3,
        "the car body is isolated by the suspensions: {dc} vs {dws} m/s²"
    );
    let _ = c0;
    // The flat's own response has lines at f_w and its harmonics. Both runs see the same
    // irregularity (seed 1), whose response is nearly the same in both, so the flat's part is
    // the difference of the two histories. The flat case's spectrum alone does not show every
    // line in a 3 s record: at 3·f_w and 10·f_w the irregularity's response is larger (a check
    // on it passed at 3·f_w only because the irregularity happens to peak within 1.5 bins).
    let dt = f.time_s[1] - f.time_s[0];
    let fw = f.wheel_rotation_hz;
    for name in ["wheelset_1_acceleration_m_s2", "motor_1_acceleration_m_s2"] {
        let (i, j) = (channel(&f, name), channel(&h, name));
        let diff: Vec<f64> = f.data[i]
            .iter()
            .zip(&h.data[j])
            .map(|(a, b)| a - b)
            .collect();
        let s = spectrum_of(&diff, dt);
        // Median amplitude of the difference from 2 to 25·f_w: the floor between the lines.
        let mut band: Vec<f64> = (s.frequency.iter().zip(&s.amplitude))
            .filter(|(fr, _)| **fr > 2.0 * fw && **fr < 25.0 * fw)
            .map(|(_, a)| *a)
            .collect();
        band.sort_by(f64::total_cmp);
        let floor = band[band.len() / 2];
        for k in [1.0, 3.0, 5.0, 10.0, 20.0] {
            let p = s.peak_near(k * fw, 1.5 * s.resolution()).unwrap();
            assert!(
                p.local_maximum && (p.interpolated_frequency - k * fw).abs() <= s.resolution(),
                "{name}: the flat's line at {k}·fw = {:.2} Hz: {p:?}",
                k * fw
            );
            // Measured: 14–200 times the floor from 3·f_w on; at f_w itself an acceleration
            // line is weak (ω² times a displacement), 2 times the floor.
            if k >= 3.0 {
                assert!(
                    p.value > 10.0 * floor,
                    "{name}: the line at {k}·fw, {:e}, stands out of the floor {floor:e}",
                    p.value
                );
            }
        }
    }
}

/// The mesh-force RMS converges in the vehicle time step and in the rail modes, and the table
/// of docs/convergence.md ("Locomotive, 30 mm flat on wheelset 1, 80 km/h") is this run's to
/// its printed 0.1 N. Measured: 5e-5 → 2.5e-5 s moves it by 0.043 %, 2.5e-5 → 1.25e-5 s by
/// 0.002 % (the error falls about twentyfold per halving); rail modes to λ = 0.545 m by 0.001 %.
#[test]
fn mesh_force_rms_converges() {
    let base = short(Case::default(), 1.5);
    let value = |c: &Case| rms(&run(c), "gear_1_mesh_force_n");
    let r0 = value(&base);
    let mut fine_dt = base.clone();
    fine_dt.numerics.time_step_s = 2.5e-5;
    fine_dt.output.interval_s = 2.5e-4;
    let r_dt = value(&fine_dt);
    let mut finest_dt = base.clone();
    finest_dt.numerics.time_step_s = 1.25e-5;
    finest_dt.output.interval_s = 2.5e-4;
    let r_fdt = value(&finest_dt);
    // Modes down to one sleeper bay (7 kHz) need the finer step (Zhai: ω·Δt < 2).
    let mut modes = fine_dt.clone();
    modes.track.rail_min_wavelength_m = 0.545;
    let r_modes = value(&modes);
    eprintln!(
        "mesh RMS: dt 5e-5 {r0:.1}, 2.5e-5 {r_dt:.1}, 1.25e-5 {r_fdt:.1}; modes λmin 0.545 m {r_modes:.1}"
    );
    assert!(
        (r0 / r_fdt - 1.0).abs() < 5e-4,
        "default step: {r0} vs {r_fdt}"
    );
    assert!(
        (r_dt / r_fdt - 1.0).abs() < 1e-4,
        "halved step: {r_dt} vs {r_fdt}"
    );
    assert!(
        (r_dt - r_fdt).abs() < 0.25 * (r0 - r_fdt).abs(),
        "the error falls at least fourfold per halving (second order)"
    );
    assert!(
        (r_modes / r_dt - 1.0).abs() < 1e-4,
        "rail modes: {r_dt} vs {r_modes}"
    );
    let docs = include_str!("../../../docs/convergence.md");
    let table = md_table_after(docs, "## Locomotive, 30 mm flat on wheelset 1, 80 km/h");
    let printed: Vec<String> = [r0, r_dt, r_fdt, r_modes]
        .iter()
        .map(|r| thousands(&format!("{r:.1}")))
        .collect();
    let committed: Vec<String> = table.iter().map(|row| row[1].clone()).collect();
    assert_eq!(
        committed, printed,
        "docs/convergence.md mesh force RMS table vs this run (regenerate: \
         cargo test -p locodyn --test locomotive_validation mesh_force_rms -- --nocapture)"
    );
}

/// The body rows of the first markdown table after `heading` in `doc`, cells trimmed.
fn md_table_after(doc: &str, heading: &str) -> Vec<Vec<String>> {
    let start = doc.find(heading).expect("heading in the document");
    doc[start..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2)
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}

/// `26007.8` as the docs print it, `26 007.8` (a thin space between thousands).
fn thousands(s: &str) -> String {
    let (int, frac) = s.split_once('.').unwrap_or((s, ""));
    let mut out = String::new();
    for (i, c) in int.chars().enumerate() {
        if i > 0 && (int.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    if frac.is_empty() {
        out
    } else {
        format!("{out}.{frac}")
    }
}

/// Another axle layout is a case edit, not new code: the Bo′Bo′ example case builds, carries
/// its weight on its four wheelsets and runs.
#[test]
fn bobo_layout_is_a_case_edit() {
    let text = include_str!("../../../cases/bobo-locomotive.toml");
    let mut case = Case::from_toml_str(
        text,
        &["run.duration_s=0.6".into(), "run.settle_time_s=0.2".into()],
    )
    .unwrap();
    case.vehicle.locomotive.motor_bearings.model =
        locodyn::vehicle::motor_bearings::MotorBearingModel::Linear;
    let sim = Simulation::from_case(&case, &ExternalInputs::default()).unwrap();
    assert_eq!(sim.static_wheel_forces_n.len(), 4);
    let p = locodyn::simulation::locomotive_params(&case);
    let total: f64 = 2.0 * sim.static_wheel_forces_n.iter().sum::<f64>();
    assert!((total / (p.total_mass_kg() * GRAVITY_M_S2) - 1.0).abs() < 1e-3);
    let out = run(&case);
    assert!(
        rms(&out, "wheel_1_rail_force_n") > 0.0 && out.position("gear_4_mesh_force_n").is_some()
    );
}

/// Tooth profile deviations (load sharing) and a manufacturing error enter the mesh force:
/// the mean force stays the torque's (within 0.5 %) while its fluctuation grows.
#[test]
fn profile_deviation_and_manufacturing_error_excite_the_mesh() {
    let mut base = short(healthy(), 1.0);
    base.irregularity.kind = locodyn::case::IrregularityKind::None;
    let ideal = run(&base);
    let mut wavy = base.clone();
    wavy.vehicle.locomotive.gear.profile_waviness_m = 2.0e-6;
    let wavy = run(&wavy);
    let mut ecc = base.clone();
    ecc.vehicle.locomotive.gear.eccentricity_error_m = 50.0e-6;
    let ecc = run(&ecc);
    let s = |o: &RunOutput| o.stats[channel(o, "gear_1_mesh_force_n")];
    for o in [&wavy, &ecc] {
        assert!((s(o).mean() / s(&ideal).mean() - 1.0).abs() < 5e-3);
        assert!(
            s(o).std() > s(&ideal).std(),
            "{} vs {}",
            s(o).std(),
            s(&ideal).std()
        );
    }
}

/// Statics of the spur pair in traction (the driving pinion pushes the gear's tooth along its
/// motion, along the line of action at the pressure angle α = 20°): with the pinion ahead of the
/// axle the gear is pushed down and the pinion up; behind the axle, the reverse. The motor
/// bearings therefore carry rotor weight ± F·cos α vertically and ∓/± F·sin α horizontally,
/// F the mean mesh force (within 2 % of F).
#[test]
fn mesh_force_direction_follows_the_motor_side() {
    let mut c = short(healthy(), 1.0);
    c.irregularity.kind = locodyn::case::IrregularityKind::None;
    let out = run(&c);
    let p = locodyn::simulation::locomotive_params(&c);
    let weight = p.rotor_mass_kg * GRAVITY_M_S2;
    let alpha = 20f64.to_radians();
    for (w, side) in p.motor_sides.iter().enumerate().map(|(i, s)| (i + 1, *s)) {
        let f = mean(&out, &format!("gear_{w}_mesh_force_n"));
        let fz = mean(&out, &format!("bearing_{w}_de_fz_n"))
            + mean(&out, &format!("bearing_{w}_nde_fz_n"));
        let fx = mean(&out, &format!("bearing_{w}_de_fx_n"))
            + mean(&out, &format!("bearing_{w}_nde_fx_n"));
        // Pinion ahead (side +1): pushed up (−z), so the bearings carry less than the weight.
        let expected_z = weight - side * f * alpha.cos();
        let expected_x = side * f * alpha.sin();
        assert!(
            (fz - expected_z).abs() < 0.02 * f,
            "motor {w} (side {side}): fz {fz} vs {expected_z}"
        );
        assert!(
            (fx - expected_x).abs() < 0.02 * f,
            "motor {w} (side {side}): fx {fx} vs {expected_x}"
        );
    }
}
