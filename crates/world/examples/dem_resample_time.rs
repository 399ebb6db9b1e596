//! Times the resampling of an SRTM 1″ tile's size (3601 × 3601 samples, 1° × 1°
//! at 46–47° N, 10–11° E, heights of a smooth synthetic surface built in
//! memory) onto the local grid at its native spacing over the whole tile, the
//! DEM-loading step that converts every grid node's position. Prints the grid's
//! size and the best of three wall times.
//!
//! `cargo run --release -p solar-uav-world --example dem_resample_time`

use std::time::Instant;

use solar_uav_world::dem::{resample_to_local, Crs, GeoRaster, LocalGridSpec};
use solar_uav_world::geodesy::LocalFrame;

fn main() {
    let n = 3601;
    let step = 1.0 / 3600.0;
    let mut values = Vec::with_capacity(n * n);
    for row in 0..n {
        let lat = 47.0 - row as f64 * step;
        for col in 0..n {
            let lon = 10.0 + col as f64 * step;
            let h = 1500.0
                + 600.0 * (7.0 * lon).sin() * (9.0 * lat).cos()
                + 80.0 * (61.0 * lon + 43.0 * lat).sin();
            values.push(h as f32);
        }
    }
    let raster = GeoRaster {
        source: "synthetic N46E010".into(),
        crs: Crs::Wgs84Geographic,
        x0: 10.0,
        y0: 47.0,
        dx: step,
        dy: -step,
        ncols: n,
        nrows: n,
        values,
    };
    let frame = LocalFrame::new(46.5, 10.5).expect("frame");
    let mut best = f64::INFINITY;
    let mut size = (0, 0, 0.0);
    for _ in 0..3 {
        let t = Instant::now();
        let f = resample_to_local(&raster, &frame, &LocalGridSpec::default()).expect("grid");
        best = best.min(t.elapsed().as_secs_f64());
        size = (f.ncols(), f.nrows(), f.cell_size_m());
    }
    println!(
        "grid {} x {} nodes at {} m: resampled in {best:.3} s (best of 3)",
        size.0, size.1, size.2
    );
}
