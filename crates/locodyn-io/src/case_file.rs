//! Case and profile files: a case file with `--set`-style overrides, and a measured
//! irregularity profile, read with errors that name the file, the line and what was expected.

use std::path::{Path, PathBuf};

use anyhow::Result;
use locodyn::case::{Case, IrregularityKind};
use locodyn::simulation::ExternalInputs;

use crate::error::user_error;

/// Reads a case file (or, with `None`, the built-in reference case) with overrides
/// `key.path=value`; returns the case and the folder relative paths in it start from.
/// Deprecated keys are read; `Case::deprecations` lists them for the caller to show.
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
    Ok((case, base))
}

/// The inputs a case reads from files: the measured irregularity profile of
/// `irregularity.file` (relative to `base_dir`) when `irregularity.kind = "measured"`.
pub fn external_inputs(case: &Case, base_dir: &Path) -> Result<ExternalInputs> {
    let mut inputs = ExternalInputs::default();
    if case.irregularity.kind == IrregularityKind::Measured {
        inputs.measured_profile = Some(read_profile(&base_dir.join(&case.irregularity.file))?);
    }
    Ok(inputs)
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
