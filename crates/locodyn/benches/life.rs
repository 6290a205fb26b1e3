//! Criterion benchmarks of the per-step fatigue-damage functions (allocation-free hot paths):
//! Lundberg–Palmgren damage from a roller-load slice, ISO 281 damage with a_ISO per step, and a
//! Miner accumulator step of both. Also the static load-distribution solve (not per step in the
//! dynamics model, but per row of a CLI load history).
use criterion::{Criterion, criterion_group, criterion_main};
use locodyn::bearing::load_distribution::{StaticLoadDistribution, StiffnessModel};
use locodyn::bearing::presets::preset;
use locodyn::bearing::rating::Ratings;
use locodyn::life::iso281::{Contamination, Iso281Params, Lubrication};
use locodyn::life::iso16281::{Iso16281, Iso16281Options};
use locodyn::life::lundberg_palmgren::{LAMBDA_DEFAULT, LundbergPalmgren, RotatingRing};
use locodyn::life::miner::{BearingDamage, BearingLifeModels};
use std::hint::black_box;

fn life(c: &mut Criterion) {
    let g = preset("NU214EG15")
        .unwrap()
        .geometry_with_clearance_m(0.03e-3)
        .unwrap();
    let r = Ratings::from_geometry(&g).unwrap();
    let lp = LundbergPalmgren::new(&g, LAMBDA_DEFAULT, RotatingRing::Inner).unwrap();
    let iso = Iso281Params {
        dynamic_rating_n: r.dynamic_n,
        fatigue_limit_n: r.fatigue_limit_n,
        pitch_diameter_mm: g.pitch_diameter_mm(),
        reliability_percent: 90.0,
        lubrication: Some(Lubrication {
            viscosity_mm2_s: 20.0,
            contamination: Contamination::Value(0.5),
            ep_additives: false,
        }),
    }
    .at_speed(2000.0)
    .unwrap();
    let dist = StaticLoadDistribution::from_model(&g, StiffnessModel::Iso16281).unwrap();
    let (_, q) = dist.solve_radial(12e3).unwrap();

    c.bench_function("lp_damage_per_rev_z17", |b| {
        b.iter(|| lp.damage_per_rev(black_box(&q)))
    });
    c.bench_function("iso281_damage_per_rev", |b| {
        b.iter(|| iso.damage_per_rev(black_box(12e3)))
    });
    let models = BearingLifeModels {
        lundberg_palmgren: lp,
        iso281: iso,
    };
    let mut acc = BearingDamage::default();
    c.bench_function("miner_step_both_methods", |b| {
        b.iter(|| {
            acc.step(
                &models,
                black_box(&q),
                black_box(12e3),
                black_box(0.0033),
                2.2e-4,
                1e-5,
            )
        })
    });
    let mut buf = vec![0.0; 17];
    c.bench_function("static_load_distribution_solve", |b| {
        b.iter(|| dist.solve(black_box(9e3), black_box(7e3), 0.66, &mut buf))
    });
    let ts = Iso16281::new(&g, r.dynamic_n, &Iso16281Options::default()).unwrap();
    c.bench_function("iso16281_solve_30_laminae", |b| {
        b.iter(|| ts.solve(black_box(12e3)))
    });
}

criterion_group!(benches, life);
criterion_main!(benches);
