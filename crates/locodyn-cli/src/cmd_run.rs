//! `locodyn run`: one case, from a file or the built-in reference, to a results folder.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use locodyn::case::{Case, IrregularityKind};
use locodyn::channels::{ChannelDesc, Entity, Quantity};
use locodyn::signal::{SpectrumOptions, Window, amplitude_spectrum, decimate_min_max};
use locodyn::simulation::{ExternalInputs, RunOutput, Simulation};
use locodyn::summary::Summary;

use crate::exit::user_error;
use crate::output::{StagedDir, write_columns};
use crate::plot::{PlotSpec, Scale, Series, line_plot};

/// Arguments of `locodyn run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Case file (TOML). Without it, the built-in reference case runs.
    pub case: Option<PathBuf>,
    /// Output folder [default: out/<case name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a case key, e.g. `--set run.speed_kmh=60 --set defects.0.length_mm=40`.
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub set: Vec<String>,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Reads a case file (or the reference case) with overrides.
pub fn load_case(path: Option<&Path>, set: &[String]) -> Result<(Case, PathBuf)> {
    let (text, base) = match path {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| {
                user_error(format!("cannot read the case file {}: {e}", p.display()))
            })?;
            (text, p.parent().map(Path::to_path_buf).unwrap_or_default())
        }
        None => (String::new(), PathBuf::from(".")),
    };
    let case = Case::from_toml_str(&text, set)?;
    for note in case.deprecations() {
        eprintln!("warning: {note}");
    }
    Ok((case, base))
}

/// Reads a measured irregularity profile: CSV lines `position_m, elevation_m`; a header line and
/// lines starting with `#` are skipped.
pub fn read_profile(path: &Path) -> Result<Vec<(f64, f64)>> {
    let key = "irregularity.file";
    let text = std::fs::read_to_string(path).map_err(|e| {
        user_error(format!(
            "`{key}` = \"{}\": cannot read the file: {e}",
            path.display()
        ))
    })?;
    let mut points = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut parts = line.split([',', ';', '\t', ' ']).filter(|s| !s.is_empty());
        let (a, b) = (parts.next(), parts.next());
        match (
            a.and_then(|s| s.parse::<f64>().ok()),
            b.and_then(|s| s.parse::<f64>().ok()),
        ) {
            (Some(x), Some(z)) => points.push((x, z)),
            _ if points.is_empty() && i == 0 => continue, // header
            _ => {
                return Err(user_error(format!(
                    "`{key}` = \"{}\", line {}: expected two numbers (position m, elevation m), got `{line}`",
                    path.display(),
                    i + 1
                )));
            }
        }
    }
    if points.len() < 2 {
        return Err(user_error(format!(
            "`{key}` = \"{}\": {} points; allowed: at least 2 (position m, elevation m)",
            path.display(),
            points.len()
        )));
    }
    Ok(points)
}

/// Runs `locodyn run`.
pub fn run(args: RunArgs) -> Result<()> {
    let (case, base) = load_case(args.case.as_deref(), &args.set)?;
    let mut inputs = ExternalInputs::default();
    if case.irregularity.kind == IrregularityKind::Measured {
        inputs.measured_profile = Some(read_profile(&base.join(&case.irregularity.file))?);
    }
    let out_dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&case.name));
    let started = Instant::now();
    let mut sim = Simulation::from_case(&case, &inputs)?;
    let bar = progress_bar(args.quiet);
    let mut last = 0u64;
    let output = sim.run(&mut |f| {
        let pos = (f * 1000.0) as u64;
        if pos > last {
            bar.set_position(pos);
            last = pos;
        }
    })?;
    bar.finish_and_clear();
    let staged = StagedDir::new(&out_dir)?;
    write_results(&staged, &case, &output)?;
    let wall_total = started.elapsed().as_secs_f64();
    let dir = staged.commit()?;
    if !args.quiet {
        print_summary(&case, &output, &dir, wall_total);
    }
    Ok(())
}

fn progress_bar(quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} simulating [{bar:40}] {percent}% eta {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    // Only runs that last more than about a second show the bar.
    bar.set_draw_target(indicatif::ProgressDrawTarget::stderr_with_hz(4));
    bar.enable_steady_tick(std::time::Duration::from_millis(1000));
    bar
}

