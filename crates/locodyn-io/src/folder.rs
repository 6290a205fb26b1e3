//! Files: atomic writes, an output directory that appears whole or not at all, CSV tables.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::error::user_error;

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        path.file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default(),
        std::process::id()
    ));
    {
        let mut f =
            fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        f.write_all(bytes)
            .and_then(|()| f.sync_all())
            .with_context(|| format!("writing {}", tmp.display()))?;
    }
    fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}

/// Name of the marker file in every folder locodyn writes (a run's results, a study, a study
/// case). Only a folder that holds it (or an empty one) may be replaced or written into.
pub const MARKER: &str = ".locodyn-result";

/// Writes the marker file into `dir`.
pub fn write_marker(dir: &Path) -> Result<()> {
    let path = dir.join(MARKER);
    fs::write(
        &path,
        format!(
            "This folder was written by locodyn {}; a later run may replace it.\n",
            locodyn::VERSION
        ),
    )
    .with_context(|| format!("writing {}", path.display()))
}

/// Whether `dir` is a folder locodyn wrote: it holds the marker file.
pub fn is_locodyn_dir(dir: &Path) -> bool {
    dir.join(MARKER).is_file()
}

/// Checks, before anything is computed, that `target` (given by `flag`, e.g. `--out`) can
/// become a locodyn result folder: absent, empty, or an earlier locodyn result (it holds the
/// marker; `also_ours` names another file that marks it, e.g. a study's `manifest.json`). A
/// regular file or a folder of the user's own is refused (exit 2): locodyn never replaces or
/// hides what it did not write. Also refuses a path whose parent is a file.
pub fn check_target(flag: &str, target: &Path, also_ours: Option<&str>) -> Result<()> {
    if target.file_name().is_none() {
        return Err(user_error(format!(
            "invalid value for `{flag}` = {}: must name a folder (not `.`, `..` or a root)",
            target.display()
        )));
    }
    match fs::symlink_metadata(target) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => {
            return Err(user_error(format!(
                "invalid value for `{flag}` = {}: cannot inspect it: {e}",
                target.display()
            )));
        }
        Ok(m) if !m.is_dir() => {
            return Err(user_error(format!(
                "invalid value for `{flag}` = {}: it is an existing file, not a folder; \
                 locodyn never replaces a file it did not write: allowed: a new or empty folder, \
                 or an earlier locodyn result folder",
                target.display()
            )));
        }
        Ok(_) => {
            let mut entries = fs::read_dir(target).map_err(|e| {
                user_error(format!(
                    "invalid value for `{flag}` = {}: cannot read the folder: {e}",
                    target.display()
                ))
            })?;
            let empty = entries.next().is_none();
            let ours =
                is_locodyn_dir(target) || also_ours.is_some_and(|f| target.join(f).is_file());
            if !empty && !ours {
                return Err(user_error(format!(
                    "invalid value for `{flag}` = {}: the folder is not empty and is not a locodyn \
                     result folder (it has no {MARKER} file); locodyn never deletes or hides what \
                     it did not write: allowed: a new or empty folder, or an earlier locodyn result \
                     folder",
                    target.display()
                )));
            }
        }
    }
    // Every existing ancestor must be a folder.
    let mut parent = target.parent();
    while let Some(p) = parent.filter(|p| !p.as_os_str().is_empty()) {
        if let Ok(m) = fs::metadata(p) {
            if !m.is_dir() {
                return Err(user_error(format!(
                    "invalid value for `{flag}` = {}: {} is a file, not a folder",
                    target.display(),
                    p.display()
                )));
            }
            break;
        }
        parent = p.parent();
    }
    Ok(())
}

