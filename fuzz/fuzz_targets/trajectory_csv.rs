//! Fuzz target: see `solar_uav_testkit::robustness::trajectory_csv` and docs/RELIABILITY.md.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    solar_uav_testkit::robustness::trajectory_csv(data);
});
