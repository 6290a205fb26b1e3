//! The study engine behind `locodyn study` and `locodyn merge`: study files and presets, grid
//! expansion into a manifest of cases, parallel scheduling with resume and shards, and the study
//! outputs (tables, plots, HTML report).
//!
//! The pieces and the order they run in:
//! 1. [`parse_study`] reads a study file (or a built-in preset) into a [`StudySpec`]; every
//!    error names the study key.
//! 2. [`expand`] turns it into a [`Plan`]: one validated [`Case`] per grid point and seed, in a
//!    fixed order, and a [`Manifest`] (`manifest.json`) that records every case, its overrides,
//!    its seed and a hash of its resolved case. The manifest does not depend on the shard, the
//!    thread count or the machine.
//! 3. [`run_study`] runs the selected cases on a rayon pool (one case per task, one thread per
//!    case), each into its own folder that appears whole or not at all.
//! 4. [`collect`] reads the case folders back (from one or several output folders) in case-index
//!    order, and [`write_outputs`] writes the tables, plots and report. Both the study run and
//!    `merge` go through these two functions, so their tables are the same bytes.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{Context, Result};
use locodyn::case::{Case, DefectKind, IrregularityKind, param_doc};
use locodyn::simulation::{ExternalInputs, RunOutput, Simulation};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{Value as Json, json};

use crate::exit::user_error;
use crate::output::{StagedDir, write_atomic};
use crate::plot::{PlotSpec, Scale, Series, line_plot};

/// Built-in studies: name and study-file text. The same files are shipped in `cases/`.
pub const PRESETS: &[(&str, &str)] = &[
    ("paper", include_str!("../../../cases/study-paper.toml")),
    (
        "flat-length",
        include_str!("../../../cases/study-flat-length.toml"),
    ),
    ("speed", include_str!("../../../cases/study-speed.toml")),
];

/// Version of the `manifest.json` layout.
const MANIFEST_FORMAT: u32 = 1;

/// Largest number of cases a study may expand into.
const MAX_CASES: usize = 100_000;

// ---------------------------------------------------------------------------------------------
// Study files
// ---------------------------------------------------------------------------------------------

/// How the irregularity seeds of a study with `seeds = N` are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeedMode {
    /// Realisation r of every grid point uses the same seed, derived from the study seed and r:
    /// differences between grid points are then due to the swept keys, not to the track sample
    /// (common random numbers).
    Paired,
    /// Every case gets its own seed, derived from the study seed and the case index.
    PerCase,
}

impl SeedMode {
    fn as_str(self) -> &'static str {
        match self {
            SeedMode::Paired => "paired",
            SeedMode::PerCase => "per-case",
        }
    }
}

/// One sweep of a study: a grid over case keys (cartesian product of the value lists).
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Name of the sweep (plots are named after it).
    pub label: String,
    /// Key on the x axis of the sweep's plots; `None`: the first grid key.
    pub x: Option<String>,
    /// Key paths (as in `--set`) and their values, sorted by key path.
    pub grid: Vec<(String, Vec<toml::Value>)>,
}

/// A parsed study file.
#[derive(Debug, Clone)]
pub struct StudySpec {
    /// Study name (the default output folder is `out/<name>`).
    pub name: String,
    /// Free text shown in the report.
    pub description: String,
    /// Text of the base case (TOML; empty: the built-in reference case).
    pub base_text: String,
    /// Folder that relative paths of the base case (measured profiles) are relative to.
    pub base_dir: PathBuf,
    /// Overrides applied to every case, before the grid values.
    pub set: Vec<String>,
    /// The sweeps; their cases are joined, duplicates run once.
    pub sweeps: Vec<Sweep>,
    /// Study seed, from which irregularity seeds are derived.
    pub seed: u64,
    /// Irregularity realisations per grid point; `None`: the case's own `irregularity.seed`.
    pub seeds: Option<u32>,
    /// How the irregularity seeds are derived.
    pub seed_mode: SeedMode,
    /// Wheel whose wheel–rail force, gear and motor bearing the tables report; `None`: the wheel
    /// of each case's first flat (or of the base case's first defect).
    pub wheel: Option<usize>,
    /// Write every case folder with the full `locodyn run` output.
    pub full_output: bool,
}

const TOP_KEYS: &[&str] = &[
    "name",
    "description",
    "base",
    "set",
    "grid",
    "sweep",
    "seed",
    "seeds",
    "seed_mode",
    "wheel",
    "full_output",
];

fn type_name(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a number",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "a list",
        toml::Value::Table(_) => "a table",
    }
}

fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
        && !s.starts_with('.')
}

/// Normalises a key path for the parameter table: `defects.0.length_mm` → `defects[].length_mm`.
fn doc_key(key: &str) -> String {
    let mut out = String::new();
    for part in key.split('.') {
        if part.parse::<usize>().is_ok() {
            out.push_str("[]");
        } else {
            if !out.is_empty() {
                out.push('.');
            }
            out.push_str(part);
        }
    }
    out
}

/// Whether `key` addresses a case key (a documented parameter, or a table/list that holds some).
fn is_case_key(key: &str) -> bool {
    let k = doc_key(key);
    param_doc(&k).is_some() || locodyn::case::is_case_key(&k)
}

/// Parses a study file. `origin` names the file in messages; `dir` is the folder that `base`
/// is relative to.
pub fn parse_study(text: &str, origin: &str, dir: &Path) -> Result<StudySpec> {
    let bad = |key: &str, msg: String| user_error(format!("study file {origin}: `{key}`: {msg}"));
    let table: toml::Table =
        toml::from_str(text).map_err(|e| user_error(format!("study file {origin}: {e}")))?;
    for k in table.keys() {
        if !TOP_KEYS.contains(&k.as_str()) {
            return Err(bad(
                k,
                format!("unknown key; allowed: {}", TOP_KEYS.join(", ")),
            ));
        }
    }
    let string = |key: &str| -> Result<Option<String>> {
        match table.get(key) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.clone())),
            Some(v) => Err(bad(
                key,
                format!("expected a string, found {}", type_name(v)),
            )),
        }
    };
    let integer = |key: &str, lo: i64, hi: i64, what: &str| -> Result<Option<i64>> {
        match table.get(key) {
            None => Ok(None),
            Some(toml::Value::Integer(i)) if (lo..=hi).contains(i) => Ok(Some(*i)),
            Some(v) => Err(bad(
                key,
                format!("{v} is not allowed; allowed: an integer from {lo} to {hi} ({what})"),
            )),
        }
    };
    let stem = Path::new(origin)
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| "study".into());
    let name = string("name")?.unwrap_or(stem);
    if !valid_name(&name) {
        return Err(bad(
            "name",
            format!("\"{name}\" is not allowed; allowed: letters, digits, '-', '_' and '.'"),
        ));
    }
    let description = string("description")?.unwrap_or_default();
    let (base_text, base_dir) = match table.get("base") {
        None => (String::new(), dir.to_path_buf()),
        Some(toml::Value::String(p)) => {
            let path = dir.join(p);
            let text = std::fs::read_to_string(&path).map_err(|e| {
                bad(
                    "base",
                    format!("cannot read the case file {}: {e}", path.display()),
                )
            })?;
            let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
            (text, base_dir)
        }
        Some(toml::Value::Table(t)) => (
            toml::to_string(t).map_err(|e| bad("base", e.to_string()))?,
            dir.to_path_buf(),
        ),
        Some(v) => {
            return Err(bad(
                "base",
                format!(
                    "expected the path of a case file or an inline case table, found {}",
                    type_name(v)
                ),
            ));
        }
    };
    let set = match table.get("set") {
        None => Vec::new(),
        Some(toml::Value::Array(items)) => {
            let mut out = Vec::new();
            for (i, it) in items.iter().enumerate() {
                match it {
                    toml::Value::String(s) if s.contains('=') => out.push(s.clone()),
                    other => {
                        return Err(bad(
                            &format!("set[{i}]"),
                            format!("{other} is not allowed; allowed: \"key.path=value\""),
                        ));
                    }
                }
            }
            out
        }
        Some(v) => {
            return Err(bad(
                "set",
                format!(
                    "expected a list of \"key.path=value\" strings, found {}",
                    type_name(v)
                ),
            ));
        }
    };
    let mut sweeps = Vec::new();
    match (table.get("grid"), table.get("sweep")) {
        (Some(_), Some(_)) => {
            return Err(bad(
                "grid",
                "give either one [grid] or several [[sweep]] tables, not both".into(),
            ));
        }
        (Some(toml::Value::Table(g)), None) => {
            sweeps.push(parse_sweep_grid(g, "grid", &name, None, &bad)?);
        }
        (Some(v), None) => {
            return Err(bad(
                "grid",
                format!(
                    "expected a table of key paths and values, found {}",
                    type_name(v)
                ),
            ));
        }
        (None, Some(toml::Value::Array(items))) => {
            for (i, it) in items.iter().enumerate() {
                let here = format!("sweep[{i}]");
                let toml::Value::Table(t) = it else {
                    return Err(bad(&here, "expected a table".into()));
                };
                for k in t.keys() {
                    if !["label", "x", "grid"].contains(&k.as_str()) {
                        return Err(bad(
                            &format!("{here}.{k}"),
                            "unknown key; allowed: label, x, grid".into(),
                        ));
                    }
                }
                let label = match t.get("label") {
                    None => format!("sweep-{}", i + 1),
                    Some(toml::Value::String(s)) if valid_name(s) => s.clone(),
                    Some(v) => {
                        return Err(bad(
                            &format!("{here}.label"),
                            format!(
                                "{v} is not allowed; allowed: a name of letters, digits, '-', '_' and '.'"
                            ),
                        ));
                    }
                };
                let x = match t.get("x") {
                    None => None,
                    Some(toml::Value::String(s)) => Some(s.clone()),
                    Some(v) => {
                        return Err(bad(
                            &format!("{here}.x"),
                            format!("expected a key path string, found {}", type_name(v)),
                        ));
                    }
                };
                let grid = match t.get("grid") {
                    Some(toml::Value::Table(g)) => g,
                    Some(v) => {
                        return Err(bad(
                            &format!("{here}.grid"),
                            format!("expected a table, found {}", type_name(v)),
                        ));
                    }
                    None => return Err(bad(&format!("{here}.grid"), "missing".into())),
                };
                sweeps.push(parse_sweep_grid(
                    grid,
                    &format!("{here}.grid"),
                    &label,
                    x,
                    &bad,
                )?);
            }
            let mut labels = BTreeSet::new();
            for s in &sweeps {
                if !labels.insert(s.label.clone()) {
                    return Err(bad(
                        "sweep",
                        format!("the label \"{}\" is used twice", s.label),
                    ));
                }
            }
        }
        (None, Some(v)) => {
            return Err(bad(
                "sweep",
                format!("expected [[sweep]] tables, found {}", type_name(v)),
            ));
        }
        (None, None) => sweeps.push(Sweep {
            label: name.clone(),
            x: None,
            grid: Vec::new(),
        }),
    }
    let seed = integer("seed", 0, i64::MAX, "study seed")?.unwrap_or(1) as u64;
    let seeds = integer(
        "seeds",
        1,
        10_000,
        "irregularity realisations per grid point",
    )?
    .map(|n| n as u32);
    let seed_mode = match string("seed_mode")?.as_deref() {
        None | Some("paired") => SeedMode::Paired,
        Some("per-case") => SeedMode::PerCase,
        Some(other) => {
            return Err(bad(
                "seed_mode",
                format!("\"{other}\" is not allowed; allowed: \"paired\" or \"per-case\""),
            ));
        }
    };
    if seeds.is_some() {
        for s in &sweeps {
            if s.grid.iter().any(|(k, _)| k == "irregularity.seed") {
                return Err(bad(
                    "seeds",
                    format!(
                        "sweep \"{}\" also sweeps irregularity.seed; give one or the other",
                        s.label
                    ),
                ));
            }
        }
    }
    let wheel = integer("wheel", 1, 64, "wheel number, from 1")?.map(|w| w as usize);
    let full_output = match table.get("full_output") {
        None => false,
        Some(toml::Value::Boolean(b)) => *b,
        Some(v) => {
            return Err(bad(
                "full_output",
                format!("expected true or false, found {}", type_name(v)),
            ));
        }
    };
    Ok(StudySpec {
        name,
        description,
        base_text,
        base_dir,
        set,
        sweeps,
        seed,
        seeds,
        seed_mode,
        wheel,
        full_output,
    })
}

