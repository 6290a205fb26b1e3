//! The one place where studies look up the documentation of case keys (whether a key path
//! exists, its unit). Everything else about cases goes through `Case::from_toml_str` and
//! `Case::to_toml_string`.

/// What the case documentation says about a key path (as in `--set`, array items by index).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyDoc {
    /// A documented parameter with its unit (`-` for dimensionless values and text).
    Param {
        /// Unit as in the key name.
        unit: &'static str,
    },
    /// A table or list that holds documented parameters (e.g. `defects.0`).
    Table,
    /// Not a case key.
    Unknown,
}

/// Normalises a key path for the parameter table: `defects.0.length_mm` → `defects[].length_mm`.
pub fn doc_key(key: &str) -> String {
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

/// The documentation of a case key path: the adapter over [`crate::case::param_doc`] and
/// [`crate::case::is_case_key`] (the parameter tables' own documentation).
pub fn case_key_doc(key: &str) -> KeyDoc {
    let k = doc_key(key);
    if let Some(p) = crate::case::param_doc(&k) {
        return KeyDoc::Param { unit: p.unit };
    }
    if crate::case::is_case_key(&k) {
        KeyDoc::Table
    } else {
        KeyDoc::Unknown
    }
}

/// Whether `key` addresses a case key (a documented parameter, or a table/list that holds some).
pub fn is_case_key(key: &str) -> bool {
    case_key_doc(key) != KeyDoc::Unknown
}

/// Unit of a documented case key, if it has one (not `-`).
pub fn key_unit(key: &str) -> Option<&'static str> {
    match case_key_doc(key) {
        KeyDoc::Param { unit } if unit != "-" => Some(unit),
        _ => None,
    }
}