/// Whether process `pid` still runs (Linux: /proc/<pid>; elsewhere every process counts as
/// running, so nothing of another run is removed).
fn process_runs(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    if cfg!(target_os = "linux") {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

/// What a killed run may have left beside `target`: `.NAME.partial-PID` staging folders and
/// `.NAME.old-PID` (or `.NAME.old`, from earlier versions) folders of a commit cut between its
/// two renames, each of a process that no longer runs. Staging folders are removed; an old
/// result is moved back into place when the target is missing (the commit never ended), and
/// removed otherwise.
pub fn recover_stale(target: &Path) -> Result<()> {
    let parent = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let Some(name) = target.file_name().map(|n| n.to_string_lossy().to_string()) else {
        return Ok(());
    };
    let Ok(entries) = fs::read_dir(parent) else {
        return Ok(());
    };
    let partial = format!(".{name}.partial-");
    let old = format!(".{name}.old");
    let mut olds = Vec::new();
    for e in entries.flatten() {
        let file = e.file_name().to_string_lossy().to_string();
        let dead = |rest: &str| rest.parse::<u32>().is_ok_and(|pid| !process_runs(pid));
        if let Some(rest) = file.strip_prefix(&partial) {
            if dead(rest) {
                let p = e.path();
                fs::remove_dir_all(&p).with_context(|| {
                    format!("removing the stale staging folder {}", p.display())
                })?;
            }
        } else if file == old {
            olds.push(e.path());
        } else if let Some(rest) = file.strip_prefix(&format!("{old}-"))
            && dead(rest)
        {
            olds.push(e.path());
        }
    }
    for p in olds {
        if !target.exists() && p.is_dir() {
            fs::rename(&p, target).with_context(|| {
                format!(
                    "moving the result of an interrupted commit {} back to {}",
                    p.display(),
                    target.display()
                )
            })?;
        } else {
            fs::remove_dir_all(&p)
                .with_context(|| format!("removing the stale old result {}", p.display()))?;
        }
    }
    Ok(())
}

/// An output directory written in a hidden staging folder beside its final place and moved
/// there only by [`StagedDir::commit`]; dropped without commit, it is removed. The staging
/// folder holds the [`MARKER`] from the start.
pub struct StagedDir {
    staging: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl StagedDir {
    /// Starts a staged directory for `target`, after cleaning what killed runs left beside it
    /// ([`recover_stale`]). A target that exists must be a locodyn folder or empty (callers
    /// check it first with [`check_target`] to report it as bad input).
    pub fn new(target: &Path) -> Result<Self> {
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        fs::create_dir_all(parent).with_context(|| format!("creating {}", parent.display()))?;
        recover_stale(target)?;
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_default();
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging)
                .with_context(|| format!("removing {}", staging.display()))?;
        }
        fs::create_dir_all(&staging).with_context(|| format!("creating {}", staging.display()))?;
        let staged = StagedDir {
            staging,
            target: target.to_path_buf(),
            committed: false,
        };
        write_marker(&staged.staging)?;
        Ok(staged)
    }

    /// Path of a file inside the staged directory.
    pub fn path(&self, name: &str) -> PathBuf {
        self.staging.join(name)
    }

    /// Moves the staged directory to its final place, replacing an older locodyn folder (or an
    /// empty one); anything else at the target is refused and left as it is. Between the two
    /// renames the old result is `.NAME.old-PID`, which the next run in that place moves back
    /// ([`recover_stale`]) if this process dies there.
    pub fn commit(mut self) -> Result<PathBuf> {
        let target = self.target.clone();
        if let Ok(m) = fs::symlink_metadata(&target) {
            let empty = m.is_dir()
                && fs::read_dir(&target)
                    .map(|mut e| e.next().is_none())
                    .unwrap_or(false);
            if !m.is_dir() || !(empty || is_locodyn_dir(&target)) {
                return Err(user_error(format!(
                    "{} appeared during the run and is not a locodyn result folder; it is left as \
                     it is, and nothing was written",
                    target.display()
                )));
            }
            let name = target
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default();
            let old = self
                .staging
                .with_file_name(format!(".{name}.old-{}", std::process::id()));
            if old.exists() {
                fs::remove_dir_all(&old).with_context(|| format!("removing {}", old.display()))?;
            }
            fs::rename(&target, &old).with_context(|| {
                format!(
                    "moving the old {} aside to {}",
                    target.display(),
                    old.display()
                )
            })?;
            if let Err(e) = fs::rename(&self.staging, &target) {
                // Put the old result back before reporting.
                let _ = fs::rename(&old, &target);
                return Err(anyhow::Error::new(e)
                    .context(format!("moving the results into {}", target.display())));
            }
            fs::remove_dir_all(&old).with_context(|| format!("removing {}", old.display()))?;
        } else {
            fs::rename(&self.staging, &target)
                .with_context(|| format!("creating {}", target.display()))?;
        }
        self.committed = true;
        Ok(target)
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

/// Writes a whole output directory atomically: `fill` writes into a [`StagedDir`] beside `out`,
/// which replaces `out` only when `fill` succeeds; on any error `out` is untouched and nothing
/// is left behind. `out` is checked first ([`check_target`]).
pub fn write_dir_atomically(out: &Path, fill: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    check_target("--out", out, None)?;
    let staged = StagedDir::new(out)?;
    fill(&staged.path(""))?;
    staged.commit()?;
    Ok(())
}

/// Writes `bytes` to `path`, naming the path in the error.
pub fn write_file(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    fs::write(path, bytes).with_context(|| format!("writing {}", path.display()))
}

/// Writes a CSV table: a header and columns of equal length (shorter columns leave blanks).
pub fn write_columns(path: &Path, header: &[String], columns: &[&[f64]]) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("creating {}", path.display()))?;
    let at = || format!("writing {}", path.display());
    w.write_record(header).with_context(at)?;
    let rows = columns.iter().map(|c| c.len()).max().unwrap_or(0);
    let mut record = vec![String::new(); columns.len()];
    for i in 0..rows {
        for (field, c) in record.iter_mut().zip(columns) {
            field.clear();
            if let Some(&v) = c.get(i) {
                crate::float_text::push_sci7(field, v);
            }
        }
        w.write_record(&record).with_context(at)?;
    }
    w.flush().with_context(at)?;
    Ok(())
}
