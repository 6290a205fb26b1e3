//! The reference case's key results, pinned to the output of `locodyn run` with no case (10 s):
//! refactoring and optimisation must not move them. Relative tolerance 1e-9: the code is
//! bit-identical in practice; the margin only absorbs a different summation order, never a
//! model change.
//!
//! History of the pins: release 0.1.0's values held through the restructuring of parameters,
//! derivative, damage observer and results and through the SIMD kernels. They were re-pinned
//! once, on 2026-12-20, for a model change: Kalker's C11 of the creep law from his table instead
//! of a quadratic fit that was 6.5 % high at the default contact (a/b = 1.63). That moved the
//! wheel-1 peak force by +0.16 %, the gear-1 mesh-force RMS by +0.002 %, the drive-end lives by
//! −0.001 … +0.036 % (L–P and ISO 281) and the non-drive-end lives by −0.009 … +0.54 % (lightly
//! loaded bearings, whose lives move by up to 0.4 % with rounding alone, docs/convergence.md).
//!
//! The full 10 s reference case takes about 20 s in the test profile, the quasi-static one a
//! fifth of that.

use locodyn::case::Case;
use locodyn::simulation::{ExternalInputs, RunOutput, Simulation};

fn run(case: &Case) -> RunOutput {
    Simulation::from_case(case, &ExternalInputs::default())
        .unwrap()
        .run(&mut |_| {})
        .unwrap()
}

fn stat(out: &RunOutput, name: &str) -> locodyn::simulation::ChannelStats {
    out.stats[out.position(name).unwrap()]
}

fn close(what: &str, got: f64, pinned: f64) {
    assert!(
        ((got - pinned) / pinned).abs() < 1e-9,
        "{what}: {got:.12e}, pinned {pinned:.12e}"
    );
}

/// The twelve bearings' lives of the reference case (roller model): id, Lundberg–Palmgren and
/// ISO 281 life, km.
const REFERENCE_LIVES_KM: [(&str, f64, f64); 12] = [
    ("1-de", 255701.9846555176, 319314.7041721641),
    ("1-nde", 144654939.5974051, 2632948607.9198794),
    ("2-de", 255274.88465348457, 318472.0819370885),
    ("2-nde", 151733319.98370764, 2794082658.1472707),
    ("3-de", 453868.7653188848, 691374.196871508),
    ("3-nde", 13430966.495059097, 93398408.26885347),
    ("4-de", 256231.7661410417, 320454.4910008189),
    ("4-nde", 152797756.8544922, 2814343352.5148525),
    ("5-de", 450891.863377478, 682808.9378583374),
    ("5-nde", 13409237.763100684, 93022493.29744709),
    ("6-de", 447010.6201716462, 671353.8627503373),
    ("6-nde", 13371418.693596842, 91962971.99989563),
];

/// Reference case: wheel-1 peak and RMS force, mesh-force RMS, and both lives of all twelve
/// bearings (Lundberg–Palmgren and ISO 281, km).
#[test]
fn reference_case_results_are_pinned() {
    let out = run(&Case::default());
    let w = stat(&out, "wheel_1_rail_force_n");
    close("wheel 1 peak force", w.max, 183800.87321410852);
    close("wheel 1 force RMS", w.rms(), 120457.85907288195);
    close(
        "gear 1 mesh force RMS",
        stat(&out, "gear_1_mesh_force_n").rms(),
        25895.133245351775,
    );
    let pinned = REFERENCE_LIVES_KM;
    assert_eq!(out.bearings.len(), pinned.len());
    for (b, (id, lp_km, iso_km)) in out.bearings.iter().zip(pinned) {
        assert_eq!(b.id, id);
        close(
            &format!("{id} L–P life"),
            b.damage.lundberg_palmgren.life_km(),
            lp_km,
        );
        close(
            &format!("{id} ISO 281 life"),
            b.damage.iso281.life_km(),
            iso_km,
        );
    }
}

