//! The reference case's key results, pinned to release 0.1.0's output (the values of
//! `locodyn run` with no case, 10 s, before the library was restructured): the restructuring of
//! parameters, derivative, damage observer and results must not move them. Relative tolerance
//! 1e-9: the restructured code is bit-identical in practice; the margin only absorbs a
//! different summation order, never a model change.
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
    ("1-de", 255651.93967999428, 319200.7865692082),
    ("1-nde", 143934287.0425612, 2618926115.3177752),
    ("2-de", 255263.96020394884, 318406.311489143),
    ("2-nde", 151664360.3523466, 2793854406.1298127),
    ("3-de", 453873.7179537678, 691361.1644022351),
    ("3-nde", 13426012.811500438, 93351555.64336179),
    ("4-de", 256220.58886812246, 320409.1398982288),
    ("4-nde", 152780610.96617955, 2814587403.018374),
    ("5-de", 450835.90254685405, 682615.4137133968),
    ("5-nde", 13407078.141534824, 92914363.22244166),
    ("6-de", 446923.1170387699, 671144.1816289069),
    ("6-nde", 13364805.813458398, 91857180.8276107),
];

/// Reference case: wheel-1 peak and RMS force, mesh-force RMS, and both lives of all twelve
/// bearings (Lundberg–Palmgren and ISO 281, km).
#[test]
fn reference_case_results_are_pinned() {
    let out = run(&Case::default());
    let w = stat(&out, "wheel_1_rail_force_n");
    close("wheel 1 peak force", w.max, 183510.98936260046);
    close("wheel 1 force RMS", w.rms(), 120457.89276046946);
    close(
        "gear 1 mesh force RMS",
        stat(&out, "gear_1_mesh_force_n").rms(),
        25894.639602868094,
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
    within("wheel 1 peak force", w.max, 183510.98936260046, 1e-3);
    let mesh = stat(&out, "gear_1_mesh_force_n").rms();
    within("gear 1 mesh force RMS", mesh, 25894.639602868094, 1e-3);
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
