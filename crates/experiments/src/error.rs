//! Errors of the experiments, each on one line naming the file or flag.

use std::path::Path;

/// What can go wrong running, resuming or merging a sweep.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The scenario (or a scenario derived from it for one case) is not valid.
    #[error("{0}")]
    Scenario(#[from] solar_uav_scenario::ScenarioError),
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
}

impl ExperimentError {
    /// An I/O error on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        ExperimentError::Io {
            path: path.display().to_string(),
            source,
        }
    }
}
