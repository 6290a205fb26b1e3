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
use crate::output::{StagedDir, check_target, write_columns, write_file};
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
    /// Also print the statistics of every channel (the terminal summary shows the bearing
    /// lives and the headline forces without it).
    #[arg(long, short)]
    pub verbose: bool,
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
    // The output place is checked, and staged, before anything is simulated.
    check_target("--out", &out_dir, None)?;
    let staged = StagedDir::new(&out_dir)?;
    let started = Instant::now();
    let mut sim = Simulation::from_case(&case, &inputs)?;
    let mut progress = Progress::new(args.quiet, case.run.duration_s);
    let output = sim.run(&mut |f| progress.update(f))?;
    progress.finish();
    write_results(&staged, &case, &output)?;
    let wall_total = started.elapsed().as_secs_f64();
    let dir = staged.commit()?;
    if !args.quiet {
        print_summary(&case, &output, &dir, wall_total, args.verbose);
    }
    Ok(())
}

/// Progress of a run on standard error: a bar on a terminal; elsewhere (a batch job, a log
/// file) a line `progress: 42% (t = 4.20 of 10 s simulated), 3 s elapsed, eta 4 s` at most
/// every [`PROGRESS_LINE_INTERVAL_S`].
enum Progress {
    Hidden,
    Bar(indicatif::ProgressBar, u64),
    Lines {
        duration_s: f64,
        started: Instant,
        last: Instant,
    },
}

/// Shortest time between two progress lines when standard error is not a terminal, s.
pub const PROGRESS_LINE_INTERVAL_S: f64 = 5.0;

impl Progress {
    fn new(quiet: bool, duration_s: f64) -> Self {
        use std::io::IsTerminal;
        if quiet {
            Progress::Hidden
        } else if std::io::stderr().is_terminal() {
            Progress::Bar(progress_bar(), 0)
        } else {
            let now = Instant::now();
            Progress::Lines {
                duration_s,
                started: now,
                last: now,
            }
        }
    }

    fn update(&mut self, f: f64) {
        match self {
            Progress::Hidden => {}
            Progress::Bar(bar, last) => {
                let pos = (f * 1000.0) as u64;
                if pos > *last {
                    bar.set_position(pos);
                    *last = pos;
                }
            }
            Progress::Lines {
                duration_s,
                started,
                last,
            } => {
                if last.elapsed().as_secs_f64() >= PROGRESS_LINE_INTERVAL_S && f > 0.0 {
                    *last = Instant::now();
                    let elapsed = started.elapsed().as_secs_f64();
                    eprintln!(
                        "progress: {:.0}% (t = {:.2} of {} s simulated), {:.0} s elapsed, eta {:.0} s",
                        100.0 * f,
                        f * *duration_s,
                        duration_s,
                        elapsed,
                        elapsed * (1.0 - f) / f
                    );
                }
            }
        }
    }

    fn finish(&self) {
        if let Progress::Bar(bar, _) = self {
            bar.finish_and_clear();
        }
    }
}

fn progress_bar() -> indicatif::ProgressBar {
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
    write_file(
        &dir.path("summary.json"),
        serde_json::to_string_pretty(&summary)?,
    )?;
    write_file(&dir.path("case.toml"), crate::cmd_init::commented(case))?;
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
    crate::report::write_run_report(
        &dir.path("report.html"),
        dir,
        case,
        &summary,
        &life_rows(out),
        &figures,
    )?;
    Ok(())
}

/// Duty cycle of every motor bearing from the recorded histories, as CSV that bearing tools
/// import (one file per bearing): bins of the radial load |F| = √(Fx² + Fz²) with the bin's
/// mean Fx and Fz and their load angle, the time share, the mean speed (r/min) and the
/// revolutions; a `#` header names the bearing, the case and the units.
fn write_duty_cycles(dir: &StagedDir, case: &Case, out: &RunOutput) -> Result<()> {
    const BINS: usize = 20;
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
        let (fx, fz) = (&out.data[ix], &out.data[iz]);
        let loads: Vec<f64> = fx.iter().zip(fz).map(|(x, z)| x.hypot(*z)).collect();
        let max = loads.iter().cloned().fold(0.0_f64, f64::max).max(1.0) * 1.0001;
        let mut duty = locodyn::life::miner::DutyCycle::uniform(max, BINS)?;
        let mut sums = vec![[0.0_f64; 3]; BINS];
        for (k, (p, w)) in loads.iter().zip(&out.data[ir]).enumerate() {
            duty.add(*p, w.abs() * 60.0 / (2.0 * std::f64::consts::PI), dt);
            let bin = ((p / max) * BINS as f64)
                .floor()
                .clamp(0.0, (BINS - 1) as f64) as usize;
            sums[bin][0] += fx[k];
            sums[bin][1] += fz[k];
            sums[bin][2] += 1.0;
        }
        let mut text = format!(
            "# locodyn {} duty cycle of motor bearing {} ({}), case `{}`, {} km/h, recorded from t = {} s to {} s every {} s\n\
             # units: load_min_n, load_max_n, load_n, fx_n, fz_n in N (bearing force on the rotor, x forward, z down); load_angle_deg = atan2(fz_n, fx_n) in deg; time_fraction of the recorded time, 1; speed_rpm of the rotor, r/min; revolutions in the bin, 1\n\
             load_min_n,load_max_n,load_n,fx_n,fz_n,load_angle_deg,time_fraction,speed_rpm,revolutions\n",
            locodyn::VERSION,
            b.id,
            b.designation,
            case.name,
            case.run.speed_kmh,
            case.run.settle_time_s,
            case.run.duration_s,
            dt
        );
        for (bin, s) in duty.bins().iter().zip(&sums) {
            let n = s[2].max(1.0);
            let (mx, mz) = (s[0] / n, s[1] / n);
            text.push_str(&format!(
                "{:.7e},{:.7e},{:.7e},{:.7e},{:.7e},{:.4},{:.7e},{:.7e},{:.7e}\n",
                bin.load_min_n,
                bin.load_max_n,
                bin.load_n,
                mx,
                mz,
                mz.atan2(mx).to_degrees(),
                bin.time_fraction,
                bin.mean_speed_rpm,
                bin.revolutions
            ));
        }
        write_file(&dir.path(&format!("duty_cycle_bearing_{}.csv", b.id)), text)?;
    }
    Ok(())
}

