//! The time-step pre-check: Zhai's stability limit with damping, checked against closed forms
//! and direct integration, and on the reference case against the step at which the run
//! actually blows up.

use locodyn::case::Case;
use locodyn::simulation::{ExternalInputs, Simulation, stable_time_step, zhai_critical_step_s};
use locodyn::solver::SecondOrderModel;
use locodyn::solver::zhai::{State, Zhai};

/// x'' + c·x' + ω²·x = 0.
struct Sdof {
    omega: f64,
    c: f64,
}

impl SecondOrderModel for Sdof {
    fn dof(&self) -> usize {
        1
    }
    fn accelerations(
        &mut self,
        _t: f64,
        x: &[f64],
        v: &[f64],
        a: &mut [f64],
    ) -> locodyn::Result<()> {
        a[0] = -self.omega * self.omega * x[0] - self.c * v[0];
        Ok(())
    }
}

/// Largest |x| over the last quarter of `steps` steps of Zhai's method from x = 1.
fn late_amplitude(omega: f64, c: f64, dt: f64, steps: usize) -> f64 {
    let mut m = Sdof { omega, c };
    let mut s = State::new(&mut m, 0.0, vec![1.0], vec![0.0]).unwrap();
    let mut z = Zhai::new(1);
    let mut worst: f64 = 0.0;
    for k in 0..steps {
        z.step(&mut m, &mut s, dt).unwrap();
        if k > 3 * steps / 4 {
            worst = worst.max(s.x[0].abs());
        }
    }
    worst
}

/// Closed forms: undamped, ψ = φ = 1/2 is stable up to ω·Δt = 2 (the central-difference limit,
/// Hughes, The Finite Element Method, §9.1); a pure damper through the velocity update
/// v_{n+1} = v_n + Δt(3/2·a_n − 1/2·a_{n−1}), the two-step Adams–Bashforth method, whose real
/// stability interval is (−1, 0] (Hairer, Nørsett & Wanner, Solving ODEs I, §III.3), so
/// Δt < m/c.
#[test]
fn critical_step_closed_forms() {
    let w = 1.0e4;
    let dt = zhai_critical_step_s(w, 0.0, 0.5, 0.5).unwrap();
    assert!((dt * w - 2.0).abs() < 1e-5, "undamped: ω·Δt = {}", dt * w);
    let c = 5.0e3;
    let dt = zhai_critical_step_s(0.0, c, 0.5, 0.5).unwrap();
    assert!(
        (dt * c - 1.0).abs() < 1e-5,
        "pure damper: c·Δt = {}",
        dt * c
    );
    assert!(zhai_critical_step_s(0.0, 0.0, 0.5, 0.5).is_none());
}

/// The limit with damping agrees with direct integration: at ξ = 0.2, 0.5 and 2 the response
/// decays at 0.99 of the critical step and grows at 1.01 of it.
#[test]
fn critical_step_matches_direct_integration() {
    let w = 1.0e4;
    for xi in [0.2, 0.5, 2.0] {
        let c = 2.0 * xi * w;
        let dt = zhai_critical_step_s(w, c, 0.5, 0.5).unwrap();
        let below = late_amplitude(w, c, 0.99 * dt, 20_000);
        let above = late_amplitude(w, c, 1.01 * dt, 20_000);
        assert!(below < 1.0, "xi={xi}: below the limit amplitude {below}");
        assert!(above > 10.0, "xi={xi}: above the limit amplitude {above}");
    }
}

fn reference(dt: f64, margin: f64, duration: f64) -> Case {
    Case::from_toml_str(
        "",
        &[
            format!("numerics.time_step_s={dt:e}"),
            format!("numerics.stability_margin={margin}"),
            format!("run.duration_s={duration}"),
            "run.settle_time_s=0".into(),
            format!("run.output_interval_s={:e}", 10.0 * dt),
        ],
    )
    .unwrap()
}

/// The reference case: 1.4e-4 s (which blows up at t = 3.4 ms) is refused naming the key and
/// the limiting element; the default 5e-5 s is accepted.
#[test]
fn reference_case_refuses_unstable_step() {
    let e = Simulation::from_case(&reference(1.4e-4, 1.8, 0.1), &ExternalInputs::default())
        .err()
        .expect("1.4e-4 s must be refused");
    let msg = e.to_string();
    assert!(msg.contains("numerics.time_step_s"), "{msg}");
    assert!(msg.contains("allowed ≤"), "{msg}");
    assert!(msg.contains("rail mode"), "{msg}");
    Simulation::from_case(&reference(5e-5, 1.8, 0.1), &ExternalInputs::default()).unwrap();
}

/// The estimate is the real limit, not merely conservative: built at the default step, the
/// reference case runs 0.05 s at 0.99 of the critical step and blows up within 0.1 s at 1.06
/// of it (the check is bypassed by changing the step after the build).
#[test]
fn reference_case_limit_is_sharp() {
    let case = reference(5e-5, 1.8, 0.1);
    let mut sim = Simulation::from_case(&case, &ExternalInputs::default()).unwrap();
    let (x, v) = (sim.state.x.clone(), sim.state.v.clone());
    let limit = stable_time_step(&mut sim.system, &x, &v, 0.5, 0.5)
        .unwrap()
        .unwrap();
    let crit = limit.critical_step_s;
    assert!(crit > 5e-5 && crit < 1.4e-4, "critical step {crit}");
    let run_at = |factor: f64, duration: f64| {
        let dt = factor * crit;
        let case = reference(5e-5, 1.8, duration);
        let mut sim = Simulation::from_case(&case, &ExternalInputs::default()).unwrap();
        sim.settings.numerics.time_step_s = dt;
        sim.case.numerics.time_step_s = dt;
        sim.case.output.interval_s = dt;
        sim.settings.duration_s = duration;
        sim.run(&mut |_| {})
    };
    run_at(0.99, 0.05).expect("0.99 of the critical step must run");
    assert!(
        run_at(1.06, 0.1).is_err(),
        "1.06 of the critical step must blow up within 0.1 s"
    );
}

/// 500 µm of bearing clearance without damping has a static equilibrium (the damped Newton
/// retry of the static solve finds it; the undamped line search used to cycle and report a
/// failure) and runs. With the larger clearance fewer rollers carry the load, so the most loaded
/// roller carries more and the drive-end life is shorter than at the default clearance: the
/// trend of life against positive operating clearance in Harris & Kotzalas, Rolling Bearing
/// Analysis (5th ed., 2007), and ISO/TS 16281 (docs/bearing.md).
#[test]
fn wide_bearing_clearance_runs_and_shortens_the_life() {
    let life = |extra: &[&str]| {
        let mut set: Vec<String> =
            vec!["run.duration_s=0.3".into(), "run.settle_time_s=0.1".into()];
        set.extend(extra.iter().map(|s| s.to_string()));
        let case = Case::from_toml_str("", &set).unwrap();
        let mut sim = Simulation::from_case(&case, &ExternalInputs::default())
            .expect("the static solve converges");
        let out = sim.run(&mut |_| {}).expect("the run completes");
        let b = out.bearings.iter().find(|b| b.id == "1-de").unwrap();
        b.damage.lundberg_palmgren.life_km()
    };
    let default = life(&[]);
    let wide = life(&[
        "vehicle.locomotive.motor_bearings.operating_clearance_um=500",
        "vehicle.locomotive.motor_bearings.damping_ns_m=0",
    ]);
    assert!(default.is_finite() && wide.is_finite(), "{default} {wide}");
    assert!(
        wide < default,
        "500 µm: {wide} km, default clearance: {default} km"
    );
}
