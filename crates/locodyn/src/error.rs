//! Error type of the library.

use thiserror::Error;

/// Result alias of the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in the library, worded for people.
#[derive(Debug, Error)]
pub enum Error {
    /// A case value is outside its allowed range or inconsistent with another one.
    #[error("invalid value for `{key}` = {value}: {reason}")]
    InvalidInput {
        /// Key path in the case file, e.g. `track.sleeper_spacing_m`.
        key: String,
        /// The offending value as written.
        value: String,
        /// What is allowed, with the unit.
        reason: String,
    },
    /// The case text could not be parsed (syntax error, unknown key, wrong type).
    #[error("{0}")]
    Parse(String),
    /// The numerical integration failed; the message says where, when and what to change.
    #[error("numerical failure at t = {time_s:.6} s: {what}. {advice}")]
    Numerical {
        /// Simulated time of the failure, s.
        time_s: f64,
        /// What was detected.
        what: String,
        /// What to change.
        advice: String,
    },
    /// The run was stopped from outside (its stop flag was raised, e.g. by Ctrl-C).
    #[error("run interrupted at t = {time_s:.6} s")]
    Interrupted {
        /// Simulated time when the run stopped, s.
        time_s: f64,
    },
    /// A sample sink (a writer of time histories supplied by the caller) failed; the message
    /// names what was written and why (e.g. the path and the OS error).
    #[error("{0}")]
    Output(String),
}

impl Error {
    /// Shorthand for [`Error::InvalidInput`].
    pub fn invalid(
        key: impl Into<String>,
        value: impl ToString,
        reason: impl Into<String>,
    ) -> Self {
        Error::InvalidInput {
            key: key.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}
