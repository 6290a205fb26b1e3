//! `locodyn study` and `locodyn merge`: parameter studies over case keys, in parallel,
//! resumable, in shards; see `docs/studies.md`.

use std::path::PathBuf;

use anyhow::Result;

use crate::exit::user_error;
use locodyn::study::{Row, Shard, Status, fmt_num};

use crate::study::{self, RunOptions};

/// Arguments of `locodyn study`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// A built-in study (`paper`, `flat-length`, `speed`) or a study file (TOML).
    pub study: String,
    /// Output folder [default: out/<study name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Cases run in parallel, one thread each [default: the number of cores].
    #[arg(long, short)]
    pub jobs: Option<usize>,
    /// Run only shard K of N (the cases with index ≡ K−1 mod N), e.g. `--shard 2/4`. Without
    /// it, a Slurm array task takes its shard from SLURM_ARRAY_TASK_ID and _COUNT.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Keep the finished cases of an earlier run into the same folder; run the rest.
    #[arg(long)]
    pub resume: bool,
    /// Override a case key on every case, e.g. `--set run.duration_s=5` (not a swept key).
    #[arg(long = "set", value_name = "KEY.PATH=VALUE")]
    pub set: Vec<String>,
    /// Track irregularity samples per grid point (sets `irregularity.seed` from the study
    /// seed); replaces the study's `seeds`.
    #[arg(long)]
    pub seeds: Option<u32>,
    /// Write the full `locodyn run` output (time histories, spectra, plots, report) in every
    /// case folder, not only summary.json, case.toml and log.txt.
    #[arg(long)]
    pub full: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Arguments of `locodyn merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Output folders of the shards of one study.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Folder of the merged study [default: the first DIR].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

fn kn(v: Option<f64>) -> String {
    v.map(|x| format!("{:.2}", x / 1e3))
        .unwrap_or_else(|| "-".into())
}

fn km(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.4e}")).unwrap_or_else(|| "-".into())
}

fn print_table(rows: &[Row]) {
    outln!(
        "{:<22} {:>7} {:>9} {:>10} {:>10} {:>12} {:>12} {:>12}",
        "case",
        "status",
        "flat mm",
        "speed km/h",
        "F rms kN",
        "mesh rms kN",
        "L-P life km",
        "ISO life km"
    );
    for r in rows {
        let m = &r.metrics;
        outln!(
            "{:<22} {:>7} {:>9} {:>10} {:>10} {:>12} {:>12} {:>12}",
            r.info.name,
            match r.status {
                Status::Ok => "ok",
                Status::Failed => "failed",
                Status::Missing => "missing",
            },
            fmt_num(r.info.flat_length_mm),
            fmt_num(r.info.speed_kmh),
            kn(m.wheel_force_rms_n),
            kn(m.mesh_force_rms_n),
            km(m.lp.life_km),
            km(m.iso.life_km)
        );
    }
}

/// Runs `locodyn study`.
pub fn run(args: StudyArgs) -> Result<()> {
    let spec = study::load_study(&args.study)?;
    if args.seeds == Some(0) {
        return Err(user_error(
            "--seeds 0: allowed: 1 or more samples per grid point",
        ));
    }
    let mut plan = locodyn::study::expand(&spec, &args.set, args.seeds)?;
    // Deprecated keys of the base case (every case shares them).
    if let Some(case) = plan.cases.first() {
        for note in case.deprecations() {
            eprintln!("warning: study `{}`: {note}", spec.name);
        }
    }
    plan.full_output |= args.full;
    if plan.manifest.seeds.is_some_and(|n| n > 1)
        && !plan.manifest.cases.iter().any(|c| c.irregularity)
        && !args.quiet
    {
        eprintln!(
            "note: the cases have no track irregularity (irregularity.kind = \"none\"), so their seed samples are the same computation; set irregularity.kind=spectrum for a spread"
        );
    }
    let shard = match &args.shard {
        Some(s) => Some(Shard::parse(s)?),
        None => Shard::from_env(|k| std::env::var(k).ok())?,
    };
    let jobs = match args.jobs {
        Some(0) => return Err(user_error("--jobs 0: allowed: 1 or more parallel cases")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&plan.manifest.study));
    // Nothing is written before the output place and every case are checked.
    crate::output::check_target("--out", &out, Some("manifest.json"))?;
    study::check_cases(&plan)?;
    let outcome = study::run_study(
        &plan,
        &RunOptions {
            out: out.clone(),
            jobs,
            shard,
            resume: args.resume,
            quiet: args.quiet,
        },
    )?;
    if !args.quiet {
        outln!(
            "locodyn {} study `{}`: {} cases{}; ran {}, kept {}, failed {} in {:.1} s with {jobs} jobs",
            locodyn::VERSION,
            plan.manifest.study,
            plan.manifest.cases.len(),
            shard
                .map(|s| format!(" (shard {}/{})", s.k, s.n))
                .unwrap_or_default(),
            outcome.ran,
            outcome.kept,
            outcome.failed.len(),
            outcome.wall_s
        );
        print_table(&outcome.rows);
        outln!("results in {} (study.csv, report.html)", out.display());
    }
    if let Some((_, first)) = outcome.failed.into_iter().next() {
        let failed: Vec<&str> = outcome
            .rows
            .iter()
            .filter(|r| r.status == Status::Failed)
            .map(|r| r.info.name.as_str())
            .collect();
        return Err(first.context(format!(
            "{} case(s) failed: {}; their folders hold error.txt and log.txt, and --resume runs them again",
            failed.len(),
            failed.join(", ")
        )));
    }
    Ok(())
}

/// Runs `locodyn merge`.
pub fn run_merge(args: MergeArgs) -> Result<()> {
    let out = args.out.clone().unwrap_or_else(|| args.dirs[0].clone());
    crate::output::check_target("--out", &out, Some("manifest.json"))?;
    let rows = study::merge(&args.dirs, &out)?;
    let missing = rows.iter().filter(|r| r.status != Status::Ok).count();
    if !args.quiet {
        print_table(&rows);
        outln!(
            "merged {} directories: {} of {} cases finished; results in {}",
            args.dirs.len(),
            rows.len() - missing,
            rows.len(),
            out.display()
        );
    }
    if missing > 0 {
        let names: Vec<&str> = rows
            .iter()
            .filter(|r| r.status != Status::Ok)
            .map(|r| r.info.name.as_str())
            .collect();
        eprintln!(
            "warning: {missing} case(s) not finished in any folder: {}",
            names.join(", ")
        );
    }
    Ok(())
}
