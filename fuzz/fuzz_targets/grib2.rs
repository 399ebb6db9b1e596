//! Fuzz target: see `solar_uav_testkit::robustness::grib2` and docs/RELIABILITY.md.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    solar_uav_testkit::robustness::grib2(data);
});
