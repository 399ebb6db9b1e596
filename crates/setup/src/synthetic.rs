//! The synthetic range of `[terrain.synthetic]`, from the scenario's table.

use solar_uav_scenario::SyntheticTerrain;
use solar_uav_world::synthetic::{Peak, Ridge, SyntheticRange};

/// The synthetic generator's parameters from the scenario's table.
pub fn synthetic_range(s: &SyntheticTerrain) -> SyntheticRange {
    SyntheticRange {
        x_min_m: s.x_min_m,
        y_min_m: s.y_min_m,
        width_m: s.width_m,
        depth_m: s.depth_m,
        cell_size_m: s.cell_size_m,
        base_height_m: s.base_height_m,
        peaks: s
            .peaks
            .iter()
            .map(|p| Peak {
                x_m: p.x_m,
                y_m: p.y_m,
                height_m: p.height_m,
                radius_m: p.radius_m,
            })
            .collect(),
        ridges: s
            .ridges
            .iter()
            .map(|r| Ridge {
                x0_m: r.x0_m,
                y0_m: r.y0_m,
                x1_m: r.x1_m,
                y1_m: r.y1_m,
                height_m: r.height_m,
                half_width_m: r.half_width_m,
            })
            .collect(),
        noise_amplitude_m: s.noise_amplitude_m,
        noise_wavelength_m: s.noise_wavelength_m,
        seed: s.seed,
    }
}