/// The summary.json document (schema in docs/architecture.md): the library's typed summary.
pub fn summary(case: &Case, out: &RunOutput) -> Summary {
    Summary::new(case, out)
}

/// Channels that get figures (the paper's Figures 5–9 set; every channel is in the CSV files):
/// everything of wheel, wheelset, gear, motor, rotor and the bearings of motor 1 but the
/// excitation, bogie 1, the car body's acceleration, the single-wheel sprung mass, and the
/// motor torque.
fn plotted(c: &ChannelDesc) -> bool {
    (c.entity.number() == Some(1) && c.quantity != Quantity::Excitation)
        || c.is(Entity::CarBody, Quantity::Acceleration)
        || c.entity == Entity::SprungMass
        || c.entity == Entity::Drive
}

/// Writes the files of a run (summary, resolved case, time histories, spectra, plots, report).
pub fn write_results(dir: &StagedDir, case: &Case, out: &RunOutput) -> Result<()> {
    let summary = summary(case, out);
    std::fs::write(
        dir.path("summary.json"),
        serde_json::to_string_pretty(&summary)?,
    )?;
    std::fs::write(dir.path("case.toml"), crate::cmd_init::commented(case))?;
    // Time histories.
    let mut header = vec!["time_s".to_string()];
    header.extend(out.channels.iter().map(|c| c.name.clone()));
    let mut cols: Vec<&[f64]> = vec![&out.time_s];
    cols.extend(out.data.iter().map(|d| d.as_slice()));
    write_columns(&dir.path("timeseries.csv"), &header, &cols).context("writing timeseries.csv")?;
    // Spectra (mean removed, Hann window).
    let fs = 1.0 / case.run.output_interval_s;
    let opts = SpectrumOptions {
        window: Window::Hann,
        remove_mean: true,
    };
    let mut spectra = Vec::with_capacity(out.data.len());
    for d in &out.data {
        spectra.push(amplitude_spectrum(d, fs, opts)?);
    }
    let freq = spectra
        .first()
        .map(|s| s.frequency.clone())
        .unwrap_or_default();
    let mut header = vec!["frequency_hz".to_string()];
    header.extend(out.channels.iter().map(|c| format!("{}_amplitude", c.name)));
    let mut cols: Vec<&[f64]> = vec![&freq];
    cols.extend(spectra.iter().map(|s| s.amplitude.as_slice()));
    write_columns(&dir.path("spectra.csv"), &header, &cols).context("writing spectra.csv")?;
    write_duty_cycles(dir, case, out)?;
    // Plots: a time history and a spectrum per channel.
    std::fs::create_dir_all(dir.path("plots"))?;
    let fw = out.wheel_rotation_hz;
    let mut markers = vec![(fw, "fw"), (2.0 * fw, "2fw"), (3.0 * fw, "3fw")];
    if let Some(fm) = out.mesh_frequency_hz {
        markers.push((fm, "fm"));
    }
    let mut figures = Vec::new();
    for (i, ch) in out.channels.iter().enumerate() {
        if !plotted(ch) {
            continue;
        }
        let name = &ch.name;
        let (what, unit) = (ch.label(), ch.unit.symbol());
        let (t, y) = decimate_min_max(&out.time_s, &out.data[i], 4000)?;
        let stem = dir.path(&format!("plots/{name}_time"));
        line_plot(
            &stem,
            &PlotSpec {
                title: &format!("{what} — {}", case.name),
                x_label: "time, s",
                y_label: &format!("{what}, {unit}"),
                x_scale: Scale::Linear,
                y_scale: Scale::Linear,
                markers: &[],
            },
            &[Series {
                label: name,
                x: &t,
                y: &y,
            }],
        )?;
        let fmax = (fs / 2.0).min(2000.0);
        let n = spectra[i]
            .frequency
            .iter()
            .take_while(|f| **f <= fmax)
            .count();
        let stem_s = dir.path(&format!("plots/{name}_spectrum"));
        line_plot(
            &stem_s,
            &PlotSpec {
                title: &format!("{what} — amplitude spectrum"),
                x_label: "frequency, Hz",
                y_label: &format!("amplitude, {unit}"),
                x_scale: Scale::Linear,
                y_scale: Scale::Linear,
                markers: &markers,
            },
            &[Series {
                label: name,
                x: &spectra[i].frequency[..n],
                y: &spectra[i].amplitude[..n],
            }],
        )?;
        figures.push((
            name.clone(),
            format!("plots/{name}_time.svg"),
            format!("plots/{name}_spectrum.svg"),
        ));
    }
    crate::report::write_run_report(&dir.path("report.html"), dir, case, &summary, &figures)?;
    Ok(())
}

