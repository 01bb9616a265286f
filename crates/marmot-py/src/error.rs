//! The one error of the layer: a message as the command line prints it
//! after `error: `, located where the input allows.

use marmot::input::Located;

/// What is wrong with an input, in the words of the command line.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct Error(pub String);

impl From<Located> for Error {
    fn from(e: Located) -> Error {
        Error(e.to_string())
    }
}

impl From<anyhow::Error> for Error {
    /// With its chain of causes, as `marmot` prints it (`{:#}`).
    fn from(e: anyhow::Error) -> Error {
        Error(format!("{e:#}"))
    }
}
