//! The errors of report building and writing.

use std::path::PathBuf;

/// What can go wrong while building or writing a report.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter or a field of the input has a value that is not allowed.
    #[error("invalid {name}: {message}")]
    InvalidInput {
        /// The parameter or field (`samples.q`, `trajectory.csv column qd2`, ...).
        name: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A file cannot be read, parsed or written.
    #[error("invalid file {}: {message}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// The robot model refused an input (URDF, name, joint vector).
    #[error(transparent)]
    Robot(#[from] soave_robot::Error),
    /// The motion could not be sampled.
    #[error(transparent)]
    Motion(#[from] soave_motion::Error),
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub(crate) fn input(name: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidInput {
            name: name.into(),
            message: message.into(),
        }
    }
    pub(crate) fn file(path: impl Into<PathBuf>, message: impl std::fmt::Display) -> Self {
        Self::File {
            path: path.into(),
            message: message.to_string(),
        }
    }
}
