//! Calculator flags that are library parameters take their default and their allowed range
//! from the parameter's one definition (its [`ParamDoc`] and its struct's `Default`).

use anyhow::Result;
use locodyn::params::{ParamDoc, ParamTable, user_default_f64};
use serde::Serialize;

use crate::exit::user_error;

/// The default of `key` of table `T`, in the key's unit.
pub fn default_of<T: ParamTable + Default + Serialize>(key: &str) -> f64 {
    user_default_f64::<T>(key)
}

/// Checks a flag's value `v_key` (already in the unit of case key `key_path`) against the
/// documented range; the message names the flag, the value as given, the range and the unit.
pub fn check_flag(
    flag: &str,
    given: f64,
    v_key: f64,
    doc: &ParamDoc,
    key_path: &str,
) -> Result<()> {
    if v_key.is_finite() && doc.contains(v_key) {
        return Ok(());
    }
    Err(user_error(format!(
        "invalid {flag} = {given}: must be {} (the range of case key `{key_path}`)",
        doc.range_text()
    )))
}