/// "2.3× faster than real time" or "1.4× slower than real time" for a real-time factor
/// (simulated seconds per wall second).
pub fn real_time_text(factor: f64) -> String {
    if !(factor.is_finite() && factor > 0.0) {
        "real-time factor not measured".into()
    } else if factor >= 1.0 {
        format!("{factor:.1}× faster than real time")
    } else {
        format!("{:.1}× slower than real time", 1.0 / factor)
    }
}

/// One row of the life table: bearing, method (labelled as what it is), life in km and h.
pub struct LifeRow {
    /// Bearing identifier and designation.
    pub bearing: String,
    /// Which life.
    pub method: &'static str,
    /// Life mileage, km.
    pub km: f64,
    /// Life in operating hours, h.
    pub hours: f64,
}

/// The three lives of every bearing: Lundberg–Palmgren L_10 (roller loads), ISO 281 basic
/// L_10 and ISO 281 modified L_nm (a_1·a_ISO·L_10), from the run's Miner sums.
pub fn life_rows(out: &RunOutput) -> Vec<LifeRow> {
    let mut rows = Vec::new();
    for b in &out.bearings {
        let name = format!("{} {}", b.id, b.designation);
        for (method, acc) in [
            (LIFE_LP, &b.damage.lundberg_palmgren),
            (LIFE_ISO_BASIC, &b.basic_iso281),
            (LIFE_ISO_MODIFIED, &b.damage.iso281),
        ] {
            rows.push(LifeRow {
                bearing: name.clone(),
                method,
                km: acc.life_km(),
                hours: acc.life_hours(),
            });
        }
    }
    rows
}

/// Label of the Lundberg–Palmgren life.
pub const LIFE_LP: &str = "L10 Lundberg–Palmgren (roller loads)";
/// Label of the ISO 281 basic rating life.
pub const LIFE_ISO_BASIC: &str = "L10 ISO 281 basic (C/P)^(10/3)";
/// Label of the ISO 281 modified rating life (summary.json key `iso281`).
pub const LIFE_ISO_MODIFIED: &str = "Lnm ISO 281 modified (a1·aISO·L10)";

fn print_summary(case: &Case, out: &RunOutput, dir: &Path, wall_total: f64, verbose: bool) {
    outln!(
        "locodyn {} — case `{}`: {} km/h, {} s ({:.1} m), {} steps; statistics and lives from t = {} s",
        locodyn::VERSION,
        case.name,
        case.run.speed_kmh,
        case.run.duration_s,
        out.distance_m,
        out.performance.steps,
        case.run.settle_time_s
    );
    if !out.bearings.is_empty() {
        outln!("Bearing fatigue lives (Miner sums over the run):");
        outln!(
            "  {:<20} {:<36} {:>12} {:>12}",
            "bearing",
            "life",
            "km",
            "h"
        );
        for r in life_rows(out) {
            outln!(
                "  {:<20} {:<36} {:>12.4e} {:>12.4e}",
                r.bearing,
                r.method,
                r.km,
                r.hours
            );
        }
    }
    outln!(
        "wheel rotation frequency fw = {:.3} Hz{}",
        out.wheel_rotation_hz,
        out.mesh_frequency_hz
            .map(|f| format!(", mesh frequency fm = {f:.1} Hz"))
            .unwrap_or_default()
    );
    // Headline forces: every wheel's rail force and every gear's mesh force.
    outln!(
        "{:<34} {:>12} {:>12} {:>12} {:>12}",
        "headline force, kN",
        "mean",
        "rms",
        "max",
        "min"
    );
    for (c, st) in out.channels.iter().zip(&out.stats) {
        let headline = c.quantity == Quantity::RailForce || c.quantity == Quantity::MeshForce;
        if headline {
            outln!(
                "{:<34} {:>12.2} {:>12.2} {:>12.2} {:>12.2}",
                c.name,
                st.mean() / 1e3,
                st.rms() / 1e3,
                st.max / 1e3,
                st.min / 1e3
            );
        }
    }
    if verbose {
        outln!(
            "{:<34} {:>12} {:>12} {:>12} {:>12}",
            "channel",
            "mean",
            "rms",
            "max",
            "min"
        );
        for (c, st) in out.channels.iter().zip(&out.stats) {
            outln!(
                "{:<34} {:>12.5e} {:>12.5e} {:>12.5e} {:>12.5e}",
                c.name,
                st.mean(),
                st.rms(),
                st.max,
                st.min
            );
        }
    } else {
        outln!(
            "({} channels in summary.json; --verbose prints them all)",
            out.channels.len()
        );
    }
    outln!(
        "time loop {:.2} s wall, {}; total {:.2} s; results in {}",
        out.performance.wall_s,
        real_time_text(out.performance.real_time_factor),
        wall_total,
        dir.display()
    );
}