/// Single-wheel model with the reference track and flat: peak and RMS wheel–rail force.
#[test]
fn single_wheel_results_are_pinned() {
    let case = Case::from_toml_str("[vehicle]\nmodel = \"single-wheel\"\n", &[]).unwrap();
    let out = run(&case);
    let w = stat(&out, "wheel_1_rail_force_n");
    close("wheel 1 peak force", w.max, 184736.63237822783);
    close("wheel 1 force RMS", w.rms(), 122777.47372871928);
}

/// The quasi-static bearing option against the roller model on the reference case. In the
/// quasi-static limit the roller model's loads are the static load distribution (Harris &
/// Kotzalas, Rolling Bearing Analysis, ch. 7: roller dynamics add only traction, the
/// centrifugal roller load and the cage's spacing errors), so the two may differ only by those
/// terms: every drive-end life (heavily loaded, wide load zone) within 0.5 %, every non-drive-end
/// life (light load, few rollers carrying) within 3 %, and the wheel force and mesh force, which
/// the bearing barely feeds back into, within 0.1 %. These are the bounds the README and
/// docs/model.md §5 give users to choose the option by.
#[test]
fn quasi_static_bearings_stay_close_to_the_roller_model() {
    let case = Case::from_toml_str(
        "[vehicle.locomotive.motor_bearings]\nmodel = \"quasi-static\"\n",
        &[],
    )
    .unwrap();
    let out = run(&case);
    let within = |what: &str, got: f64, roller: f64, bound: f64| {
        let d = got / roller - 1.0;
        assert!(
            d.abs() < bound,
            "{what}: quasi-static {got:.6e}, roller {roller:.6e} ({:+.3} %, bound {} %)",
            100.0 * d,
            100.0 * bound
        );
    };
    let w = stat(&out, "wheel_1_rail_force_n");
    within("wheel 1 peak force", w.max, 183800.87321410852, 1e-3);
    let mesh = stat(&out, "gear_1_mesh_force_n").rms();
    within("gear 1 mesh force RMS", mesh, 25895.133245351775, 1e-3);
    assert_eq!(out.bearings.len(), REFERENCE_LIVES_KM.len());
    for (b, (id, lp_km, iso_km)) in out.bearings.iter().zip(REFERENCE_LIVES_KM) {
        assert_eq!(b.id, id);
        let bound = if id.ends_with("-nde") { 0.03 } else { 0.005 };
        let lp = b.damage.lundberg_palmgren.life_km();
        within(&format!("{id} L–P life"), lp, lp_km, bound);
        let iso = b.damage.iso281.life_km();
        within(&format!("{id} ISO 281 life"), iso, iso_km, bound);
    }
}

/// The roller bearings spread over two threads (the two bogies' motors, as `locodyn run
/// --threads 2` does) give the serial run's results bit for bit: every bearing integrates its own
/// rollers between the same ring motions, whatever thread runs it.
#[test]
fn two_threads_give_the_serial_results_bit_for_bit() {
    let case = Case::from_toml_str("[run]\nduration_s = 0.6\nsettle_time_s = 0.1\n", &[]).unwrap();
    let serial = run(&case);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let parallel = pool.install(|| {
        let mut sim = Simulation::from_case(&case, &ExternalInputs::default()).unwrap();
        sim.set_threads(2);
        sim.run(&mut |_| {}).unwrap()
    });
    assert_eq!(serial.bearings.len(), 12);
    for (s, p) in serial.bearings.iter().zip(&parallel.bearings) {
        let (ds, dp) = (&s.damage, &p.damage);
        assert_eq!(
            ds.lundberg_palmgren.damage(),
            dp.lundberg_palmgren.damage(),
            "{}",
            s.id
        );
        assert_eq!(ds.iso281.damage(), dp.iso281.damage(), "{}", s.id);
    }
    for (i, (a, b)) in serial.stats.iter().zip(&parallel.stats).enumerate() {
        assert_eq!(
            (a.max, a.min, a.rms()),
            (b.max, b.min, b.rms()),
            "{}",
            serial.channels[i].name
        );
    }
}
