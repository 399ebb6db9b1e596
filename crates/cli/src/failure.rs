//! An error of a command and the exit code it maps to: 1 for a check that
//! failed (no tour, an invalid tour), 2 for bad input or an output that
//! cannot be written (the message names the file, the field and the value).

/// An error and the exit code it maps to.
#[derive(Debug)]
pub struct Failure {
    /// Exit code.
    pub code: u8,
    /// One-line message.
    pub message: String,
}

impl Failure {
    /// Bad input: exit code 2.
    pub fn input(message: impl std::fmt::Display) -> Self {
        Failure {
            code: 2,
            message: message.to_string(),
        }
    }
    /// An I/O failure writing outputs: exit code 2 (the named path is the culprit).
    pub fn io(message: impl std::fmt::Display) -> Self {
        Failure {
            code: 2,
            message: message.to_string(),
        }
    }
}

impl From<solar_uav_scenario::ScenarioError> for Failure {
    fn from(e: solar_uav_scenario::ScenarioError) -> Self {
        Failure::input(e)
    }
}

impl From<solar_uav_io::WriteError> for Failure {
    fn from(e: solar_uav_io::WriteError) -> Self {
        Failure::io(e)
    }
}