fn parse_sweep_grid(
    grid: &toml::Table,
    here: &str,
    label: &str,
    x: Option<String>,
    bad: &dyn Fn(&str, String) -> anyhow::Error,
) -> Result<Sweep> {
    let mut flat = Vec::new();
    flatten_grid(grid, "", here, &mut flat, bad)?;
    let mut seen = BTreeSet::new();
    for (k, _) in &flat {
        if !seen.insert(k.clone()) {
            return Err(bad(
                &format!("{here}.{k}"),
                "the key is given twice (quoted and dotted?)".into(),
            ));
        }
    }
    flat.sort_by(|a, b| a.0.cmp(&b.0));
    if let Some(xk) = &x
        && !flat.iter().any(|(k, _)| k == xk)
    {
        return Err(bad(
            &format!("{}.x", here.trim_end_matches(".grid")),
            format!(
                "\"{xk}\" is not a key of this grid; allowed: {}",
                flat.iter()
                    .map(|(k, _)| k.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    Ok(Sweep {
        label: label.to_string(),
        x,
        grid: flat,
    })
}

fn is_range(t: &toml::Table) -> bool {
    t.contains_key("start")
        && t.keys()
            .all(|k| ["start", "stop", "step"].contains(&k.as_str()))
}

fn flatten_grid(
    t: &toml::Table,
    prefix: &str,
    here: &str,
    out: &mut Vec<(String, Vec<toml::Value>)>,
    bad: &dyn Fn(&str, String) -> anyhow::Error,
) -> Result<()> {
    for (k, v) in t {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        let at = format!("{here}.{path}");
        let values = match v {
            toml::Value::Table(r) if is_range(r) => expand_range(r, &at, bad)?,
            toml::Value::Table(inner) => {
                flatten_grid(inner, &path, here, out, bad)?;
                continue;
            }
            toml::Value::Array(items) if !items.is_empty() => items.clone(),
            toml::Value::Array(_) => return Err(bad(&at, "the list of values is empty".into())),
            other => {
                return Err(bad(
                    &at,
                    format!(
                        "{other} is not allowed; allowed: a list of values or a range {{ start, stop, step }} (fixed values go in `set`)"
                    ),
                ));
            }
        };
        if path == "name" {
            return Err(bad(
                &at,
                "the study names its cases (<study>_<index>); allowed: any other case key".into(),
            ));
        }
        if path.split('.').any(|p| p.is_empty()) || !is_case_key(&path) {
            return Err(bad(
                &at,
                format!("`{path}` is not a case key (see `locodyn init` for every key)"),
            ));
        }
        out.push((path, values));
    }
    Ok(())
}

fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(f) => Some(*f),
        _ => None,
    }
}

/// Rounds to 12 significant digits, so that `0.1 + 2·0.1` reads 0.3 in tables and case files.
fn tidy(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    format!("{v:.11e}").parse().unwrap_or(v)
}

fn expand_range(
    r: &toml::Table,
    at: &str,
    bad: &dyn Fn(&str, String) -> anyhow::Error,
) -> Result<Vec<toml::Value>> {
    let get = |k: &str| -> Result<f64> {
        let v = r
            .get(k)
            .ok_or_else(|| bad(at, format!("the range needs `{k}`")))?;
        number(v).filter(|x| x.is_finite()).ok_or_else(|| {
            bad(
                &format!("{at}.{k}"),
                format!("{v} is not allowed; allowed: a finite number"),
            )
        })
    };
    let (start, stop, step) = (get("start")?, get("stop")?, get("step")?);
    if step == 0.0 {
        return Err(bad(
            &format!("{at}.step"),
            "0 is not allowed; allowed: a step ≠ 0 (in the key's unit)".into(),
        ));
    }
    let span = (stop - start) / step;
    if span < -1e-9 {
        return Err(bad(
            &format!("{at}.stop"),
            format!(
                "{stop} cannot be reached from start = {start} with step = {step}; allowed: stop on the side of start that step points to"
            ),
        ));
    }
    let n = (span + 1e-9).floor() as usize + 1;
    if n > MAX_CASES {
        return Err(bad(at, format!("{n} values; allowed: at most {MAX_CASES}")));
    }
    let integers = ["start", "stop", "step"]
        .iter()
        .all(|k| matches!(r.get(*k), Some(toml::Value::Integer(_))));
    Ok((0..n)
        .map(|i| {
            let v = start + i as f64 * step;
            if integers {
                toml::Value::Integer(v.round() as i64)
            } else {
                toml::Value::Float(tidy(v))
            }
        })
        .collect())
}

/// Loads a study: a preset name or a study file path.
pub fn load_study(what: &str) -> Result<StudySpec> {
    let path = Path::new(what);
    let looks_like_file = path.extension().is_some() || path.components().count() > 1;
    if !looks_like_file && let Some((name, text)) = PRESETS.iter().find(|(n, _)| *n == what) {
        return parse_study(text, &format!("(preset {name})"), Path::new("."));
    }
    if path.is_file() {
        let text = std::fs::read_to_string(path)
            .map_err(|e| user_error(format!("cannot read the study file {what}: {e}")))?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        return parse_study(&text, what, &dir);
    }
    Err(user_error(format!(
        "`{what}` is neither a study file nor a built-in study; allowed: {} or the path of a study file (TOML)",
        PRESETS
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", ")
    )))
}

// ---------------------------------------------------------------------------------------------
// Expansion
// ---------------------------------------------------------------------------------------------

/// Everything needed to run or read back one study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Layout version of this file.
    pub format: u32,
    /// locodyn version that expanded the study.
    pub locodyn_version: String,
    /// Study name.
    pub study: String,
    /// Free text.
    pub description: String,
    /// Study seed.
    pub seed: u64,
    /// Irregularity realisations per grid point (`None`: the case's own seed).
    pub seeds: Option<u32>,
    /// `paired` or `per-case`.
    pub seed_mode: String,
    /// Every swept key path, in the order of the table columns.
    pub keys: Vec<String>,
    /// The sweeps and the cases each holds.
    pub sweeps: Vec<SweepInfo>,
    /// Overrides applied to every case (study file `set`, then `--set`).
    pub set: Vec<String>,
    /// The base case, resolved (TOML).
    pub base_case: String,
    /// Every case, by index.
    pub cases: Vec<CaseInfo>,
}

/// One sweep in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepInfo {
    /// Sweep name.
    pub label: String,
    /// Key on the plots' x axis (`None`: no plot).
    pub x: Option<String>,
    /// The sweep's grid keys.
    pub keys: Vec<String>,
    /// The grid values of each key, as TOML text.
    pub values: Vec<Vec<String>>,
    /// Indices of the sweep's cases.
    pub cases: Vec<usize>,
}

/// One case in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseInfo {
    /// Case index, from 0.
    pub index: usize,
    /// Case name, also its folder name under `cases/`.
    pub name: String,
    /// Grid point (the case without its irregularity seed), from 0.
    pub point: usize,
    /// Overrides applied to the base case, in order.
    pub overrides: Vec<String>,
    /// Value of every swept key in this case.
    pub values: BTreeMap<String, Json>,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Length of the first flat on the reported wheel, mm (0: no flat).
    pub flat_length_mm: f64,
    /// Irregularity seed.
    pub irregularity_seed: u64,
    /// Whether the case has a track irregularity (otherwise the seed has no effect).
    pub irregularity: bool,
    /// Reported wheel (wheel–rail force, gear and motor bearing of its wheelset), from 1.
    pub wheel: usize,
    /// FNV-1a hash of the resolved case (TOML), hex.
    pub case_hash: String,
}

/// An expanded study.
pub struct Plan {
    /// The manifest.
    pub manifest: Manifest,
    /// The resolved cases, by index.
    pub cases: Vec<Case>,
    /// Folder that relative paths in the cases are relative to.
    pub base_dir: PathBuf,
    /// Write the full `locodyn run` output in every case folder.
    pub full_output: bool,
}

fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325_u64;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Hash of a resolved case, as recorded in the manifest.
pub fn case_hash(case: &Case) -> String {
    format!("{:016x}", fnv1a(case.to_toml_string().as_bytes()))
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Irregularity seed number `i` of a study with seed `study_seed` (SplitMix64 of the pair),
/// kept below 2⁶³ so that it fits a TOML integer.
pub fn derive_seed(study_seed: u64, i: u64) -> u64 {
    splitmix64(splitmix64(study_seed) ^ i) & (i64::MAX as u64)
}

/// If `o` is `defects.N.length_mm=0`, returns N.
fn zero_flat(o: &str) -> Option<(usize, bool)> {
    let (k, v) = o.split_once('=')?;
    let rest = k.trim().strip_prefix("defects.")?;
    let (n, key) = rest.split_once('.')?;
    if key != "length_mm" {
        return None;
    }
    let n: usize = n.parse().ok()?;
    let zero = v.trim().parse::<f64>().map(|x| x == 0.0).unwrap_or(false);
    Some((n, zero))
}

/// Builds a case from the base text and overrides. In a study a flat length of 0 mm means no
/// flat: `defects.N.length_mm=0` removes flat N (a later non-zero length for N cancels that).
pub fn build_case(base_text: &str, overrides: &[String]) -> locodyn::Result<Case> {
    let mut keep = Vec::with_capacity(overrides.len());
    let mut remove = BTreeSet::new();
    for o in overrides {
        match zero_flat(o) {
            Some((n, true)) => {
                remove.insert(n);
            }
            Some((n, false)) => {
                remove.remove(&n);
                keep.push(o.clone());
            }
            None => keep.push(o.clone()),
        }
    }
    let mut case = Case::from_toml_str(base_text, &keep)?;
    for n in remove.into_iter().rev() {
        if let Some(d) = case.defects.get_mut(n) {
            if d.kind == DefectKind::Polygon {
                d.length_mm = 0.0;
            } else {
                case.defects.remove(n);
            }
        }
    }
    case.validate()?;
    Ok(case)
}

fn is_flat(k: DefectKind) -> bool {
    matches!(k, DefectKind::RoundedFlat | DefectKind::ChordFlat)
}

/// Value of a key path in a resolved case; a missing `defects.N.length_mm` reads 0 (no flat).
fn resolved_value(case_value: &toml::Value, key: &str) -> Option<toml::Value> {
    let mut node = case_value;
    for part in key.split('.') {
        let next = match (node, part.parse::<usize>()) {
            (toml::Value::Array(a), Ok(i)) => a.get(i),
            (toml::Value::Table(t), _) => t.get(part),
            _ => None,
        };
        match next {
            Some(n) => node = n,
            None => {
                return zero_flat(&format!("{key}=0")).map(|_| toml::Value::Float(0.0));
            }
        }
    }
    Some(node.clone())
}

fn toml_to_json(v: &toml::Value) -> Json {
    match v {
        toml::Value::Integer(i) => json!(i),
        toml::Value::Float(f) => json!(f),
        toml::Value::Boolean(b) => json!(b),
        toml::Value::String(s) => json!(s),
        other => json!(other.to_string()),
    }
}

/// Expands a study into its cases. `cli_set` are the `--set` overrides; `seeds` overrides the
/// study's `seeds`. Every case is built and validated here, before anything runs.
pub fn expand(spec: &StudySpec, cli_set: &[String], seeds: Option<u32>) -> Result<Plan> {
    let seeds = seeds.or(spec.seeds);
    let swept: BTreeSet<&str> = spec
        .sweeps
        .iter()
        .flat_map(|s| s.grid.iter().map(|(k, _)| k.as_str()))
        .collect();
    for o in cli_set {
        let key = o.split_once('=').map(|(k, _)| k.trim()).unwrap_or(o);
        if swept.contains(key) {
            return Err(user_error(format!(
                "--set {o}: `{key}` is swept by the study `{}`; allowed: keys the study does not sweep",
                spec.name
            )));
        }
        if key == "irregularity.seed" && seeds.is_some() {
            return Err(user_error(format!(
                "--set {o}: the study derives `irregularity.seed` from its seed (seeds = {})",
                seeds.unwrap_or(1)
            )));
        }
    }
    let mut set = spec.set.clone();
    set.extend(cli_set.iter().cloned());
    let context = |what: String| move || format!("study `{}`: {what}", spec.name);
    let base = build_case(&spec.base_text, &set)
        .with_context(context("the base case with its overrides".into()))?;
    for note in base.deprecations() {
        eprintln!("warning: study `{}`: {note}", spec.name);
    }
    // The reported wheel when a case has no flat: the study's, else the base case's first defect.
    let default_wheel = match spec.wheel {
        Some(w) => {
            if w > base.wheel_count() {
                return Err(user_error(format!(
                    "study `{}`: `wheel` = {w} is not allowed; allowed: 1 to {} (wheels of the vehicle)",
                    spec.name,
                    base.wheel_count()
                )));
            }
            w
        }
        None => {
            let unzeroed: Vec<String> = set
                .iter()
                .filter(|o| !matches!(zero_flat(o), Some((_, true))))
                .cloned()
                .collect();
            Case::from_toml_str(&spec.base_text, &unzeroed)
                .ok()
                .and_then(|c| c.defects.first().map(|d| d.wheel))
                .unwrap_or(1)
        }
    };
    let mut keys: Vec<String> = Vec::new();
    for s in &spec.sweeps {
        for (k, _) in &s.grid {
            if !keys.contains(k) {
                keys.push(k.clone());
            }
        }
    }
    let replicates = seeds.unwrap_or(1) as usize;
    let mut cases: Vec<Case> = Vec::new();
    let mut infos: Vec<CaseInfo> = Vec::new();
    let mut by_hash: BTreeMap<String, usize> = BTreeMap::new();
    let mut points: BTreeMap<String, usize> = BTreeMap::new();
    let mut sweep_infos = Vec::new();
    for s in &spec.sweeps {
        let total: usize = s
            .grid
            .iter()
            .map(|(_, v)| v.len())
            .try_fold(replicates, |a, n| a.checked_mul(n))
            .filter(|n| *n <= MAX_CASES)
            .ok_or_else(|| {
                user_error(format!(
                    "study `{}`, sweep \"{}\": more than {MAX_CASES} cases",
                    spec.name, s.label
                ))
            })?;
        let mut members = Vec::new();
        let mut odometer = vec![0usize; s.grid.len()];
        for _ in 0..total / replicates {
            let grid_overrides: Vec<String> = s
                .grid
                .iter()
                .zip(&odometer)
                .map(|((k, vals), i)| format!("{k}={}", vals[*i]))
                .collect();
            let grid_values: Vec<(String, Json)> = s
                .grid
                .iter()
                .zip(&odometer)
                .map(|((k, vals), i)| (k.clone(), toml_to_json(&vals[*i])))
                .collect();
            for r in 0..replicates {
                let mut overrides = set.clone();
                overrides.extend(grid_overrides.iter().cloned());
                let provisional = infos.len();
                let seed = seeds.map(|_| match spec.seed_mode {
                    SeedMode::Paired => derive_seed(spec.seed, r as u64),
                    SeedMode::PerCase => derive_seed(spec.seed, provisional as u64),
                });
                if let Some(sd) = seed {
                    overrides.push(format!("irregularity.seed={sd}"));
                }
                let mut case = build_case(&spec.base_text, &overrides).with_context(context(
                    format!("sweep \"{}\": {}", s.label, grid_overrides.join(", ")),
                ))?;
                case.name = spec.name.clone();
                let hash = case_hash(&case);
                let idx = match by_hash.get(&hash) {
                    Some(&i) => i,
                    None => {
                        let i = infos.len();
                        let mut point_case = case.clone();
                        point_case.irregularity.seed = 0;
                        let next_point = points.len();
                        let point = *points.entry(case_hash(&point_case)).or_insert(next_point);
                        by_hash.insert(hash, i);
                        let first_flat = case.defects.iter().find(|d| is_flat(d.kind));
                        let wheel = spec
                            .wheel
                            .or(first_flat.map(|d| d.wheel))
                            .unwrap_or(default_wheel);
                        let flat_length_mm = case
                            .defects
                            .iter()
                            .find(|d| is_flat(d.kind) && d.wheel == wheel)
                            .map(|d| d.length_mm)
                            .unwrap_or(0.0);
                        infos.push(CaseInfo {
                            index: i,
                            name: String::new(),
                            point,
                            overrides,
                            values: BTreeMap::new(),
                            speed_kmh: case.run.speed_kmh,
                            flat_length_mm,
                            irregularity_seed: case.irregularity.seed,
                            irregularity: case.irregularity.kind != IrregularityKind::None,
                            wheel,
                            case_hash: String::new(),
                        });
                        cases.push(case);
                        i
                    }
                };
                for (k, v) in &grid_values {
                    infos[idx].values.entry(k.clone()).or_insert(v.clone());
                }
                if !members.contains(&idx) {
                    members.push(idx);
                }
            }
            // Advance the odometer: the last key varies fastest.
            for d in (0..odometer.len()).rev() {
                odometer[d] += 1;
                if odometer[d] < s.grid[d].1.len() {
                    break;
                }
                odometer[d] = 0;
            }
        }
        let x = s.x.clone().or_else(|| {
            s.grid
                .iter()
                .map(|(k, _)| k.clone())
                .find(|k| k != "irregularity.seed")
        });
        sweep_infos.push(SweepInfo {
            label: s.label.clone(),
            x,
            keys: s.grid.iter().map(|(k, _)| k.clone()).collect(),
            values: s
                .grid
                .iter()
                .map(|(_, v)| v.iter().map(|x| x.to_string()).collect())
                .collect(),
            cases: members,
        });
        if infos.len() > MAX_CASES {
            return Err(user_error(format!(
                "study `{}`: more than {MAX_CASES} cases",
                spec.name
            )));
        }
    }
    let width = infos.len().saturating_sub(1).to_string().len().max(4);
    for (info, case) in infos.iter_mut().zip(cases.iter_mut()) {
        info.name = format!("{}_{:0width$}", spec.name, info.index);
        case.name = info.name.clone();
        info.case_hash = case_hash(case);
        let value = toml::Value::try_from(&*case).unwrap_or(toml::Value::Table(toml::Table::new()));
        for k in &keys {
            let resolved = resolved_value(&value, k);
            match (info.values.get_mut(k), resolved) {
                // An integer grid value of a real-valued key reads as that real number.
                (Some(v), Some(toml::Value::Float(_))) if v.is_i64() => {
                    *v = json!(v.as_f64());
                }
                (Some(_), _) => {}
                (None, Some(r)) => {
                    info.values.insert(k.clone(), toml_to_json(&r));
                }
                (None, None) => {}
            }
        }
    }
    let mut base_named = base;
    base_named.name = spec.name.clone();
    Ok(Plan {
        manifest: Manifest {
            format: MANIFEST_FORMAT,
            locodyn_version: locodyn::VERSION.to_string(),
            study: spec.name.clone(),
            description: spec.description.clone(),
            seed: spec.seed,
            seeds,
            seed_mode: spec.seed_mode.as_str().to_string(),
            keys,
            sweeps: sweep_infos,
            set,
            base_case: base_named.to_toml_string(),
            cases: infos,
        },
        cases,
        base_dir: spec.base_dir.clone(),
        full_output: spec.full_output,
    })
}

// ---------------------------------------------------------------------------------------------
// Shards
// ---------------------------------------------------------------------------------------------

/// Shard K of N: the cases with index ≡ K−1 (mod N).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Shard number, from 1 to `n`.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// Parses `K/N` (K from 1 to N).
    pub fn parse(s: &str) -> Result<Shard> {
        let bad = || {
            user_error(format!(
                "--shard {s}: allowed: K/N with 1 ≤ K ≤ N, e.g. --shard 2/4"
            ))
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if n == 0 || k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// The shard of a Slurm array task (`SLURM_ARRAY_TASK_ID`, `_COUNT`, `_MIN`, `_STEP`), if
    /// the variables are set.
    pub fn from_env(var: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>> {
        let Some(id) = var("SLURM_ARRAY_TASK_ID") else {
            return Ok(None);
        };
        let num = |name: &str, v: &str| -> Result<usize> {
            v.trim().parse().map_err(|_| {
                user_error(format!("{name} = \"{v}\": allowed: a non-negative integer"))
            })
        };
        let id = num("SLURM_ARRAY_TASK_ID", &id)?;
        let count = var("SLURM_ARRAY_TASK_COUNT").ok_or_else(|| {
            user_error(
                "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not; pass --shard K/N",
            )
        })?;
        let count = num("SLURM_ARRAY_TASK_COUNT", &count)?;
        let min = match var("SLURM_ARRAY_TASK_MIN") {
            Some(v) => num("SLURM_ARRAY_TASK_MIN", &v)?,
            None => 0,
        };
        let step = match var("SLURM_ARRAY_TASK_STEP") {
            Some(v) => num("SLURM_ARRAY_TASK_STEP", &v)?.max(1),
            None => 1,
        };
        let k = id.checked_sub(min).map(|d| d / step + 1).unwrap_or(0);
        if count == 0 || k == 0 || k > count {
            return Err(user_error(format!(
                "Slurm array task {id} (min {min}, step {step}) of {count} tasks is not a shard 1..{count}; use a contiguous --array range or pass --shard K/N"
            )));
        }
        Ok(Some(Shard { k, n: count }))
    }

    /// Whether case `index` belongs to this shard.
    pub fn holds(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }
}

// ---------------------------------------------------------------------------------------------
// Running
// ---------------------------------------------------------------------------------------------

/// How to run a study.
pub struct RunOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Parallel cases (threads).
    pub jobs: usize,
    /// Run only this shard.
    pub shard: Option<Shard>,
    /// Keep finished cases.
    pub resume: bool,
    /// No progress bar, no log lines.
    pub quiet: bool,
}

/// What a study run did.
pub struct RunOutcome {
    /// Cases of the shard that ran now.
    pub ran: usize,
    /// Finished cases that were kept (`--resume`).
    pub kept: usize,
    /// Cases that failed: index and error.
    pub failed: Vec<(usize, anyhow::Error)>,
    /// Wall time of the whole run, s.
    pub wall_s: f64,
    /// The table as written.
    pub rows: Vec<Row>,
}

/// Folder of a case.
pub fn case_dir(out: &Path, info: &CaseInfo) -> PathBuf {
    out.join("cases").join(&info.name)
}

/// Reads a finished case: its folder holds a summary.json that parses and a case.toml whose
/// resolved case has the manifest's hash.
pub fn finished_summary(dir: &Path, info: &CaseInfo) -> Option<Json> {
    let summary: Json =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).ok()?).ok()?;
    summary.get("performance")?.as_object()?;
    let text = std::fs::read_to_string(dir.join("case.toml")).ok()?;
    let case = Case::from_toml_str(&text, &[]).ok()?;
    (case_hash(&case) == info.case_hash).then_some(summary)
}

