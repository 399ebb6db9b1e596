//! Errors of the report layer, each on one line naming the file or flag.

use std::path::Path;

/// What can go wrong writing a sweep, a plot or the report.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// The scenario (or a scenario derived from it for one case) is not valid.
    #[error("{0}")]
    Scenario(solar_uav_mission::ScenarioError),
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
    Write(String),
    /// A sweep journal that cannot be resumed.
    #[error("{path}:{line}: {message}")]
    Journal {
        /// The journal.
        path: String,
        /// 1-based line.
        line: usize,
        /// Why, and what to do.
        message: String,
    },
    /// A sweep grid that is not allowed (the message names the flag).
    #[error("{0}")]
    Grid(String),
    /// Shard CSVs that cannot be merged (the message names the file, or the missing shards).
    #[error("{0}")]
    Merge(String),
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
