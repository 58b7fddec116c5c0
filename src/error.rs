//! Errors are values: every failure a user can cause (bad XML, missing file, wrong bi4 type,
//! unknown option) becomes an [`Error`] whose message names the file and the fault.

use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: malformed XML: {msg}")]
    Xml { path: PathBuf, msg: String },
    #[error("{path}: {msg}")]
    Case { path: PathBuf, msg: String },
    #[error("{path}: invalid bi4 file: {msg}")]
    Bi4 { path: PathBuf, msg: String },
    #[error("{0}")]
    Run(String),
}

pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Error::Io {
            path: path.to_path_buf(),
            source,
        }
    }
    pub fn case(path: &Path, msg: impl Into<String>) -> Self {
        Error::Case {
            path: path.to_path_buf(),
            msg: msg.into(),
        }
    }
    pub fn bi4(path: &Path, msg: impl Into<String>) -> Self {
        Error::Bi4 {
            path: path.to_path_buf(),
            msg: msg.into(),
        }
    }
}