/// Removes what a killed run may leave of a case: hidden staging folders `.<name>.*`.
fn clean_stale(cases_dir: &Path, name: &str) {
    let prefix = format!(".{name}.");
    if let Ok(entries) = std::fs::read_dir(cases_dir) {
        for e in entries.flatten() {
            if e.file_name().to_string_lossy().starts_with(&prefix) {
                let p = e.path();
                let _ = if p.is_dir() {
                    std::fs::remove_dir_all(&p)
                } else {
                    std::fs::remove_file(&p)
                };
            }
        }
    }
}

fn simulate(case: &Case, base_dir: &Path) -> Result<RunOutput> {
    let mut inputs = ExternalInputs::default();
    if case.irregularity.kind == IrregularityKind::Measured {
        inputs.measured_profile = Some(crate::cmd_run::read_profile(
            &base_dir.join(&case.irregularity.file),
        )?);
    }
    let mut sim = Simulation::from_case(case, &inputs)?;
    Ok(sim.run(&mut |_| {})?)
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs one case and writes its folder (staged, then renamed into place).
fn run_case(
    plan: &Plan,
    info: &CaseInfo,
    out: &Path,
) -> std::result::Result<String, anyhow::Error> {
    let started = Instant::now();
    let case = &plan.cases[info.index];
    let total = plan.manifest.cases.len();
    let mut log = String::new();
    let _ = writeln!(
        log,
        "locodyn {} study `{}`, case {} (index {} of {total})",
        locodyn::VERSION,
        plan.manifest.study,
        info.name,
        info.index
    );
    let _ = writeln!(log, "overrides: {}", info.overrides.join(" "));
    let _ = writeln!(
        log,
        "irregularity seed: {}{}",
        info.irregularity_seed,
        if info.irregularity {
            ""
        } else {
            " (no irregularity: unused)"
        }
    );
    let _ = writeln!(
        log,
        "thread: {}",
        rayon::current_thread_index()
            .map(|i| format!("worker {i}"))
            .unwrap_or_else(|| "main".into())
    );
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        simulate(case, &plan.base_dir)
    }))
    .unwrap_or_else(|p| {
        Err(anyhow::anyhow!(
            "internal error (panic): {}",
            panic_text(&*p)
        ))
    });
    let write = |result: &Result<RunOutput>, log: &mut String| -> Result<()> {
        let dir = case_dir(out, info);
        let staged = StagedDir::new(&dir)?;
        match result {
            Ok(output) => {
                let p = &output.performance;
                let _ = writeln!(
                    log,
                    "simulated {} s at {} km/h: {} steps, time loop {:.3} s wall ({:.1}× real time)",
                    case.run.duration_s, case.run.speed_kmh, p.steps, p.wall_s, p.real_time_factor
                );
                if plan.full_output {
                    crate::cmd_run::write_results(&staged, case, output)?;
                } else {
                    std::fs::write(staged.path("case.toml"), crate::cmd_init::commented(case))?;
                }
                let _ = writeln!(log, "case total {:.3} s", started.elapsed().as_secs_f64());
                let _ = writeln!(log, "status: ok");
                std::fs::write(staged.path("log.txt"), log.as_bytes())?;
                // summary.json last: a folder with it is a finished case.
                let summary = crate::cmd_run::summary_json(case, output);
                std::fs::write(
                    staged.path("summary.json"),
                    serde_json::to_string_pretty(&summary)?,
                )?;
            }
            Err(e) => {
                let _ = writeln!(log, "status: failed: {e:#}");
                std::fs::write(staged.path("case.toml"), crate::cmd_init::commented(case))?;
                std::fs::write(staged.path("error.txt"), format!("{e:#}\n"))?;
                std::fs::write(staged.path("log.txt"), log.as_bytes())?;
            }
        }
        staged.commit()?;
        Ok(())
    };
    let written = write(&result, &mut log);
    let secs = started.elapsed().as_secs_f64();
    match (result, written) {
        (_, Err(e)) => Err(e.context(format!("writing case {}", info.name))),
        (Err(e), Ok(())) => Err(e.context(format!("case {}", info.name))),
        (Ok(o), Ok(())) => Ok(format!(
            "{:.1} s ({:.1}× real time)",
            secs, o.performance.real_time_factor
        )),
    }
}

fn describe(info: &CaseInfo, keys: &[String]) -> String {
    let mut parts: Vec<String> = keys
        .iter()
        .filter_map(|k| info.values.get(k).map(|v| format!("{k}={}", json_cell(v))))
        .collect();
    if info.irregularity && !keys.iter().any(|k| k == "irregularity.seed") {
        parts.push(format!("seed {}", info.irregularity_seed));
    }
    parts.join(", ")
}

/// Runs the cases of a study (the shard's, and with `resume` only the unfinished ones), then
/// writes the study outputs of the output folder.
pub fn run_study(plan: &Plan, opts: &RunOptions) -> Result<RunOutcome> {
    let started = Instant::now();
    let out = &opts.out;
    let cases_dir = out.join("cases");
    std::fs::create_dir_all(&cases_dir)
        .with_context(|| format!("creating {}", cases_dir.display()))?;
    let manifest_path = out.join("manifest.json");
    if opts.resume
        && let Ok(text) = std::fs::read_to_string(&manifest_path)
        && serde_json::from_str::<Manifest>(&text).ok().as_ref() != Some(&plan.manifest)
        && !opts.quiet
    {
        eprintln!(
            "note: {} held a different study or version; its cases that differ are run again",
            out.display()
        );
    }
    write_atomic(
        &manifest_path,
        serde_json::to_string_pretty(&plan.manifest)?.as_bytes(),
    )?;
    let mine: Vec<&CaseInfo> = plan
        .manifest
        .cases
        .iter()
        .filter(|c| opts.shard.is_none_or(|s| s.holds(c.index)))
        .collect();
    let mut to_run = Vec::new();
    let mut kept = 0;
    for info in &mine {
        if opts.resume && finished_summary(&case_dir(out, info), info).is_some() {
            kept += 1;
        } else {
            clean_stale(&cases_dir, &info.name);
            to_run.push(*info);
        }
    }
    let log_file = Mutex::new(
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(out.join("study.log"))
            .with_context(|| format!("opening {}", out.join("study.log").display()))?,
    );
    let log_line = |line: &str| {
        if let Ok(mut f) = log_file.lock() {
            let _ = writeln!(f, "{line}");
        }
    };
    let shard_text = opts
        .shard
        .map(|s| format!(", shard {}/{}", s.k, s.n))
        .unwrap_or_default();
    log_line(&format!(
        "locodyn {} study `{}`: {} cases{shard_text}; running {}, kept {kept}, {} jobs",
        locodyn::VERSION,
        plan.manifest.study,
        plan.manifest.cases.len(),
        to_run.len(),
        opts.jobs
    ));
    let bar = if opts.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(to_run.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} cases [{bar:40}] {pos}/{len} elapsed {elapsed} left ~{eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_draw_target(indicatif::ProgressDrawTarget::stderr_with_hz(4));
        b.enable_steady_tick(std::time::Duration::from_millis(500));
        b
    };
    let say = |line: String| {
        log_line(&line);
        if opts.quiet {
        } else if bar.is_hidden() {
            eprintln!("{line}");
        } else {
            bar.println(line);
        }
    };
    if !opts.quiet && kept > 0 {
        say(format!("kept {kept} finished cases"));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .thread_name(|i| format!("locodyn-case-{i}"))
        .build()
        .context("starting the thread pool")?;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let n_run = to_run.len();
    let keys = &plan.manifest.keys;
    let results: Vec<(usize, std::result::Result<String, anyhow::Error>)> = pool.install(|| {
        to_run
            .par_iter()
            .with_max_len(1)
            .map(|info| {
                let r = run_case(plan, info, out);
                let k = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
                match &r {
                    Ok(t) => say(format!(
                        "[{k}/{n_run}] {} done in {t}: {}",
                        info.name,
                        describe(info, keys)
                    )),
                    Err(e) => say(format!("[{k}/{n_run}] {} FAILED: {e:#}", info.name)),
                }
                bar.inc(1);
                (info.index, r)
            })
            .collect()
    });
    bar.finish_and_clear();
    let failed: Vec<(usize, anyhow::Error)> = results
        .into_iter()
        .filter_map(|(i, r)| r.err().map(|e| (i, e)))
        .collect();
    let rows = collect(&plan.manifest, std::slice::from_ref(out));
    let wall_s = started.elapsed().as_secs_f64();
    log_line(&format!(
        "finished: ran {n_run}, failed {}, in {wall_s:.1} s",
        failed.len()
    ));
    let note = format!(
        "Ran {n_run} cases{shard_text} (kept {kept} finished) with {} parallel jobs in {wall_s:.1} s wall.",
        opts.jobs
    );
    write_outputs(out, &plan.manifest, &rows, &note)?;
    Ok(RunOutcome {
        ran: n_run,
        kept,
        failed,
        wall_s,
        rows,
    })
}

// ---------------------------------------------------------------------------------------------
// Reading results back
// ---------------------------------------------------------------------------------------------

/// State of a case in the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Finished.
    Ok,
    /// Ran and failed (its folder holds error.txt).
    Failed,
    /// Not run (another shard's, or not yet).
    Missing,
}

impl Status {
    fn as_str(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
            Status::Missing => "missing",
        }
    }
}

/// Bearing life results of one method.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Life {
    /// Mean damage ratio per step, -.
    pub mean_damage_ratio: Option<f64>,
    /// Life mileage, km.
    pub life_km: Option<f64>,
}

/// Headline numbers of one case.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Metrics {
    /// RMS of the wheel–rail force of the reported wheel, N.
    pub wheel_force_rms_n: Option<f64>,
    /// Maximum of the wheel–rail force of the reported wheel, N.
    pub wheel_force_max_n: Option<f64>,
    /// RMS of the mesh force of that wheelset's gear, N.
    pub mesh_force_rms_n: Option<f64>,
    /// Id of the reported motor bearing (the most damaged of that wheelset's).
    pub bearing: Option<String>,
    /// Lundberg–Palmgren results.
    pub lp: Life,
    /// ISO 281 results.
    pub iso: Life,
    /// Vehicle–track steps.
    pub vehicle_steps: Option<u64>,
    /// Wall time of the time loop, s (not in the deterministic tables).
    pub wall_s: Option<f64>,
    /// Simulated seconds per wall second (not in the deterministic tables).
    pub real_time_factor: Option<f64>,
}

fn id_matches(id: &str, wheel: usize) -> bool {
    let w = wheel.to_string();
    id == w
        || id
            .strip_prefix(w.as_str())
            .is_some_and(|rest| rest.starts_with(|c: char| !c.is_ascii_digit()))
        || id
            .rsplit(|c: char| !c.is_ascii_alphanumeric())
            .next()
            .is_some_and(|last| last == w)
            && id.contains(|c: char| !c.is_ascii_alphanumeric())
}

