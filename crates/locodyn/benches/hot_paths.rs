//! Criterion benchmarks of the vehicle–track hot paths: one coupled step (single wheel, and the
//! locomotive with linear motor bearings), the Miner damage step of the locomotive's twelve
//! bearings, the running channel statistics, the track forces
//! alone, a whole 10 s single-wheel run at 80 km/h (the real-time factor of README), and the
//! dense solve of the static equilibrium's Newton step (390 unknowns, as for the locomotive on
//! the default track) with locodyn's LU beside nalgebra's.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use locodyn::case::Case;
use locodyn::simulation::{ExternalInputs, MinerObserver, Observer, Simulation, StatsObserver};
use locodyn::solver::zhai::Zhai;
use locodyn::track::{BallastedTrack, TrackParams};

fn single_wheel_case() -> Case {
    let mut c = Case::default();
    c.vehicle.model = locodyn::case::VehicleModel::SingleWheel;
    c.irregularity.kind = locodyn::case::IrregularityKind::None;
    c
}

/// One Zhai step of the coupled system of `case`, benchmarked as `name`; returns the
/// simulation after the benchmark, for benchmarks of what follows a step.
fn coupled_step(c: &mut Criterion, name: &str, case: &Case) -> Simulation {
    let mut sim = Simulation::from_case(case, &ExternalInputs::default()).unwrap();
    let mut zhai = Zhai::new(sim.state.x.len());
    let dt = case.numerics.time_step_s;
    c.bench_function(name, |b| {
        b.iter(|| {
            zhai.step(&mut sim.system, &mut sim.state, black_box(dt))
                .unwrap()
        })
    });
    sim
}

fn vehicle_track_step(c: &mut Criterion) {
    coupled_step(c, "single_wheel_vehicle_track_step", &single_wheel_case());
}

/// One step of the locomotive with linear motor bearings (six wheels on the track, no roller
/// model), and the Miner observer's damage step of its twelve bearings after it.
fn locomotive_linear_step(c: &mut Criterion) {
    let mut case = Case::default();
    case.vehicle.locomotive.motor_bearings.model =
        locodyn::vehicle::motor_bearings::MotorBearingModel::Linear;
    let sim = coupled_step(c, "locomotive_linear_vehicle_track_step", &case);
    let dt = case.numerics.time_step_s;
    let mut miner = MinerObserver::new(&sim.system.vehicle, &sim.bearing_life, 0.0).unwrap();
    let t = sim.state.t_s;
    c.bench_function("miner_observer_step_12_bearings", |b| {
        b.iter(|| miner.observe(black_box(t), black_box(dt), &sim.system.vehicle))
    });
}

/// The running statistics of the 152 reference channels, one step.
fn channel_statistics(c: &mut Criterion) {
    let channels = 152;
    let mut stats = StatsObserver::new(channels, 0.0);
    let x: Vec<f64> = (0..channels)
        .map(|i| (i as f64 * 0.37).sin() * 1e4)
        .collect();
    let mut step = 0;
    c.bench_function("stats_observer_step_152_channels", |b| {
        b.iter(|| {
            step += 1;
            stats.observe(step, 1.0, black_box(&x))
        })
    });
}

fn track_forces(c: &mut Criterion) {
    let mut track = BallastedTrack::new(TrackParams::default()).unwrap();
    let n = track.dof();
    let x: Vec<f64> = (0..n).map(|i| 1e-5 * (i as f64).sin()).collect();
    let v: Vec<f64> = (0..n).map(|i| 1e-3 * (i as f64).cos()).collect();
    let mut a = vec![0.0; n];
    c.bench_function("track_accelerations_128_sleepers", |b| {
        b.iter(|| track.accelerations(black_box(&x), black_box(&v), &mut a))
    });
}

fn mode_shapes(c: &mut Criterion) {
    let track = BallastedTrack::new(TrackParams::default()).unwrap();
    let mut shape = vec![0.0; track.mode_count()];
    let mut x = 0.0;
    c.bench_function("track_mode_shapes_at_129_modes", |b| {
        b.iter(|| {
            x += 0.0011;
            track.mode_shapes_at(black_box(x), &mut shape);
            black_box(shape[1])
        })
    });
}

fn single_wheel_run_10s(c: &mut Criterion) {
    let mut group = c.benchmark_group("runs");
    group.sample_size(10);
    // The README's single-wheel row: the default case (30 mm flat, FRA class-6 rail) with
    // `vehicle.model = "single-wheel"`.
    let mut case = Case::default();
    case.vehicle.model = locodyn::case::VehicleModel::SingleWheel;
    group.bench_function("single_wheel_10s_80kmh_30mm_flat", |b| {
        b.iter(|| {
            let mut sim = Simulation::from_case(&case, &ExternalInputs::default()).unwrap();
            sim.run(&mut |_| {}).unwrap()
        })
    });
    group.finish();
}

/// A well-conditioned dense 390 × 390 system that needs pivoting, column-major.
fn dense_system(m: usize) -> (Vec<f64>, Vec<f64>) {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = || {
        // xorshift64*: deterministic pseudo-random values in (−1, 1).
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    let a: Vec<f64> = (0..m * m)
        .map(|k| next() + if k % (m + 1) == 0 { 4.0 } else { 0.0 })
        .collect();
    let b: Vec<f64> = (0..m).map(|_| next()).collect();
    (a, b)
}

fn static_solve_lu(c: &mut Criterion) {
    let m = 390;
    let (a, b) = dense_system(m);
    let mut group = c.benchmark_group("static_solve");
    group.sample_size(20);
    group.bench_function("dense_lu_solve_390", |bench| {
        let (mut work, mut x) = (a.clone(), b.clone());
        bench.iter(|| {
            work.copy_from_slice(&a);
            x.copy_from_slice(&b);
            black_box(locodyn::solver::dense_lu::solve_in_place(
                &mut work, m, &mut x,
            ))
        })
    });
    group.bench_function("nalgebra_lu_solve_390", |bench| {
        let am = nalgebra::DMatrix::from_column_slice(m, m, &a);
        let bv = nalgebra::DVector::from_column_slice(&b);
        bench.iter(|| black_box(am.clone().lu().solve(&bv)))
    });
    group.finish();
}

criterion_group!(
    benches,
    vehicle_track_step,
    locomotive_linear_step,
    channel_statistics,
    track_forces,
    mode_shapes,
    single_wheel_run_10s,
    static_solve_lu
);
criterion_main!(benches);