/// Duty cycle of every motor bearing (radial load bins × time fraction × mean speed) from the
/// recorded histories, as CSV that bearing tools import (one file per bearing).
fn write_duty_cycles(dir: &StagedDir, case: &Case, out: &RunOutput) -> Result<()> {
    let dt = case.run.output_interval_s;
    for b in &out.bearings {
        let bearing = locodyn::summary::bearing_entity(&b.id);
        let motor = bearing.and_then(|e| e.number());
        let (Some(e), Some(m)) = (bearing, motor) else {
            continue;
        };
        let (Some(ix), Some(iz), Some(ir)) = (
            out.find(e, Quantity::BearingForceX),
            out.find(e, Quantity::BearingForceZ),
            out.find(Entity::Rotor(m), Quantity::AngularSpeed),
        ) else {
            continue;
        };
        let loads: Vec<f64> = out.data[ix]
            .iter()
            .zip(&out.data[iz])
            .map(|(x, z)| x.hypot(*z))
            .collect();
        let max = loads.iter().cloned().fold(0.0_f64, f64::max).max(1.0);
        let mut duty = locodyn::life::miner::DutyCycle::uniform(max * 1.0001, 20)?;
        for (p, w) in loads.iter().zip(&out.data[ir]) {
            duty.add(*p, w.abs() * 60.0 / (2.0 * std::f64::consts::PI), dt);
        }
        let mut text =
            String::from("load_min_n,load_max_n,load_n,time_fraction,mean_speed_rpm,revolutions\n");
        for bin in duty.bins() {
            text.push_str(&format!(
                "{:.1},{:.1},{:.1},{:.6e},{:.2},{:.6e}\n",
                bin.load_min_n,
                bin.load_max_n,
                bin.load_n,
                bin.time_fraction,
                bin.mean_speed_rpm,
                bin.revolutions
            ));
        }
        std::fs::write(dir.path(&format!("duty_cycle_bearing_{}.csv", b.id)), text)?;
    }
    Ok(())
}

fn print_summary(case: &Case, out: &RunOutput, dir: &Path, wall_total: f64) {
    println!(
        "locodyn {} — case `{}`: {} km/h, {} s ({:.1} m), {} steps",
        locodyn::VERSION,
        case.name,
        case.run.speed_kmh,
        case.run.duration_s,
        out.distance_m,
        out.performance.steps
    );
    println!(
        "wheel rotation frequency fw = {:.3} Hz",
        out.wheel_rotation_hz
    );
    println!(
        "{:<34} {:>12} {:>12} {:>12} {:>12}",
        "channel", "mean", "rms", "max", "min"
    );
    for (c, s) in out.channels.iter().zip(&out.stats) {
        let n = &c.name;
        println!(
            "{:<34} {:>12.5e} {:>12.5e} {:>12.5e} {:>12.5e}",
            n,
            s.mean(),
            s.rms(),
            s.max,
            s.min
        );
    }
    for b in &out.bearings {
        println!(
            "bearing {:<6} {:<12} life L-P {:>10.4e} km, ISO 281 {:>10.4e} km (mean damage ratio {:.3e} / {:.3e})",
            b.id,
            b.designation,
            b.damage.lundberg_palmgren.life_km(),
            b.damage.iso281.life_km(),
            b.damage.lundberg_palmgren.mean_damage_ratio(),
            b.damage.iso281.mean_damage_ratio()
        );
    }
    println!(
        "time loop {:.2} s wall, {:.1}× faster than real time; total {:.2} s; results in {}",
        out.performance.wall_s,
        out.performance.real_time_factor,
        wall_total,
        dir.display()
    );
}