fn life_of(v: &Json) -> Life {
    Life {
        mean_damage_ratio: v["mean_damage_ratio"].as_f64(),
        life_km: v["life_km"].as_f64(),
    }
}

/// The headline numbers of a summary.json for wheel `wheel` (from 1). Gears and bearings are
/// optional; the mesh force falls back on the `gear_<w>_mesh_force_n` channel. Of several
/// motor bearings on the wheelset (ids `1`, `1-de`, `motor_1` …, or `"wheelset": 1`), the one
/// with the largest Lundberg–Palmgren mean damage ratio is reported.
pub fn metrics(summary: &Json, wheel: usize) -> Metrics {
    let empty = Vec::new();
    let arr = |k: &str| summary[k].as_array().unwrap_or(&empty);
    let by_id = |items: &Vec<Json>| -> Option<Json> {
        items
            .iter()
            .find(|x| x["id"].as_str().is_some_and(|id| id == wheel.to_string()))
            .cloned()
    };
    let wheel_entry = by_id(arr("wheels"));
    let mesh = by_id(arr("gears"))
        .and_then(|g| g["mesh_force_n"]["rms"].as_f64())
        .or_else(|| {
            let name = format!("gear_{wheel}_mesh_force_n");
            arr("channels")
                .iter()
                .find(|c| c["name"].as_str() == Some(&name))
                .and_then(|c| c["rms"].as_f64())
        });
    let bearing = arr("bearings")
        .iter()
        .filter(|b| {
            b["wheelset"].as_u64() == Some(wheel as u64)
                || b["id"].as_str().is_some_and(|id| id_matches(id, wheel))
        })
        .max_by(|a, b| {
            let d = |x: &Json| {
                x["lundberg_palmgren"]["mean_damage_ratio"]
                    .as_f64()
                    .unwrap_or(f64::NEG_INFINITY)
            };
            d(a).total_cmp(&d(b))
        });
    let perf = &summary["performance"];
    Metrics {
        wheel_force_rms_n: wheel_entry
            .as_ref()
            .and_then(|w| w["force_n"]["rms"].as_f64()),
        wheel_force_max_n: wheel_entry
            .as_ref()
            .and_then(|w| w["force_n"]["max"].as_f64()),
        mesh_force_rms_n: mesh,
        bearing: bearing.and_then(|b| b["id"].as_str().map(str::to_string)),
        lp: bearing
            .map(|b| life_of(&b["lundberg_palmgren"]))
            .unwrap_or_default(),
        iso: bearing.map(|b| life_of(&b["iso281"])).unwrap_or_default(),
        vehicle_steps: perf["vehicle_steps"].as_u64(),
        wall_s: perf["wall_s"].as_f64(),
        real_time_factor: perf["real_time_factor"].as_f64(),
    }
}

/// One row of the study table.
#[derive(Debug, Clone)]
pub struct Row {
    /// The case.
    pub info: CaseInfo,
    /// Its state.
    pub status: Status,
    /// Its numbers (empty unless `status` is `Ok`).
    pub metrics: Metrics,
}

/// Reads every case of `manifest` from the first of `dirs` that holds it finished, in case
/// index order.
pub fn collect(manifest: &Manifest, dirs: &[PathBuf]) -> Vec<Row> {
    manifest
        .cases
        .iter()
        .map(|info| {
            let mut status = Status::Missing;
            for d in dirs {
                let cd = case_dir(d, info);
                if let Some(summary) = finished_summary(&cd, info) {
                    return Row {
                        info: info.clone(),
                        status: Status::Ok,
                        metrics: metrics(&summary, info.wheel),
                    };
                }
                if cd.join("error.txt").is_file() {
                    status = Status::Failed;
                }
            }
            Row {
                info: info.clone(),
                status,
                metrics: Metrics::default(),
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Tables
// ---------------------------------------------------------------------------------------------

/// Number formatting of the tables: the shortest text that reads back to the same `f64`, in
/// positional notation for 1e-6 ≤ |v| < 1e15 and in exponent notation otherwise.
pub fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v == 0.0 || (1e-6..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn json_cell(v: &Json) -> String {
    match v {
        Json::Number(n) if n.is_f64() => n.as_f64().map(fmt_num).unwrap_or_default(),
        Json::Number(n) => n.to_string(),
        Json::String(s) => s.clone(),
        Json::Null => String::new(),
        other => other.to_string(),
    }
}

fn opt(v: Option<f64>) -> String {
    v.map(fmt_num).unwrap_or_default()
}

/// Columns of the study table after the swept keys.
const RESULT_COLUMNS: &[&str] = &[
    "wheel_force_rms_n",
    "wheel_force_max_n",
    "mesh_force_rms_n",
    "bearing",
    "lp_mean_damage_ratio",
    "lp_life_km",
    "iso_mean_damage_ratio",
    "iso_life_km",
    "vehicle_steps",
];

/// Swept keys that get their own column (speed and seed already have one).
fn key_columns(manifest: &Manifest) -> Vec<String> {
    manifest
        .keys
        .iter()
        .filter(|k| *k != "run.speed_kmh" && *k != "irregularity.seed")
        .cloned()
        .collect()
}

/// Header of the study table.
pub fn table_header(manifest: &Manifest) -> Vec<String> {
    let mut h: Vec<String> = [
        "index",
        "case",
        "status",
        "speed_kmh",
        "flat_length_mm",
        "irregularity_seed",
        "wheel",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend(key_columns(manifest));
    h.extend(RESULT_COLUMNS.iter().map(|s| s.to_string()));
    h
}

fn table_cells(manifest: &Manifest, r: &Row) -> Vec<String> {
    let i = &r.info;
    let m = &r.metrics;
    let mut c = vec![
        i.index.to_string(),
        i.name.clone(),
        r.status.as_str().to_string(),
        fmt_num(i.speed_kmh),
        fmt_num(i.flat_length_mm),
        i.irregularity_seed.to_string(),
        i.wheel.to_string(),
    ];
    for k in key_columns(manifest) {
        c.push(i.values.get(&k).map(json_cell).unwrap_or_default());
    }
    c.extend([
        opt(m.wheel_force_rms_n),
        opt(m.wheel_force_max_n),
        opt(m.mesh_force_rms_n),
        m.bearing.clone().unwrap_or_default(),
        opt(m.lp.mean_damage_ratio),
        opt(m.lp.life_km),
        opt(m.iso.mean_damage_ratio),
        opt(m.iso.life_km),
        m.vehicle_steps.map(|s| s.to_string()).unwrap_or_default(),
    ]);
    c
}

fn csv_bytes(header: &[String], rows: &[Vec<String>]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)?;
    for r in rows {
        w.write_record(r)?;
    }
    w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))
}

/// The study table as CSV (deterministic: case-index order, [`fmt_num`] numbers, no timings).
pub fn table_csv(manifest: &Manifest, rows: &[Row]) -> Result<Vec<u8>> {
    let cells: Vec<Vec<String>> = rows.iter().map(|r| table_cells(manifest, r)).collect();
    csv_bytes(&table_header(manifest), &cells)
}

fn jnum(v: Option<f64>) -> Json {
    v.map(|x| json!(x)).unwrap_or(Json::Null)
}

/// The study table as JSON (same content as the CSV).
pub fn table_json(manifest: &Manifest, rows: &[Row]) -> Json {
    let cases: Vec<Json> = rows
        .iter()
        .map(|r| {
            let i = &r.info;
            let m = &r.metrics;
            json!({
                "index": i.index,
                "case": i.name,
                "status": r.status.as_str(),
                "speed_kmh": i.speed_kmh,
                "flat_length_mm": i.flat_length_mm,
                "irregularity_seed": i.irregularity_seed,
                "wheel": i.wheel,
                "point": i.point,
                "values": i.values,
                "wheel_force_rms_n": jnum(m.wheel_force_rms_n),
                "wheel_force_max_n": jnum(m.wheel_force_max_n),
                "mesh_force_rms_n": jnum(m.mesh_force_rms_n),
                "bearing": m.bearing,
                "lundberg_palmgren": {"mean_damage_ratio": jnum(m.lp.mean_damage_ratio), "life_km": jnum(m.lp.life_km)},
                "iso281": {"mean_damage_ratio": jnum(m.iso.mean_damage_ratio), "life_km": jnum(m.iso.life_km)},
                "vehicle_steps": m.vehicle_steps,
            })
        })
        .collect();
    json!({
        "locodyn_version": manifest.locodyn_version,
        "study": manifest.study,
        "keys": manifest.keys,
        "cases": cases,
    })
}

/// Selects one metric of a row.
type Pick = fn(&Metrics) -> Option<f64>;

const POINT_METRICS: &[(&str, Pick)] = &[
    ("wheel_force_rms_n", |m| m.wheel_force_rms_n),
    ("wheel_force_max_n", |m| m.wheel_force_max_n),
    ("mesh_force_rms_n", |m| m.mesh_force_rms_n),
    ("lp_mean_damage_ratio", |m| m.lp.mean_damage_ratio),
    ("lp_life_km", |m| m.lp.life_km),
    ("iso_mean_damage_ratio", |m| m.iso.mean_damage_ratio),
    ("iso_life_km", |m| m.iso.life_km),
];

/// Mean, minimum and maximum of some values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Arithmetic mean.
    pub mean: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Number of values.
    pub n: usize,
}

/// Spread of values (in the given order, so the sum is deterministic); `None` if empty.
pub fn spread(values: &[f64]) -> Option<Spread> {
    if values.is_empty() {
        return None;
    }
    let mut s = Spread {
        mean: 0.0,
        min: f64::INFINITY,
        max: f64::NEG_INFINITY,
        n: values.len(),
    };
    let mut sum = 0.0;
    for v in values {
        sum += v;
        s.min = s.min.min(*v);
        s.max = s.max.max(*v);
    }
    s.mean = sum / values.len() as f64;
    Some(s)
}

/// Per grid point: the spread of every metric over its seeds (CSV).
pub fn points_csv(manifest: &Manifest, rows: &[Row]) -> Result<Vec<u8>> {
    let mut header: Vec<String> = [
        "point",
        "cases",
        "finished",
        "speed_kmh",
        "flat_length_mm",
        "wheel",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let kc: Vec<String> = key_columns(manifest);
    header.extend(kc.iter().cloned());
    for (name, _) in POINT_METRICS {
        for stat in ["mean", "min", "max"] {
            header.push(format!("{name}_{stat}"));
        }
    }
    let mut by_point: BTreeMap<usize, Vec<&Row>> = BTreeMap::new();
    for r in rows {
        by_point.entry(r.info.point).or_default().push(r);
    }
    let mut out = Vec::new();
    for (p, rs) in by_point {
        let first = &rs[0].info;
        let ok: Vec<&&Row> = rs.iter().filter(|r| r.status == Status::Ok).collect();
        let mut c = vec![
            p.to_string(),
            rs.len().to_string(),
            ok.len().to_string(),
            fmt_num(first.speed_kmh),
            fmt_num(first.flat_length_mm),
            first.wheel.to_string(),
        ];
        for k in &kc {
            c.push(first.values.get(k).map(json_cell).unwrap_or_default());
        }
        for (_, pick) in POINT_METRICS {
            let vals: Vec<f64> = ok.iter().filter_map(|r| pick(&r.metrics)).collect();
            match spread(&vals) {
                Some(s) => c.extend([fmt_num(s.mean), fmt_num(s.min), fmt_num(s.max)]),
                None => c.extend([String::new(), String::new(), String::new()]),
            }
        }
        out.push(c);
    }
    csv_bytes(&header, &out)
}

fn timing_csv(rows: &[Row]) -> Result<Vec<u8>> {
    let header: Vec<String> = ["index", "case", "status", "wall_s", "real_time_factor"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            vec![
                r.info.index.to_string(),
                r.info.name.clone(),
                r.status.as_str().to_string(),
                opt(r.metrics.wall_s),
                opt(r.metrics.real_time_factor),
            ]
        })
        .collect();
    csv_bytes(&header, &cells)
}

// ---------------------------------------------------------------------------------------------
// Plots
// ---------------------------------------------------------------------------------------------

fn axis_label(key: &str) -> String {
    let k = doc_key(key);
    match k.as_str() {
        "defects[].length_mm" => "flat length, mm".into(),
        "run.speed_kmh" => "speed, km/h".into(),
        _ => match param_doc(&k) {
            Some(p) if p.unit != "-" => format!("{key}, {}", p.unit),
            _ => key.to_string(),
        },
    }
}

/// Legend text of a key's value: `60 km/h`, `30 mm flat`, else `key=value`.
fn value_label(key: &str, v: Option<&Json>) -> String {
    let v = v.map(json_cell).unwrap_or_default();
    match doc_key(key).as_str() {
        "defects[].length_mm" => format!("{v} mm flat"),
        "run.speed_kmh" => format!("{v} km/h"),
        _ => format!("{key}={v}"),
    }
}

fn safe_stem(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// One curve of a sweep plot: x values and the spread of y at each x.
struct Curve {
    label: String,
    x: Vec<f64>,
    spread: Vec<Spread>,
}

/// The curves of one metric in one sweep: one per combination of the other swept keys.
fn sweep_curves(rows: &[Row], sweep: &SweepInfo, pick: Pick) -> Vec<Curve> {
    let Some(xk) = &sweep.x else {
        return Vec::new();
    };
    let others: Vec<&String> = sweep
        .keys
        .iter()
        .filter(|k| *k != xk && *k != "irregularity.seed")
        .collect();
    let mut groups: BTreeMap<String, BTreeMap<i64, (f64, Vec<f64>)>> = BTreeMap::new();
    let mut order: Vec<String> = Vec::new();
    for &ci in &sweep.cases {
        let Some(r) = rows.get(ci) else { continue };
        let Some(x) = r.info.values.get(xk).and_then(Json::as_f64) else {
            continue;
        };
        let label = others
            .iter()
            .map(|k| value_label(k, r.info.values.get(*k)))
            .collect::<Vec<_>>()
            .join(", ");
        if !order.contains(&label) {
            order.push(label.clone());
        }
        let slot = groups
            .entry(label)
            .or_default()
            .entry((x * 1e9).round() as i64)
            .or_insert((x, Vec::new()));
        if r.status == Status::Ok
            && let Some(y) = pick(&r.metrics)
        {
            slot.1.push(y);
        }
    }
    order
        .into_iter()
        .filter_map(|label| {
            let pts = groups.remove(&label)?;
            let (x, spread): (Vec<f64>, Vec<Spread>) = pts
                .into_values()
                .filter_map(|(x, ys)| spread(&ys).map(|s| (x, s)))
                .unzip();
            (!x.is_empty()).then_some(Curve { label, x, spread })
        })
        .collect()
}

/// A figure of the study: file stem (under plots/), title, and whether it was drawn.
pub struct Figure {
    /// Sweep label.
    pub sweep: String,
    /// File stem inside `plots/` (`<sweep>_<metric>`).
    pub stem: String,
    /// Title.
    pub title: String,
}

/// Superscript digits of an exponent, e.g. `⁻¹³`.
fn superscript(e: i32) -> String {
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹']
                [d.to_digit(10).unwrap_or(0) as usize],
        })
        .collect()
}

struct MetricPlot {
    name: &'static str,
    title: &'static str,
    /// Quantity on the y axis.
    y_label: &'static str,
    /// Unit of the plotted values ("" for ratios).
    unit: &'static str,
    /// Factor from the table's SI value to the plotted unit.
    scale: f64,
    /// Show the values in a power-of-ten unit when they are very large or small.
    power_of_ten: bool,
    y_scale: Scale,
    methods: &'static [(&'static str, Pick)],
}

