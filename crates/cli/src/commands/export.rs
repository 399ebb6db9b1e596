//! `solar-uav export DIR/METHOD`: a planned tour for a ground station.

use std::path::PathBuf;

use clap::Args;
use solar_uav_io::write_atomically;

use crate::Failure;

/// Arguments of `solar-uav export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// A tour folder written by `solar-uav plan`, e.g. out/shortened (its parent holds summary.json).
    pub tour: PathBuf,
    /// plan (QGroundControl .plan), waypoints (QGC WPL 110), kml, geojson, or all.
    #[arg(long, default_value = "all")]
    pub format: String,
    /// Output file (one format only; default: DIR/ALG/tour.plan, tour.waypoints, tour.kml, tour.geojson).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `solar-uav export DIR/ALG --format FMT`: writes the tour for a ground station.
pub fn export(args: ExportArgs) -> Result<(), Failure> {
    use solar_uav_io::export::{tour_export_from_dir, write_exports, ExportFormat};
    let formats: Vec<ExportFormat> = if args.format == "all" {
        ExportFormat::ALL.to_vec()
    } else {
        vec![ExportFormat::parse(&args.format).ok_or_else(|| {
            Failure::input(format!(
                "--format {:?}: allowed: plan, waypoints, kml, geojson or all",
                args.format
            ))
        })?]
    };
    if args.out.is_some() && formats.len() != 1 {
        return Err(Failure::input(
            "--out FILE: allowed only with one --format (plan, waypoints, kml or geojson)",
        ));
    }
    let tour = tour_export_from_dir(&args.tour).map_err(Failure::input)?;
    let written = match &args.out {
        Some(path) => {
            let f = formats[0];
            write_atomically(path, |w| f.write(w, &tour)).map_err(Failure::io)?;
            vec![path.clone()]
        }
        None => write_exports(&args.tour, &tour, &formats).map_err(Failure::io)?,
    };
    for p in written {
        eprintln!(
            "wrote {} ({} waypoints from {} samples, at most {:.1} m from the flown path)",
            p.display(),
            tour.waypoints.len(),
            tour.samples,
            tour.max_deviation_m
        );
    }
    Ok(())
}
