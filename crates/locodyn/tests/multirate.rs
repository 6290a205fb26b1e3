//! The multi-rate contract of the vehicle–track model (docs/architecture.md): the derivative is
//! pure, sub-models (roller–cage dynamics, speed controller) advance once per accepted step, and
//! a second integrator (RK4) driven through the same mechanism agrees with Zhai's method.

use locodyn::case::Case;
use locodyn::simulation::{ExternalInputs, Integrator, RunOutput, Simulation};
use locodyn::solver::SecondOrderModel;

fn short_case(duration_s: f64, extra: &[&str]) -> Case {
    let mut set: Vec<String> = vec![
        format!("run.duration_s={duration_s}"),
        "run.settle_time_s=0".into(),
        "run.output_interval_s=5e-5".into(),
    ];
    set.extend(extra.iter().map(|s| s.to_string()));
    Case::from_toml_str("", &set).unwrap()
}

fn run_with(case: &Case, integrator: Integrator) -> RunOutput {
    let mut sim = Simulation::from_case(case, &ExternalInputs::default()).unwrap();
    sim.settings.numerics.integrator = integrator;
    sim.run(&mut |_| {}).unwrap()
}

fn channel<'a>(out: &'a RunOutput, name: &str) -> &'a [f64] {
    &out.data[out.position(name).unwrap()]
}

/// Evaluating the derivative on trial states changes nothing: the same state gives bit-identical
/// accelerations before and after, with the roller bearings in the model.
#[test]
fn derivative_is_pure() {
    let case = short_case(0.01, &[]);
    let mut sim = Simulation::from_case(&case, &ExternalInputs::default()).unwrap();
    // A few accepted steps so the rollers and the controller have states of their own.
    sim.settings.duration_s = 2e-3;
    sim.run(&mut |_| {}).unwrap();
    let (t, x, v) = (sim.state.t_s, sim.state.x.clone(), sim.state.v.clone());
    let n = x.len();
    let mut a1 = vec![0.0; n];
    sim.system.accelerations(t, &x, &v, &mut a1).unwrap();
    let mut trial_x = x.clone();
    let mut trial_v = v.clone();
    for (i, (xi, vi)) in trial_x.iter_mut().zip(&mut trial_v).enumerate() {
        *xi += 1e-6 * ((i % 7) as f64 - 3.0);
        *vi += 1e-3 * ((i % 5) as f64 - 2.0);
    }
    let mut scratch = vec![0.0; n];
    for _ in 0..3 {
        sim.system
            .accelerations(t + 1e-5, &trial_x, &trial_v, &mut scratch)
            .unwrap();
    }
    let mut a2 = vec![0.0; n];
    sim.system.accelerations(t, &x, &v, &mut a2).unwrap();
    assert_eq!(a1, a2, "trial evaluations changed the derivative");
    assert_ne!(scratch, a1, "the trial state was a different state");
}

fn rms_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "same output instants");
    let sum: f64 = a.iter().zip(b).map(|(p, q)| (p - q).powi(2)).sum();
    (sum / a.len() as f64).sqrt()
}

struct Convergence {
    /// Zhai's own error at Δt by Richardson extrapolation (second order: 4/3·|x(Δt) − x(Δt/2)|).
    zhai_error: f64,
    /// RMS difference RK4 − Zhai at Δt and at Δt/2.
    rk4_vs_zhai: [f64; 2],
}

/// Zhai and RK4 at Δt = 5e-5 s and 2.5e-5 s on a 0.12 s locomotive run with a 30 mm flat
/// (start angle 90°: the flat reaches the rail after a quarter revolution, 0.044 s at 80 km/h).
fn convergence(extra: &[&str], names: &[&str]) -> Vec<Convergence> {
    let case = short_case(0.12, extra);
    let mut e2 = extra.to_vec();
    e2.push("run.time_step_s=2.5e-5");
    let half = short_case(0.12, &e2);
    let zhai = run_with(&case, Integrator::Zhai);
    let zhai_half = run_with(&half, Integrator::Zhai);
    let rk4 = run_with(&case, Integrator::Rk4);
    let rk4_half = run_with(&half, Integrator::Rk4);
    names
        .iter()
        .map(|name| {
            let c = |o: &RunOutput| channel(o, name).to_vec();
            let r = Convergence {
                zhai_error: 4.0 / 3.0 * rms_diff(&c(&zhai), &c(&zhai_half)),
                rk4_vs_zhai: [
                    rms_diff(&c(&rk4), &c(&zhai)),
                    rms_diff(&c(&rk4_half), &c(&zhai_half)),
                ],
            };
            eprintln!(
                "{name}: Zhai error (Richardson) {:.3e}, |RK4 − Zhai| {:.3e} at Δt, {:.3e} at Δt/2",
                r.zhai_error, r.rk4_vs_zhai[0], r.rk4_vs_zhai[1]
            );
            r
        })
        .collect()
}

/// A convergence study, the reference there is for the coupled model: with linear motor
/// bearings (no sub-model with a clock of its own), RK4 (fourth order) sits within Zhai's own
/// discretisation error at Δt, and the RK4–Zhai difference falls when Δt is halved, on the
/// wheel–rail force, the mesh force and the drive-end bearing force.
#[test]
fn rk4_and_zhai_converge_together_with_linear_bearings() {
    let names = [
        "wheel_1_rail_force_n",
        "gear_1_mesh_force_n",
        "bearing_1_de_fz_n",
    ];
    let runs = convergence(&["vehicle.locomotive.motor_bearings.model=linear"], &names);
    for (name, r) in names.iter().zip(runs) {
        let [d1, d2] = r.rk4_vs_zhai;
        assert!(
            d1 < 1.5 * r.zhai_error,
            "{name}: RK4 differs from Zhai by {d1:.3e} RMS, Zhai's own error is {:.3e}",
            r.zhai_error
        );
        assert!(
            d1 / d2 > 2.0,
            "{name}: no convergence: {d1:.3e} at Δt, {d2:.3e} at Δt/2"
        );
    }
}

/// With the roller–cage model, RK4's stages see the roller states held at the step start (the
/// multi-rate contract), so only the vehicle–track forces are a cross-check: the wheel–rail and
/// mesh forces converge together as above. The drive-end bearing force differs from Zhai's by
/// about 1.1–1.3 kN RMS (3.5 % of its 31.6 kN mean) at both steps; docs/architecture.md says
/// why Zhai's method is the one for bearing loads.
#[test]
fn rk4_and_zhai_converge_together_with_roller_bearings() {
    let names = [
        "wheel_1_rail_force_n",
        "gear_1_mesh_force_n",
        "bearing_1_de_fz_n",
    ];
    let runs = convergence(&[], &names);
    for (name, r) in names.iter().zip(&runs).take(2) {
        let [d1, d2] = r.rk4_vs_zhai;
        assert!(
            d1 / d2 > 1.6,
            "{name}: no convergence: {d1:.3e} at Δt, {d2:.3e} at Δt/2"
        );
    }
    assert!(
        runs[0].rk4_vs_zhai[0] < 1.5 * runs[0].zhai_error,
        "wheel force: RK4 outside Zhai's error band"
    );
}