const PLOTS: &[MetricPlot] = &[
    MetricPlot {
        name: "wheel_force_rms",
        title: "RMS of the wheel–rail force",
        y_label: "wheel–rail force RMS",
        unit: "kN",
        scale: 1e-3,
        power_of_ten: false,
        y_scale: Scale::Linear,
        methods: &[("", |m| m.wheel_force_rms_n)],
    },
    MetricPlot {
        name: "mesh_force_rms",
        title: "RMS of the gear mesh force",
        y_label: "mesh force RMS",
        unit: "kN",
        scale: 1e-3,
        power_of_ten: false,
        y_scale: Scale::Linear,
        methods: &[("", |m| m.mesh_force_rms_n)],
    },
    MetricPlot {
        name: "wheel_force_max",
        title: "Maximum wheel–rail force",
        y_label: "wheel–rail force max",
        unit: "kN",
        scale: 1e-3,
        power_of_ten: false,
        y_scale: Scale::Linear,
        methods: &[("", |m| m.wheel_force_max_n)],
    },
    MetricPlot {
        name: "damage_ratio",
        title: "Mean fatigue damage ratio of the motor bearing",
        y_label: "mean damage ratio per step",
        unit: "",
        scale: 1.0,
        power_of_ten: true,
        y_scale: Scale::Linear,
        methods: &[
            ("L–P", |m| m.lp.mean_damage_ratio),
            ("ISO 281", |m| m.iso.mean_damage_ratio),
        ],
    },
    MetricPlot {
        name: "life_km",
        title: "Life mileage of the motor bearing",
        y_label: "life mileage",
        unit: "km",
        scale: 1.0,
        power_of_ten: true,
        y_scale: Scale::Linear,
        methods: &[("L–P", |m| m.lp.life_km), ("ISO 281", |m| m.iso.life_km)],
    },
];

/// Draws the figures of every sweep into `dir` (the plots folder), skipping metrics without
/// data.
fn draw_figures(dir: &StagedDir, manifest: &Manifest, rows: &[Row]) -> Result<Vec<Figure>> {
    let mut figures = Vec::new();
    for sweep in &manifest.sweeps {
        let Some(xk) = &sweep.x else { continue };
        for mp in PLOTS {
            // Owned data first; the plot borrows it.
            let mut lines: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
            for (method, pick) in mp.methods {
                for c in sweep_curves(rows, sweep, *pick) {
                    let name = match (method.is_empty(), c.label.is_empty()) {
                        (true, true) => String::new(),
                        (true, false) => c.label.clone(),
                        (false, true) => method.to_string(),
                        (false, false) => format!("{method} {}", c.label),
                    };
                    let seeds = c.spread.iter().any(|s| s.n > 1);
                    let ys = |f: fn(&Spread) -> f64| -> Vec<f64> {
                        c.spread.iter().map(|s| f(s) * mp.scale).collect()
                    };
                    if seeds {
                        let base = if name.is_empty() {
                            "mean".to_string()
                        } else {
                            format!("{name} mean")
                        };
                        lines.push((base, c.x.clone(), ys(|s| s.mean)));
                        lines.push((
                            format!("{name} min over seeds").trim().to_string(),
                            c.x.clone(),
                            ys(|s| s.min),
                        ));
                        lines.push((
                            format!("{name} max over seeds").trim().to_string(),
                            c.x.clone(),
                            ys(|s| s.max),
                        ));
                    } else {
                        let label = if name.is_empty() {
                            mp.title.to_string()
                        } else {
                            name
                        };
                        lines.push((label, c.x.clone(), ys(|s| s.mean)));
                    }
                }
            }
            if lines.is_empty() || lines.iter().all(|l| l.1.len() < 2) {
                continue;
            }
            // Large or tiny numbers (damage ratios, life in km) get a power-of-ten unit.
            let peak = lines
                .iter()
                .flat_map(|l| l.2.iter())
                .fold(0.0_f64, |m, y| m.max(y.abs()));
            let e = if peak > 0.0 {
                peak.log10().floor() as i32
            } else {
                0
            };
            let y_label = if mp.power_of_ten && !(-2..=4).contains(&e) {
                let f = 10f64.powi(-e);
                for l in &mut lines {
                    l.2.iter_mut().for_each(|y| *y *= f);
                }
                format!("{}, 10{} {}", mp.y_label, superscript(e), mp.unit)
            } else {
                format!("{}, {}", mp.y_label, mp.unit)
            };
            let y_label = y_label.trim_end().to_string();
            let stem = format!("{}_{}", safe_stem(&sweep.label), mp.name);
            let title = format!(
                "{} versus {}",
                mp.title,
                axis_label(xk).split(',').next().unwrap_or(xk)
            );
            let series: Vec<Series> = lines
                .iter()
                .map(|(l, x, y)| Series { label: l, x, y })
                .collect();
            line_plot(
                &dir.path(&stem),
                &PlotSpec {
                    title: &format!("{title} — {}", manifest.study),
                    x_label: &axis_label(xk),
                    y_label: &y_label,
                    x_scale: Scale::Linear,
                    y_scale: mp.y_scale,
                    markers: &[],
                },
                &series,
            )?;
            figures.push(Figure {
                sweep: sweep.label.clone(),
                stem,
                title,
            });
        }
    }
    Ok(figures)
}

// ---------------------------------------------------------------------------------------------
// Comparison with the paper
// ---------------------------------------------------------------------------------------------

/// Mean over finished cases of a metric at (flat length, speed).
fn mean_at(rows: &[Row], flat_mm: f64, speed: f64, pick: Pick) -> Option<f64> {
    let vals: Vec<f64> = rows
        .iter()
        .filter(|r| {
            r.status == Status::Ok
                && (r.info.flat_length_mm - flat_mm).abs() < 1e-9
                && (r.info.speed_kmh - speed).abs() < 1e-9
        })
        .filter_map(|r| pick(&r.metrics))
        .collect();
    spread(&vals).map(|s| s.mean)
}

fn distinct(rows: &[Row], f: impl Fn(&CaseInfo) -> f64) -> Vec<f64> {
    let mut v: Vec<f64> = rows.iter().map(|r| f(&r.info)).collect();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    v
}

fn signed(v: f64) -> String {
    if v > 0.0 {
        format!("+{}", sig(v))
    } else {
        sig(v)
    }
}

/// Five significant digits for the report (positional from 1e-3 to 1e6).
fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if (1e-3..1e6).contains(&v.abs()) {
        let decimals = (4 - v.abs().log10().floor() as i32).max(0) as usize;
        let t = format!("{v:.decimals$}");
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        }
    } else {
        format!("{v:.4e}")
    }
}

