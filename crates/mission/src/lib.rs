#![warn(missing_docs)]
//! mission
