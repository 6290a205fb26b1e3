//! Builds a case in code (the reference locomotive, 1 s, with a 30 mm flat), runs it, and prints
//! the typed summary's headline numbers and one channel found by its description.
//!
//! `cargo run --release -p locodyn --example run_case`

use locodyn::case::Case;
use locodyn::channels::{Entity, Quantity};
use locodyn::simulation::{ExternalInputs, Simulation};
use locodyn::summary::Summary;

fn main() -> locodyn::Result<()> {
    // Any key of a case file can be set like on the command line.
    let case = Case::from_toml_str(
        "name = \"example\"\n[run]\nspeed_kmh = 80.0\n",
        &["run.duration_s=1".into(), "run.settle_time_s=0.2".into()],
    )?;
    let mut sim = Simulation::from_case(&case, &ExternalInputs::default())?;
    let out = sim.run(&mut |_| {})?;
    let summary = Summary::new(&case, &out);
    println!(
        "case `{}` ({:?}): {} km/h, {:.1} m, fw = {:.3} Hz, fm = {:.1} Hz, {} steps",
        summary.case,
        summary.vehicle_model,
        summary.speed_kmh,
        summary.distance_m,
        summary.wheel_rotation_hz,
        summary.mesh_frequency_hz.unwrap_or(0.0),
        summary.performance.vehicle_steps
    );
    for w in summary.wheels.iter().take(2) {
        println!(
            "wheel {}: static {:.0} N, rms {:.0} N, max {:.0} N",
            w.id, w.force_n.static_n, w.force_n.rms, w.force_n.max
        );
    }
    for b in summary.motor_bearings(1) {
        println!(
            "bearing {} ({}): life L-P {:.4e} km, ISO 281 {:.4e} km",
            b.id, b.designation, b.lundberg_palmgren.life_km, b.iso281.life_km
        );
    }
    // A channel selected by what it is, not by its name.
    if let Some(i) = out.find(Entity::Wheel(1), Quantity::RailForce) {
        let c = &out.channels[i];
        let s = &out.stats[i];
        println!(
            "{} ({}): mean {:.1} {unit}, rms {:.1} {unit}, max {:.1} {unit}, {} samples recorded",
            c.label(),
            c.name,
            s.mean(),
            s.rms(),
            s.max,
            out.data[i].len(),
            unit = c.unit
        );
    }
    Ok(())
}