/// Rows of the "paper beside ours" table: quantity, paper (MODEL.md §8), ours.
pub fn paper_comparison(manifest: &Manifest, rows: &[Row]) -> Vec<(String, String, String)> {
    let mut out = Vec::new();
    let comparable = manifest.keys.iter().all(|k| {
        k == "run.speed_kmh" || k == "irregularity.seed" || zero_flat(&format!("{k}=1")).is_some()
    });
    let na = "— (not in this study)".to_string();
    if !comparable {
        out.push((
            "comparison".into(),
            "flat length × speed, the rest as the paper".into(),
            "— (this study sweeps other keys too)".into(),
        ));
        return out;
    }
    let wf: Pick = |m| m.wheel_force_rms_n;
    let mf: Pick = |m| m.mesh_force_rms_n;
    let lp_d: Pick = |m| m.lp.mean_damage_ratio;
    let iso_d: Pick = |m| m.iso.mean_damage_ratio;
    let lp_l: Pick = |m| m.lp.life_km;
    let iso_l: Pick = |m| m.iso.life_km;
    let present = |flat: f64, speed: f64| {
        rows.iter().any(|r| {
            r.status == Status::Ok
                && (r.info.flat_length_mm - flat).abs() < 1e-9
                && (r.info.speed_kmh - speed).abs() < 1e-9
        })
    };
    let no_data = "— (no such results in summary.json)".to_string();
    let diff = |pick: Pick, scale: f64, unit: &str| -> String {
        if !(present(30.0, 80.0) && present(0.0, 80.0)) {
            return na.clone();
        }
        match (
            mean_at(rows, 30.0, 80.0, pick),
            mean_at(rows, 0.0, 80.0, pick),
        ) {
            (Some(a), Some(b)) => format!(
                "{} {unit} ({} → {})",
                signed((a - b) * scale),
                sig(b * scale),
                sig(a * scale)
            )
            .replace("  ", " "),
            _ => no_data.clone(),
        }
    };
    out.push((
        "RMS wheel–rail force, 30 mm flat vs healthy, 80 km/h".into(),
        "+6.45 kN".into(),
        diff(wf, 1e-3, "kN"),
    ));
    out.push((
        "RMS mesh force, 30 mm flat vs healthy, 80 km/h".into(),
        "+0.26 kN".into(),
        diff(mf, 1e-3, "kN"),
    ));
    out.push((
        "mean damage ratio, 30 mm vs healthy, 80 km/h (L–P)".into(),
        "+0.08 × 10⁻¹³".into(),
        diff(lp_d, 1.0, ""),
    ));
    out.push((
        "mean damage ratio, 30 mm vs healthy, 80 km/h (ISO 281)".into(),
        "+0.15 × 10⁻¹³".into(),
        diff(iso_d, 1.0, ""),
    ));
    // Flat length series at 80 km/h (or the only speed with several lengths).
    let speeds = distinct(rows, |i| i.speed_kmh);
    let lengths_at = |s: f64| -> Vec<f64> {
        distinct(
            &rows
                .iter()
                .filter(|r| (r.info.speed_kmh - s).abs() < 1e-9)
                .cloned()
                .collect::<Vec<_>>(),
            |i| i.flat_length_mm,
        )
    };
    let flat_speed = if lengths_at(80.0).len() > 2 {
        Some(80.0)
    } else {
        speeds.iter().copied().find(|s| lengths_at(*s).len() > 2)
    };
    let ratio = |pick: Pick, s: f64, hi: f64| -> Option<f64> {
        Some(mean_at(rows, hi, s, pick)? / mean_at(rows, 0.0, s, pick)?)
    };
    match flat_speed {
        Some(s) => {
            let lengths = lengths_at(s);
            let lmax = lengths.last().copied().unwrap_or(0.0);
            for (name, pick) in [("L–P", lp_l), ("ISO 281", iso_l)] {
                out.push((
                    format!(
                        "life mileage at {} mm / flat-free, {} km/h ({name})",
                        sig(lmax),
                        sig(s)
                    ),
                    "≈ 1/8 = 0.125 at 50 mm".into(),
                    ratio(pick, s, lmax)
                        .map(sig)
                        .unwrap_or_else(|| "— (no bearing life in summary.json)".into()),
                ));
            }
            let series = |pick: Pick, scale: f64, rel: bool| -> String {
                let base = mean_at(rows, 0.0, s, pick);
                let parts: Vec<String> = lengths
                    .iter()
                    .filter_map(|l| {
                        let v = mean_at(rows, *l, s, pick)?;
                        let shown = if rel { v / base? } else { (v - base?) * scale };
                        Some(format!(
                            "{}: {}",
                            sig(*l),
                            if rel { sig(shown) } else { signed(shown) }
                        ))
                    })
                    .collect();
                if parts.is_empty() {
                    "— (no bearing results in summary.json)".into()
                } else {
                    parts.join(", ")
                }
            };
            out.push((
                format!(
                    "mean damage ratio / flat-free vs flat length mm, {} km/h (L–P)",
                    sig(s)
                ),
                "rises with length, markedly beyond 25–30 mm".into(),
                series(lp_d, 1.0, true),
            ));
            out.push((
                format!(
                    "mean damage ratio / flat-free vs flat length mm, {} km/h (ISO 281)",
                    sig(s)
                ),
                "rises with length, markedly beyond 25–30 mm".into(),
                series(iso_d, 1.0, true),
            ));
            out.push((
                format!(
                    "RMS wheel–rail force rise (kN) vs flat length mm, {} km/h",
                    sig(s)
                ),
                "rises, more obviously beyond 25 mm".into(),
                series(wf, 1e-3, false),
            ));
        }
        None => out.push((
            "flat length 0…50 mm".into(),
            "damage rises markedly beyond 25–30 mm; life at 50 mm ≈ 1/8".into(),
            na.clone(),
        )),
    }
    // Speed series with a 30 mm flat.
    let at30: Vec<Row> = rows
        .iter()
        .filter(|r| (r.info.flat_length_mm - 30.0).abs() < 1e-9)
        .cloned()
        .collect();
    let sp = distinct(&at30, |i| i.speed_kmh);
    if sp.len() > 2 {
        let vals = |pick: Pick, scale: f64| -> Vec<(f64, f64)> {
            sp.iter()
                .filter_map(|s| Some((*s, mean_at(rows, 30.0, *s, pick)? * scale)))
                .collect()
        };
        let show = |v: &[(f64, f64)], unit: &str| -> String {
            if v.is_empty() {
                return no_data.clone();
            }
            let mono_up = v.windows(2).all(|w| w[1].1 >= w[0].1);
            let mono_down = v.windows(2).all(|w| w[1].1 <= w[0].1);
            let list = v
                .iter()
                .map(|(s, y)| format!("{} km/h: {} {unit}", sig(*s), sig(*y)))
                .collect::<Vec<_>>()
                .join(", ");
            let trend = if mono_up {
                "rises"
            } else if mono_down {
                "falls"
            } else {
                "not monotonic"
            };
            format!("{trend}: {list}")
        };
        let w = vals(wf, 1e-3);
        let spread_text = spread(&w.iter().map(|p| p.1).collect::<Vec<_>>())
            .map(|s| {
                format!(
                    " (range {:.1} % of the mean)",
                    100.0 * (s.max - s.min) / s.mean
                )
            })
            .unwrap_or_default();
        out.push((
            "RMS wheel–rail force vs speed, 30 mm flat".into(),
            "roughly stable".into(),
            format!("{}{spread_text}", show(&w, "kN")),
        ));
        out.push((
            "RMS mesh force vs speed, 30 mm flat".into(),
            "rises with speed".into(),
            show(&vals(mf, 1e-3), "kN"),
        ));
        out.push((
            "life mileage vs speed, 30 mm flat (L–P)".into(),
            "falls with speed".into(),
            show(&vals(lp_l, 1.0), "km"),
        ));
        out.push((
            "life mileage vs speed, 30 mm flat (ISO 281)".into(),
            "falls with speed".into(),
            show(&vals(iso_l, 1.0), "km"),
        ));
    } else {
        out.push((
            "speed 40…80 km/h, 30 mm flat".into(),
            "wheel–rail RMS stable, mesh force rises, life falls".into(),
            na,
        ));
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Report and outputs
// ---------------------------------------------------------------------------------------------

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn report_html(
    manifest: &Manifest,
    rows: &[Row],
    figures: &[Figure],
    plots: &StagedDir,
    note: &str,
) -> String {
    let mut h = String::new();
    let ok = rows.iter().filter(|r| r.status == Status::Ok).count();
    let failed = rows.iter().filter(|r| r.status == Status::Failed).count();
    let _ = write!(
        h,
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>locodyn study — {}</title>\
         <style>body{{font-family:sans-serif;max-width:1200px;margin:auto}}\
         table{{border-collapse:collapse;font-size:90%}}td,th{{border:1px solid #bbb;padding:3px 6px;text-align:right}}\
         th{{background:#eee}}td.l{{text-align:left}}svg{{max-width:100%;height:auto}}\
         pre{{background:#f6f6f6;padding:8px;overflow:auto}}</style></head><body>",
        esc(&manifest.study)
    );
    let _ = write!(
        h,
        "<h1>locodyn {} — study <code>{}</code></h1>",
        esc(&manifest.locodyn_version),
        esc(&manifest.study)
    );
    if !manifest.description.is_empty() {
        let _ = write!(h, "<p>{}</p>", esc(&manifest.description));
    }
    let _ = write!(
        h,
        "<p>{} cases: {ok} finished, {failed} failed, {} missing. {}</p>",
        rows.len(),
        rows.len() - ok - failed,
        esc(note)
    );
    h.push_str("<h2>The paper's values beside ours</h2><p>Paper: Guo et al. (2021), as summarised in MODEL.md §8. \
        The parameters differ from the paper's, so these are checks of behaviour, not of exact numbers. \
        Means over seeds where a point has several.</p>\
        <table><tr><th>quantity</th><th>paper</th><th>locodyn</th></tr>");
    for (q, p, o) in paper_comparison(manifest, rows) {
        let _ = write!(
            h,
            "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td></tr>",
            esc(&q),
            esc(&p),
            esc(&o)
        );
    }
    h.push_str("</table>");
    h.push_str("<h2>Figures</h2>");
    if figures.is_empty() {
        h.push_str("<p>No figures (fewer than two finished values along any sweep).</p>");
    }
    let mut current = "";
    for f in figures {
        if f.sweep != current {
            let _ = write!(h, "<h3>Sweep <code>{}</code></h3>", esc(&f.sweep));
            current = &f.sweep;
        }
        let svg =
            std::fs::read_to_string(plots.path(&format!("{}.svg", f.stem))).unwrap_or_default();
        let _ = write!(h, "<h4>{}</h4><div>{svg}</div>", esc(&f.title));
    }
    h.push_str("<h2>Cases</h2><table><tr>");
    let header = table_header(manifest);
    for c in header.iter().chain(["wall_s".to_string()].iter()) {
        let _ = write!(h, "<th>{}</th>", esc(c));
    }
    h.push_str("</tr>");
    for r in rows {
        h.push_str("<tr>");
        for (i, c) in table_cells(manifest, r).iter().enumerate() {
            let shown = c
                .parse::<f64>()
                .ok()
                .filter(|_| i >= 3 && !header[i].contains("seed") && header[i] != "vehicle_steps")
                .map(sig)
                .unwrap_or_else(|| c.clone());
            let _ = write!(h, "<td>{}</td>", esc(&shown));
        }
        let _ = write!(
            h,
            "<td>{}</td></tr>",
            r.metrics
                .wall_s
                .map(|w| format!("{w:.2}"))
                .unwrap_or_default()
        );
    }
    h.push_str("</table><p>Exact numbers: <code>study.csv</code>, <code>study.json</code>; spread over seeds per grid point: <code>points.csv</code>; wall times: <code>timing.csv</code>; each case's files: <code>cases/&lt;case&gt;/</code>.</p>");
    h.push_str("<h2>Case parameters</h2><table><tr><th>sweep</th><th>key</th><th>values</th></tr>");
    for s in &manifest.sweeps {
        for (k, v) in s.keys.iter().zip(&s.values) {
            let _ = write!(
                h,
                "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td></tr>",
                esc(&s.label),
                esc(k),
                esc(&v.join(", "))
            );
        }
    }
    h.push_str("</table>");
    let _ = write!(
        h,
        "<p>Overrides on every case: {}. Irregularity seeds: {}.</p>",
        if manifest.set.is_empty() {
            "none".to_string()
        } else {
            format!("<code>{}</code>", esc(&manifest.set.join(" ")))
        },
        match manifest.seeds {
            Some(n) => format!(
                "{n} per grid point, derived from the study seed {} ({})",
                manifest.seed, manifest.seed_mode
            ),
            None => "the base case's".into(),
        }
    );
    let _ = write!(
        h,
        "<details><summary>Base case (resolved)</summary><pre>{}</pre></details></body></html>",
        esc(&manifest.base_case)
    );
    h
}

/// Writes the study outputs of `out`: study.csv, study.json, points.csv, timing.csv, plots/
/// and report.html. The tables are pure functions of the manifest and the case folders.
pub fn write_outputs(out: &Path, manifest: &Manifest, rows: &[Row], note: &str) -> Result<()> {
    let plots = StagedDir::new(&out.join("plots"))?;
    let figures = draw_figures(&plots, manifest, rows)?;
    let html = report_html(manifest, rows, &figures, &plots, note);
    plots.commit()?;
    write_atomic(&out.join("study.csv"), &table_csv(manifest, rows)?)?;
    write_atomic(
        &out.join("study.json"),
        serde_json::to_string_pretty(&table_json(manifest, rows))?.as_bytes(),
    )?;
    write_atomic(&out.join("points.csv"), &points_csv(manifest, rows)?)?;
    write_atomic(&out.join("timing.csv"), &timing_csv(rows)?)?;
    write_atomic(&out.join("report.html"), html.as_bytes())?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Merge
// ---------------------------------------------------------------------------------------------

/// Reads the manifest of a study output folder.
pub fn read_manifest(dir: &Path) -> Result<Manifest> {
    let path = dir.join("manifest.json");
    let text = std::fs::read_to_string(&path).map_err(|e| {
        user_error(format!(
            "{}: not a study output folder (cannot read manifest.json: {e})",
            dir.display()
        ))
    })?;
    serde_json::from_str(&text)
        .map_err(|e| user_error(format!("{}: manifest.json: {e}", path.display())))
}

fn copy_dir(from: &Path, to: &Path) -> Result<()> {
    std::fs::create_dir_all(to)?;
    for e in std::fs::read_dir(from)?.flatten() {
        let p = e.path();
        let q = to.join(e.file_name());
        if p.is_dir() {
            copy_dir(&p, &q)?;
        } else {
            std::fs::copy(&p, &q).with_context(|| format!("copying {}", p.display()))?;
        }
    }
    Ok(())
}

/// Joins the output folders of the shards of one study into `out`: finished case folders are
/// copied into `out/cases/` (atomically, one by one), then the tables, plots and report of the
/// whole study are written. Returns the rows.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Vec<Row>> {
    let first = dirs
        .first()
        .ok_or_else(|| user_error("merge: give at least one study output folder"))?;
    let manifest = read_manifest(first)?;
    for d in &dirs[1..] {
        let m = read_manifest(d)?;
        if m.study != manifest.study || m.cases != manifest.cases {
            return Err(user_error(format!(
                "{} holds study `{}` ({} cases), {} holds study `{}` ({} cases) with other cases; allowed: shards of one study",
                first.display(),
                manifest.study,
                manifest.cases.len(),
                d.display(),
                m.study,
                m.cases.len()
            )));
        }
    }
    std::fs::create_dir_all(out.join("cases"))?;
    let out_canon = std::fs::canonicalize(out)?;
    for info in &manifest.cases {
        let target = case_dir(out, info);
        if finished_summary(&target, info).is_some() {
            continue;
        }
        for d in dirs {
            if std::fs::canonicalize(d).ok().as_ref() == Some(&out_canon) {
                continue;
            }
            let src = case_dir(d, info);
            if finished_summary(&src, info).is_some() {
                clean_stale(&out.join("cases"), &info.name);
                let staged = StagedDir::new(&target)?;
                copy_dir(&src, &staged.path(""))?;
                staged.commit()?;
                break;
            }
        }
    }
    write_atomic(
        &out.join("manifest.json"),
        serde_json::to_string_pretty(&manifest)?.as_bytes(),
    )?;
    let rows = collect(&manifest, &[out.to_path_buf()]);
    let note = format!(
        "Merged from {}.",
        dirs.iter()
            .map(|d| d.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    write_outputs(out, &manifest, &rows, &note)?;
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> Result<StudySpec> {
        parse_study(text, "t.toml", Path::new("."))
    }

    #[test]
    fn ranges_are_inclusive_and_tidy() {
        let s = spec("[grid]\n\"run.speed_kmh\" = { start = 40, stop = 80, step = 10 }\ndefects.0.length_mm = { start = 0.0, stop = 0.3, step = 0.1 }\n").unwrap();
        let g = &s.sweeps[0].grid;
        assert_eq!(g[0].0, "defects.0.length_mm");
        let l: Vec<f64> = g[0].1.iter().filter_map(number).collect();
        assert_eq!(l, vec![0.0, 0.1, 0.2, 0.3]);
        assert_eq!(g[1].0, "run.speed_kmh");
        assert_eq!(g[1].1.len(), 5);
        assert!(matches!(g[1].1[4], toml::Value::Integer(80)));
    }

    #[test]
    fn bad_study_keys_are_named() {
        for (text, key) in [
            ("[grid]\n\"run.sped_kmh\" = [1, 2]\n", "run.sped_kmh"),
            ("seedz = 3\n", "seedz"),
            (
                "[grid]\n\"run.speed_kmh\" = { start = 40, stop = 80, step = 0 }\n",
                "grid.run.speed_kmh.step",
            ),
            ("[grid]\n\"run.speed_kmh\" = []\n", "grid.run.speed_kmh"),
            ("[grid]\n\"run.speed_kmh\" = 80\n", "grid.run.speed_kmh"),
            ("seeds = 0\n", "seeds"),
            (
                "[[sweep]]\nlabel = \"a\"\nx = \"run.speed_kmh\"\ngrid.\"defects.0.length_mm\" = [1]\n",
                "sweep[0].x",
            ),
        ] {
            let e = spec(text).unwrap_err().to_string();
            assert!(e.contains(key), "{text:?}: {e}");
            assert_eq!(crate::exit::code_for(&spec(text).unwrap_err()), 2);
        }
    }

    #[test]
    fn zero_flat_is_healthy_and_duplicates_run_once() {
        let s = spec(
            "[[sweep]]\nlabel = \"L\"\ngrid.\"defects.0.length_mm\" = [0, 30]\n\
             [[sweep]]\nlabel = \"v\"\ngrid.\"run.speed_kmh\" = [60, 80]\n",
        )
        .unwrap();
        let plan = expand(&s, &["run.duration_s=1".into()], None).unwrap();
        assert_eq!(plan.cases.len(), 3, "80 km/h with 30 mm is in both sweeps");
        assert!(plan.cases[0].defects.is_empty());
        assert_eq!(plan.cases[1].defects[0].length_mm, 30.0);
        let m = &plan.manifest;
        assert_eq!(m.cases[0].flat_length_mm, 0.0);
        assert_eq!(m.cases[1].values["run.speed_kmh"], json!(80.0));
        assert_eq!(m.sweeps[1].cases, vec![2, 1]);
        assert_eq!(m.cases[0].wheel, 1);
    }

    #[test]
    fn paired_seeds_depend_on_the_realisation_only() {
        let s = spec("seeds = 3\nseed = 7\nset = [\"irregularity.kind=spectrum\"]\n[grid]\n\"run.speed_kmh\" = [60, 80]\n").unwrap();
        let plan = expand(&s, &[], None).unwrap();
        let seeds: Vec<u64> = plan
            .manifest
            .cases
            .iter()
            .map(|c| c.irregularity_seed)
            .collect();
        assert_eq!(seeds.len(), 6);
        assert_eq!(seeds[0..3], seeds[3..6]);
        assert_eq!(seeds[0], derive_seed(7, 0));
        assert_ne!(seeds[0], seeds[1]);
        assert_eq!(plan.manifest.cases[4].point, 1);
        // The same study expands to the same manifest.
        assert_eq!(expand(&s, &[], None).unwrap().manifest, plan.manifest);
    }

    #[test]
    fn shards_partition_the_cases() {
        let shards: Vec<Shard> = (1..=3).map(|k| Shard { k, n: 3 }).collect();
        for i in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.holds(i)).count(), 1);
        }
        assert!(Shard::parse("0/2").is_err());
        assert!(Shard::parse("3/2").is_err());
        assert_eq!(Shard::parse("2/2").unwrap(), Shard { k: 2, n: 2 });
        let env = |id: &'static str, min: &'static str| {
            move |k: &str| match k {
                "SLURM_ARRAY_TASK_ID" => Some(id.to_string()),
                "SLURM_ARRAY_TASK_COUNT" => Some("4".to_string()),
                "SLURM_ARRAY_TASK_MIN" => Some(min.to_string()),
                _ => None,
            }
        };
        assert_eq!(
            Shard::from_env(env("0", "0")).unwrap(),
            Some(Shard { k: 1, n: 4 })
        );
        assert_eq!(
            Shard::from_env(env("4", "1")).unwrap(),
            Some(Shard { k: 4, n: 4 })
        );
        assert!(Shard::from_env(env("9", "0")).is_err());
        assert_eq!(Shard::from_env(|_| None).unwrap(), None);
    }

    #[test]
    fn metrics_read_optional_gears_and_bearings() {
        let s = json!({
            "wheels": [{"id": "1", "force_n": {"rms": 1.5e5, "max": 2e5}}],
            "gears": [],
            "channels": [{"name": "gear_1_mesh_force_n", "rms": 3.0e4}],
            "bearings": [
                {"id": "1-nde", "lundberg_palmgren": {"mean_damage_ratio": 1e-14, "life_km": 9e6},
                 "iso281": {"mean_damage_ratio": 2e-14, "life_km": 8e6}},
                {"id": "1-de", "lundberg_palmgren": {"mean_damage_ratio": 3e-14, "life_km": 3e6},
                 "iso281": {"mean_damage_ratio": 4e-14, "life_km": 2e6}},
                {"id": "11", "lundberg_palmgren": {"mean_damage_ratio": 9e-14, "life_km": 1e6}}
            ],
            "performance": {"vehicle_steps": 10, "wall_s": 1.0}
        });
        let m = metrics(&s, 1);
        assert_eq!(m.wheel_force_rms_n, Some(1.5e5));
        assert_eq!(m.mesh_force_rms_n, Some(3.0e4));
        assert_eq!(m.bearing.as_deref(), Some("1-de"));
        assert_eq!(m.iso.life_km, Some(2e6));
        let g = json!({"gears": [{"id": "1", "mesh_force_n": {"rms": 5.0}}], "performance": {}});
        assert_eq!(metrics(&g, 1).mesh_force_rms_n, Some(5.0));
        assert_eq!(metrics(&g, 1).lp, Life::default());
    }

    #[test]
    fn numbers_read_back_exactly() {
        for v in [
            0.0,
            30.0,
            0.1,
            1.0 / 3.0,
            121303.52509789995,
            1.2e-14,
            5e20,
            -7.25,
        ] {
            assert_eq!(fmt_num(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(fmt_num(30.0), "30");
    }
}
