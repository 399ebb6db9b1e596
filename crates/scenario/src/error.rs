//! Errors of a scenario. Each one names the file, the field (a dotted path
//! such as `aircraft.weight_n` or `sites[2].x_m`), the value and what is
//! allowed, on one line.

use std::fmt;

/// A scenario that cannot be used, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ScenarioError {
    /// The file (or `<built-in>`).
    pub file: String,
    /// 1-based line and column, for syntax and type errors.
    pub position: Option<(usize, usize)>,
    /// Dotted path of the field; empty for the whole document.
    pub field: String,
    /// The offending value, as written or as understood.
    pub value: Option<String>,
    /// What is wrong or what is allowed.
    pub message: String,
}

impl ScenarioError {
    /// A value outside what is allowed.
    pub fn value(
        file: &str,
        field: &str,
        value: impl fmt::Display,
        allowed: impl fmt::Display,
    ) -> Self {
        ScenarioError {
            file: file.to_string(),
            position: None,
            field: field.to_string(),
            value: Some(value.to_string()),
            message: format!("allowed: {allowed}"),
        }
    }

    /// A syntax or type error from the TOML parser at `field`.
    pub fn parse(file: &str, text: &str, field: &str, e: &toml::de::Error) -> Self {
        let position = e.span().map(|span| line_and_column(text, span.start));
        let message = e.message().trim().replace('\n', " ");
        ScenarioError {
            file: file.to_string(),
            position,
            field: field.to_string(),
            value: None,
            message,
        }
    }

    /// The same error attributed to `file`.
    pub fn in_file(mut self, file: &str) -> Self {
        self.file = file.to_string();
        self
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some((line, col)) = self.position {
            write!(f, ":{line}:{col}")?;
        }
        write!(f, ": ")?;
        if !self.field.is_empty() {
            write!(f, "{}", self.field)?;
            if let Some(v) = &self.value {
                write!(f, " = {v}")?;
            }
            write!(f, ": ")?;
        }
        write!(f, "{}", self.message)
    }
}

/// 1-based line and column of a byte offset.
fn line_and_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// A number as shown in messages: plain decimal in the usual range, scientific
/// notation when very large or very small (so that `1e300` is not printed with
/// 300 digits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown(pub f64);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_finite() && x != 0.0 && !(1e-6..1e15).contains(&x.abs()) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}

#[cfg(test)]
mod shown_tests {
    use super::Shown;

    #[test]
    fn extreme_numbers_are_shown_in_scientific_notation() {
        assert_eq!(Shown(25.0).to_string(), "25");
        assert_eq!(Shown(-0.5).to_string(), "-0.5");
        assert_eq!(Shown(1e300).to_string(), "1e300");
        assert_eq!(Shown(-1e-300).to_string(), "-1e-300");
        assert_eq!(Shown(f64::NAN).to_string(), "NaN");
        assert_eq!(Shown(f64::NEG_INFINITY).to_string(), "-inf");
        assert_eq!(Shown(0.0).to_string(), "0");
    }
}
