//! Parsers of numeric option values whose refusal says what is allowed, in
//! the words of the option (clap's own would say "invalid digit found in
//! string"). Range checks that depend on the scenario stay with the
//! scenario's checks, so that their messages name its fields.

use solar_uav_scenario::limits::MAX_SAMPLES_PER_TREE;

/// `--k`: samples per tree, a whole number; 0 and values above the largest K
/// reach the scenario's check of `planner.k`.
pub fn samples_per_tree(text: &str) -> Result<u64, String> {
    text.trim().parse::<u64>().map_err(|_| {
        format!("allowed: a whole number of samples per tree from 1 to {MAX_SAMPLES_PER_TREE}")
    })
}

/// `--seed`: a whole number from 0 to 2⁶⁴ − 1.
pub fn seed(text: &str) -> Result<u64, String> {
    text.trim()
        .parse::<u64>()
        .map_err(|_| format!("allowed: a whole number from 0 to {}", u64::MAX))
}

/// A count of at least 1 (`--threads`, `--step-min`): refused below 1 by the
/// command, here only if not a whole number.
pub fn count(text: &str) -> Result<usize, String> {
    text.trim()
        .parse::<usize>()
        .map_err(|_| "allowed: a whole number, 1 or more".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_and_non_numbers_are_refused_with_what_is_allowed() {
        assert_eq!(samples_per_tree("5000"), Ok(5000));
        assert_eq!(samples_per_tree("0"), Ok(0));
        assert!(samples_per_tree("-5")
            .unwrap_err()
            .contains("from 1 to 10000000"));
        assert!(samples_per_tree("many")
            .unwrap_err()
            .starts_with("allowed:"));
        assert_eq!(seed("7"), Ok(7));
        assert!(seed("-1")
            .unwrap_err()
            .contains("from 0 to 18446744073709551615"));
        assert_eq!(count("2"), Ok(2));
        assert!(count("-2").unwrap_err().contains("1 or more"));
    }
}
