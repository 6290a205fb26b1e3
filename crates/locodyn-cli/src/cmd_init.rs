//! `locodyn init`: a complete, commented case file.

use std::path::PathBuf;

use anyhow::{Context, Result};
use locodyn::case::{Case, param_doc};

use crate::exit::user_error;

/// Arguments of `locodyn init`.
#[derive(Debug, clap::Args)]
pub struct InitArgs {
    /// Preset to start from: `reference` (30 mm rounded flat on wheel 1, 80 km/h) or `healthy`
    /// (no wheel defect).
    #[arg(long, default_value = "reference")]
    pub preset: String,
    /// Write the case here instead of standard output; the case is named after the file
    /// (`-o mycase.toml` gives `name = "mycase"`, so its results go to out/mycase).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Replace FILE if it exists (without it, an existing file is refused with exit 2).
    #[arg(long)]
    pub force: bool,
}

/// The case name for a file: its stem, with every character outside letters, digits, `-`,
/// `_` and `.` replaced by `_`, at most `locodyn::case::MAX_NAME_LEN` characters.
pub fn name_for_file(path: &std::path::Path) -> Option<String> {
    let stem = path.file_stem()?.to_string_lossy();
    let name: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .take(locodyn::case::MAX_NAME_LEN)
        .collect();
    (!name.is_empty()).then_some(name)
}

/// The case of a preset.
pub fn preset(name: &str) -> Result<Case> {
    match name {
        "reference" => Ok(Case::default()),
        "healthy" => {
            let mut c = Case::default();
            c.name = "healthy".into();
            c.defects.clear();
            Ok(c)
        }
        other => Err(user_error(format!(
            "unknown preset `{other}` for --preset; allowed: reference, healthy"
        ))),
    }
}

/// Renders a case as TOML with every key's description, unit, default, source and range.
pub fn commented(case: &Case) -> String {
    let defaults = Case::default();
    let body = case.to_toml_string();
    let default_body = defaults.to_toml_string();
    let default_value = |key: &str| -> Option<String> {
        let v: toml::Value = toml::from_str(&default_body).ok()?;
        let mut node = &v;
        for part in key.split('.') {
            let part = part.trim_end_matches("[]");
            node = match node {
                toml::Value::Array(a) => a.first()?.get(part)?,
                _ => node.get(part)?,
            };
        }
        Some(node.to_string())
    };
    let mut out = String::new();
    out.push_str(&format!(
        "# locodyn {} case file. Units are in the key names; SI inside.\n\
         # Every key is optional: a missing key takes the default shown in its comment.\n\
         # Run it with `locodyn run this.toml`; override a key with --set key.path=value.\n\n",
        locodyn::VERSION
    ));
    let mut table = String::new();
    let mut array = false;
    for line in body.lines() {
        let trimmed = line.trim();
        if let Some(name) = trimmed
            .strip_prefix("[[")
            .and_then(|s| s.strip_suffix("]]"))
        {
            table = name.to_string();
            array = true;
            out.push('\n');
            out.push_str(line);
            out.push('\n');
            continue;
        }
        if let Some(name) = trimmed.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
            table = name.to_string();
            array = false;
            out.push('\n');
            out.push_str(line);
            out.push('\n');
            continue;
        }
        if let Some((key, _)) = trimmed.split_once(" = ") {
            let path = if table.is_empty() {
                key.to_string()
            } else if array {
                format!("{table}[].{key}")
            } else {
                format!("{table}.{key}")
            };
            if let Some(p) = param_doc(&path) {
                out.push_str(&format!("# {} [{}]\n", p.doc.trim(), p.unit));
                let mut meta = String::new();
                if let Some(d) = default_value(&path) {
                    meta.push_str(&format!("default {d}"));
                }
                if p.has_range() {
                    meta.push_str(&format!("; allowed {}", p.range_ascii()));
                }
                if p.source != "-" {
                    meta.push_str(&format!("; source: {}", p.source));
                }
                if !meta.is_empty() {
                    out.push_str(&format!("# ({meta})\n"));
                }
            }
        }
        out.push_str(line);
        out.push('\n');
    }
    out.push_str("\n# Deprecated keys, still read (a run writes the new key to case.toml):\n");
    for (old, new) in locodyn::case::DEPRECATED_KEYS {
        out.push_str(&format!("#   {old} -> {new}\n"));
    }
    if case.defects.is_empty() {
        out.push_str(
            "\n# Wheel defects: add [[defects]] tables (wheel, kind, length_mm, depth_mm, \
             start_angle_deg, order, amplitude_mm, phase_deg).\n",
        );
    }
    out
}

/// Runs `locodyn init`.
pub fn run(args: InitArgs) -> Result<()> {
    let mut case = preset(&args.preset)?;
    if let Some(path) = &args.output {
        if path.is_dir() {
            return Err(user_error(format!(
                "invalid value for `-o` = {}: it is a folder; allowed: a case file path such as mycase.toml",
                path.display()
            )));
        }
        if path.exists() && !args.force {
            return Err(user_error(format!(
                "invalid value for `-o` = {}: the file exists; locodyn never overwrites it without \
                 --force (allowed: a new file name, or --force to replace it)",
                path.display()
            )));
        }
        if let Some(name) = name_for_file(path) {
            case.name = name;
        }
    }
    let text = commented(&case);
    // The file must parse back to the same case.
    let back = Case::from_toml_str(&text, &[]).context("generated case does not parse")?;
    debug_assert_eq!(back, case);
    match args.output {
        Some(path) => {
            crate::output::write_atomic(&path, text.as_bytes())?;
            eprintln!("wrote {}", path.display());
        }
        None => out!("{text}"),
    }
    Ok(())
}
