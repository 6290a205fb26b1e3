//! Exit status of the command line: 0 success, 2 bad input, 3 numerical failure, 1 anything else.

use std::fmt;

/// Bad arguments or a bad case that the library did not catch itself (exit status 2).
#[derive(Debug)]
pub struct UserError(pub String);

impl fmt::Display for UserError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UserError {}

/// Shorthand: an [`anyhow::Error`] that exits with status 2.
pub fn user_error(message: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(UserError(message.into()))
}

/// Exit status for an error: 2 for bad input, 3 for a numerical failure, 1 otherwise.
pub fn code_for(err: &anyhow::Error) -> i32 {
    for cause in err.chain() {
        if cause.downcast_ref::<UserError>().is_some() {
            return 2;
        }
        if let Some(lib) = cause.downcast_ref::<locodyn::Error>() {
            return match lib {
                locodyn::Error::Numerical { .. } => 3,
                locodyn::Error::InvalidInput { .. } | locodyn::Error::Parse(_) => 2,
                locodyn::Error::Output(_) => 4,
            };
        }
    }
    1
}
