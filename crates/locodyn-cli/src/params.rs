//! Calculator flags that are library parameters take their default and their allowed range
//! from the parameter's one definition (its [`ParamDoc`] and its struct's `Default`).

use locodyn::params::{ParamTable, user_default_f64};
use serde::Serialize;

use crate::exit::user_error;

/// The default of `key` of table `T`, in the key's unit.
pub fn default_of<T: ParamTable + Default + Serialize>(key: &str) -> f64 {
    user_default_f64::<T>(key)
}

/// The flag of a calculator input field: `dw_mm` → `--dw-mm`.
pub fn flag_of(field: &str) -> String {
    format!("--{}", field.replace('_', "-"))
}

/// The field names of a calculator input `T` (and of its nested tables), from its serialised
/// default.
fn fields_of<T: Serialize + Default>() -> Vec<String> {
    fn walk(v: &serde_json::Value, out: &mut Vec<String>) {
        if let serde_json::Value::Object(map) = v {
            for (k, child) in map {
                out.push(k.clone());
                walk(child, out);
            }
        }
    }
    let mut out = Vec::new();
    walk(
        &serde_json::to_value(T::default()).unwrap_or_default(),
        &mut out,
    );
    out
}

/// A calculator's input error worded in its flags (exit status 2): the key and every
/// backticked field of `T` in the reason become flags (`` `dw_mm` `` → `--dw-mm`); other
/// backticked names (case keys) stay. Other errors pass through with their own status.
pub fn flag_error<T: Serialize + Default>(err: locodyn::Error) -> anyhow::Error {
    match err {
        locodyn::Error::InvalidInput { key, value, reason } => {
            let fields = fields_of::<T>();
            let mut reason = reason;
            for f in &fields {
                reason = reason.replace(&format!("`{f}`"), &flag_of(f));
            }
            let name = if fields.contains(&key) {
                flag_of(&key)
            } else {
                format!("`{key}`")
            };
            user_error(format!("invalid {name} = {value}: {reason}"))
        }
        other => anyhow::Error::new(other),
    }
}
