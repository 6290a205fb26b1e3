//! Criterion benchmarks of the gear hot paths: mesh-stiffness lookup and mesh force evaluation.
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use locodyn::gear::{
    GearMesh, GearPair, GearPairParams, MeshExcitation, MeshState, MeshStiffness, ProfileDeviation,
    TvmsOptions,
};

fn gear(c: &mut Criterion) {
    let pair = GearPair::new(GearPairParams::hxd1c_estimate()).unwrap();
    let tvms = MeshStiffness::new(&pair, &TvmsOptions::default()).unwrap();
    let mesh = GearMesh::new(&pair, -0.35, 0.1e-3, 4.0e4).unwrap();
    // A pinion turning at 80 km/h (≈ 185 rad/s) sampled every 5e−5 s (the vehicle step).
    let dtheta = 185.0 * 5e-5;

    c.bench_function("gear/tvms_lookup", |b| {
        let mut theta = 0.0;
        b.iter(|| {
            theta += dtheta;
            black_box(tvms.at_pinion_angle(black_box(theta)))
        })
    });

    c.bench_function("gear/tvms_lookup_both_flanks", |b| {
        let mut theta = 0.0;
        b.iter(|| {
            theta += dtheta;
            let t = black_box(theta);
            black_box(tvms.at_pinion_angle(t) + tvms.back_flank_at_pinion_angle(t))
        })
    });

    c.bench_function("gear/mesh_force", |b| {
        let mut state = MeshState {
            pinion_angle_rad: 0.2e-3 / pair.pinion.base_radius_m,
            pinion_rate_rad_s: 185.0,
            gear_rate_rad_s: 185.0 / pair.gear_ratio(),
            pinion_displacement_m: [1e-6, -2e-6],
            gear_velocity_m_s: [0.01, 0.003],
            ..MeshState::default()
        };
        b.iter(|| {
            state.pinion_angle_rad += dtheta;
            state.gear_angle_rad += dtheta / pair.gear_ratio();
            let s = black_box(&state);
            let excitation = MeshExcitation {
                forward_stiffness_n_m: tvms.at_pinion_angle(s.pinion_angle_rad),
                backward_stiffness_n_m: tvms.back_flank_at_pinion_angle(s.pinion_angle_rad),
                error_m: 0.0,
                error_rate_m_s: 0.0,
            };
            black_box(mesh.evaluate(s, &excitation))
        })
    });

    let devs: Vec<ProfileDeviation> = (0..23)
        .map(|i| ProfileDeviation::Sinusoidal {
            offset_m: 0.0,
            amplitude_m: 5e-6,
            wavelength_m: pair.path_length_m() / 2.0,
            phase_rad: 0.3 * i as f64,
        })
        .collect();
    c.bench_function("gear/load_sharing_direct", |b| {
        let mut theta = 0.0;
        b.iter(|| {
            theta += dtheta;
            black_box(
                tvms.loaded_at_pinion_angle(black_box(theta), &devs, 75e3)
                    .unwrap(),
            )
        })
    });
}

criterion_group!(benches, gear);
criterion_main!(benches);
