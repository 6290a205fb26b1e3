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
    sim.settings.integrator = integrator;
    sim.run(&mut |_| {}).unwrap()
}

fn channel<'a>(out: &'a RunOutput, name: &str) -> &'a [f64] {
    &out.data[out.channel_names.iter().position(|n| n == name).unwrap()]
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

/// RK4 through the multi-rate path agrees with Zhai's method on the locomotive with roller
/// bearings and a 30 mm flat impact. The reference for "agrees" is Zhai's own discretisation
/// error, estimated by Richardson extrapolation from a run at half the step (error of a
/// second-order method at Δt ≈ 4/3·|x(Δt) − x(Δt/2)|): RK4 (fourth order) must sit within that
/// error band of Zhai at Δt, on the wheel–rail force and the drive-end bearing force.
#[test]
fn rk4_agrees_with_zhai_on_the_locomotive() {
    // 0.12 s covers the first flat impact (start angle 90°: the flat reaches the rail after a
    // quarter revolution, 0.044 s at 80 km/h).
    let case = short_case(0.12, &[]);
    let half = short_case(0.12, &["run.time_step_s=2.5e-5"]);
    let zhai = run_with(&case, Integrator::Zhai);
    let zhai_half = run_with(&half, Integrator::Zhai);
    let rk4 = run_with(&case, Integrator::Rk4);
    for name in [
        "wheel_1_rail_force_n",
        "bearing_1_de_fz_n",
        "gear_1_mesh_force_n",
    ] {
        let (z, r) = (channel(&zhai, name), channel(&rk4, name));
        // Zhai at Δt/2, sampled at the Δt instants (output every 5e-5 s in both).
        let zh = channel(&zhai_half, name);
        assert_eq!(z.len(), zh.len(), "{name}: same output instants");
        let peak = |s: &[f64]| s.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let diff = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(p, q)| (p - q).powi(2))
                .sum::<f64>()
                .sqrt()
                / (a.len() as f64).sqrt()
        };
        let zhai_error = 4.0 / 3.0 * diff(z, zh);
        let rk4_vs_zhai = diff(r, z);
        eprintln!(
            "{name}: peak {:.4e}, Zhai error (Richardson) {zhai_error:.3e}, |RK4 − Zhai| {rk4_vs_zhai:.3e}",
            peak(z)
        );
        assert!(
            rk4_vs_zhai < 1.5 * zhai_error + 1e-6 * peak(z),
            "{name}: RK4 differs from Zhai by {rk4_vs_zhai:.3e} RMS, Zhai's own error is {zhai_error:.3e}"
        );
    }
}
