//! Criterion benchmark of the roller-bearing hot loop: one vehicle step (Δt_v = 5·10⁻⁵ s,
//! 5 substeps of 10⁻⁵ s) of an NU 214 EG15 (17 rollers) under a 10 kN radial load at 300 rad/s.
//! Real-time target for 6 motors × 2 bearings at Δt_v = 5·10⁻⁵ s: 1/(20 000 · 12) s ≈ 4.2 µs
//! per bearing step on one core. Each benchmark also reports its throughput in roller-substeps
//! (17 rollers × substeps per iteration), so criterion prints the cost per roller-substep.
//! `quasi_static_vehicle_step` is the quasi-static option's step on the same bearing and ring
//! motion: one force evaluation and one cage advance (throughput: 17 roller loads).
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use locodyn::bearing::BearingGeometry;
use locodyn::bearing::dynamics::{BearingDynamicsParams, RingMotion, RollerBearing};
use locodyn::bearing::quasi_static::QuasiStaticBearing;
use std::hint::black_box;

fn nu214() -> BearingGeometry {
    BearingGeometry {
        roller_count: 17,
        rows: 1,
        roller_diameter_m: 15e-3,
        effective_length_m: 14.4e-3,
        roller_length_m: 16e-3,
        pitch_diameter_m: 98.5e-3,
        contact_angle_rad: 0.0,
        diametral_clearance_m: 20e-6,
    }
}

/// A vibrating ring (100 Hz, ±1 µm) around the 10 kN static displacement, so the load zone and
/// the cache of the previous step's end are exercised as in the coupled model.
fn ring_motion(t: f64) -> RingMotion {
    let w = 2.0 * std::f64::consts::PI * 100.0;
    RingMotion {
        displacement_m: [0.0, 22.6e-6 + 1e-6 * (w * t).sin()],
        velocity_m_s: [0.0, 1e-6 * w * (w * t).cos()],
        inner_speed_rad_s: 300.0,
        outer_speed_rad_s: 0.0,
    }
}

fn bearing_step(c: &mut Criterion) {
    let geometry = nu214();
    let params = BearingDynamicsParams::for_geometry(&geometry);
    let dt = 5e-5;
    let mut group = c.benchmark_group("bearing");
    for &(name, substeps) in &[
        ("bearing_vehicle_step_5_substeps", 5usize),
        ("bearing_vehicle_step_2_substeps", 2),
        ("bearing_vehicle_step_1_substep", 1),
    ] {
        let mut b = RollerBearing::new(&geometry, &params).expect("valid bearing");
        b.initialise(300.0, 0.0).expect("valid speeds");
        let motion = ring_motion;
        for k in 0..2000 {
            b.advance(
                dt,
                substeps,
                &motion(k as f64 * dt),
                &motion((k + 1) as f64 * dt),
            )
            .expect("warm-up");
        }
        let mut k = 2000u64;
        group.throughput(Throughput::Elements(
            (geometry.roller_count * substeps) as u64,
        ));
        group.bench_function(name, |bench| {
            bench.iter(|| {
                let t = k as f64 * dt;
                k += 1;
                black_box(
                    b.advance(dt, substeps, &motion(t), &motion(t + dt))
                        .expect("step"),
                )
            })
        });
    }
    group.finish();
}

fn quasi_static_step(c: &mut Criterion) {
    let geometry = nu214();
    let stiffness = BearingDynamicsParams::for_geometry(&geometry).contact_stiffness_n_per_m10_9;
    let mut b = QuasiStaticBearing::new(&geometry, stiffness).expect("valid bearing");
    let dt = 5e-5;
    let mut k = 0u64;
    let mut group = c.benchmark_group("bearing");
    group.throughput(Throughput::Elements(geometry.roller_count as u64));
    group.bench_function("quasi_static_vehicle_step", |bench| {
        bench.iter(|| {
            let t = k as f64 * dt;
            k += 1;
            let (from, to) = (ring_motion(t), ring_motion(t + dt));
            let force = b.inner_force_n(&to);
            b.advance(dt, &from, &to);
            black_box(force)
        })
    });
    group.finish();
}

criterion_group!(benches, bearing_step, quasi_static_step);
criterion_main!(benches);
