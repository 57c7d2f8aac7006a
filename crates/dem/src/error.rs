//! The errors of `dem`, typed: each carries what a user needs to fix the input — the file,
//! the key, the value and its valid range, or the file and its I/O error.

use std::path::PathBuf;

/// An error of the DEM library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A value outside its valid range (a scene key, a builder setting).
    #[error("{}{key} = {value} is outside the valid range {range}", at(path))]
    OutOfRange {
        /// The file it was read from (empty when it was not read from one).
        path: PathBuf,
        /// The key, e.g. `liquid.contact_angle_deg`.
        key: String,
        /// The value as given.
        value: String,
        /// The valid range, e.g. `[0, 90)`.
        range: String,
    },
    /// A file that cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// Any other input that cannot be used (a malformed file, a checkpoint that does not fit,
    /// a model that cannot serve), with a message that names it.
    #[error("{0}")]
    Invalid(String),
}

fn at(path: &std::path::Path) -> String {
    if path.as_os_str().is_empty() {
        String::new()
    } else {
        format!("{}: ", path.display())
    }
}

impl From<String> for Error {
    fn from(message: String) -> Self {
        Error::Invalid(message)
    }
}

impl From<&str> for Error {
    fn from(message: &str) -> Self {
        Error::Invalid(message.into())
    }
}

/// The result of a `dem` operation.
pub type Result<T> = std::result::Result<T, Error>;

/// The [`Error::Io`] of `path`, for `map_err`.
pub fn io(path: &std::path::Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.into(),
        source,
    }
}
