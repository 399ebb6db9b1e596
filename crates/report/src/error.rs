//! Errors of the report, each on one line naming the file.

use std::path::Path;

/// What can go wrong drawing a plot or writing the report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// An atomic write failed (the message names the file).
    #[error("{0}")]
    Write(#[from] solar_uav_io::WriteError),
    /// A plot could not be drawn.
    #[error("{path}: cannot draw the plot: {message}")]
    Plot {
        /// The plot's file.
        path: String,
        /// The drawing backend's message.
        message: String,
    },
}

impl ReportError {
    /// An I/O error on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        ReportError::Io {
            path: path.display().to_string(),
            source,
        }
    }
}
