//! ESRI ASCII grids as DEMs in a stated CRS: the same format
//! `solar-uav terrain` writes ([`crate::esri_ascii`]), with `cellsize` in
//! the CRS's units (degrees for EPSG:4326, metres for UTM). The format has
//! no CRS of its own (a `.prj` file beside it usually says it), so the
//! scenario states it (`terrain.crs`). NODATA cells are voids.

use std::path::Path;

use super::{Crs, DemError, GeoRaster, MAX_DEM_SAMPLES};
use crate::error::WorldError;
use crate::esri_ascii::{read_esri_ascii_grid, EsriReadOptions};

/// Reads an ESRI ASCII grid whose coordinates are in `crs`.
pub fn read_esri_dem(path: &Path, crs: Crs) -> Result<GeoRaster, DemError> {
    let file = path.display().to_string();
    let io = |source| DemError::Io {
        file: file.clone(),
        source,
    };
    let f = std::fs::File::open(path).map_err(io)?;
    let len = f.metadata().map_err(io)?.len();
    let g = read_esri_ascii_grid(
        f,
        &EsriReadOptions {
            allow_nodata: true,
            max_nodes: MAX_DEM_SAMPLES,
            byte_len: Some(len),
        },
    )
    .map_err(|e| match e {
        WorldError::GridTooLarge { ncols, nrows, .. } => DemError::TooLarge {
            file: file.clone(),
            ncols,
            nrows,
            budget: MAX_DEM_SAMPLES,
        },
        WorldError::Io(source) => DemError::Io {
            file: file.clone(),
            source,
        },
        other => DemError::Format {
            file: file.clone(),
            position: "ESRI ASCII grid".into(),
            message: other.to_string(),
        },
    })?;
    // Our raster's row 0 is the first row of the file: the northernmost.
    let mut values = Vec::with_capacity(g.heights.len());
    for row in (0..g.nrows).rev() {
        values.extend_from_slice(&g.heights[row * g.ncols..(row + 1) * g.ncols]);
    }
    if let Crs::Wgs84Geographic = crs {
        let north = g.y0 + (g.nrows - 1) as f64 * g.cell_size;
        let east = g.x0 + (g.ncols - 1) as f64 * g.cell_size;
        if g.y0 < -90.0 || north > 90.0 || g.x0 < -180.0 || east > 360.0 {
            return Err(DemError::NoGeoreference {
                file,
                message: format!(
                    "cell centres span longitude {}..{east}, latitude {}..{north}: not degrees of EPSG:4326; allowed: the grid's real CRS in terrain.crs",
                    g.x0, g.y0
                ),
            });
        }
    }
    Ok(GeoRaster {
        source: file,
        crs,
        x0: g.x0,
        y0: g.y0 + (g.nrows - 1) as f64 * g.cell_size,
        dx: g.cell_size,
        dy: -g.cell_size,
        ncols: g.ncols,
        nrows: g.nrows,
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geographic_grid_with_nodata() {
        let d = std::env::temp_dir().join(format!("solar-uav-esri-dem-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("g.asc");
        std::fs::write(
            &p,
            "ncols 3\nnrows 2\nxllcorner 10.995\nyllcorner 46.995\ncellsize 0.01\nNODATA_value -9999\n1 2 3\n4 -9999 6\n",
        )
        .unwrap();
        let r = read_esri_dem(&p, Crs::Wgs84Geographic).unwrap();
        assert!((r.x0 - 11.0).abs() < 1e-12 && (r.y0 - 47.01).abs() < 1e-12);
        assert_eq!(r.values[..3], [1.0, 2.0, 3.0]);
        assert!(r.values[4].is_nan());
        // Absurd header, tiny file: refused before allocating.
        std::fs::write(
            &p,
            "ncols 1000000000\nnrows 1000000000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n",
        )
        .unwrap();
        assert!(matches!(
            read_esri_dem(&p, Crs::Wgs84Geographic).unwrap_err(),
            DemError::TooLarge { .. }
        ));
        std::fs::write(
            &p,
            "ncols 1000\nnrows 1000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n",
        )
        .unwrap();
        let e = read_esri_dem(&p, Crs::Wgs84Geographic).unwrap_err();
        assert!(e.to_string().contains("truncated"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
