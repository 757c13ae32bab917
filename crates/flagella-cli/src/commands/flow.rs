//! `flagella flow [CONFIG.toml] [--out DIR] [--time T] [--points N]`: the velocity field
//! around the robot held at rest with its motors spinning, at time `T` (the flagella at the
//! phase their motors have turned to), the head a regularized Stokeslet surface: `flow.vti`
//! (ParaView: velocity and speed on a uniform grid), `flow_slice.{png,svg}` (the speed in
//! the body-frame plane `y = 0` with arrows of the in-plane velocity) and `flow.json`; a
//! `[wall]` of the config is in the solve, placed at the set-up's initial pose.

use crate::commands::run::load;
use crate::output::Report;
use flagella::io::output::OutputDir;
use flagella::studies::flow::{problem_flow, FlowField};
use flagella_plot::{heat_map, quiver_panels, Arrow, HeatMap, QuiverPanel};
use std::path::Path;

/// Runs the verb.
pub fn run(path: Option<&Path>, out: &Path, time: f64, points: usize) -> miette::Result<Report> {
    let (_, problem) = load(path)?;
    let field = problem_flow(&problem, time, points).map_err(|e| miette::miette!("{e}"))?;
    let dir = OutputDir::create(out).map_err(|e| miette::miette!("{e}"))?;
    let summary = field
        .write_data(dir.path(), time)
        .map_err(|e| miette::miette!("{e}"))?;
    write_slice(&field, &dir.path().join("flow_slice")).map_err(|e| miette::miette!("{e}"))?;
    let max_speed = field.max_speed();
    dir.commit().map_err(|e| miette::miette!("{e}"))?;
    eprintln!("wrote {}", out.display());
    let text = format!(
        "flow at t = {time} s: largest speed {max_speed:.4e} m/s on a {:?} grid",
        field.grid.dims
    );
    Ok(Report::new(summary, text))
}

/// The plane `y = 0` (nearest grid row): speed as a heat map (`flow_slice_speed`) and the
/// in-plane velocity as arrows over the flagella's outlines (`flow_slice`).
fn write_slice(field: &FlowField, stem: &Path) -> flagella_plot::Result<()> {
    let [nx, ny, nz] = field.grid.dims;
    let h = field.grid.spacing;
    let o = field.grid.origin;
    let j = ((-o.y / h).round().max(0.0) as usize).min(ny - 1);
    let at = |i: usize, k: usize| field.velocity[i + nx * (j + ny * k)];
    let mm = 1e3;
    let x: Vec<f64> = (0..nx).map(|i| mm * (o.x + h * i as f64)).collect();
    let z: Vec<f64> = (0..nz).map(|k| mm * (o.z + h * k as f64)).collect();
    let speed: Vec<Vec<f64>> = (0..nz)
        .map(|k| (0..nx).map(|i| mm * at(i, k).norm()).collect())
        .collect();
    let map = HeatMap {
        title: format!("flow speed, plane y = {:.1} mm", mm * (o.y + h * j as f64)),
        x_label: "x (mm)".into(),
        y_label: "z (mm)".into(),
        colorbar_label: "speed (mm/s)".into(),
        x,
        y: z,
        values: speed,
        ..HeatMap::default()
    };
    let speed_stem = stem.with_file_name("flow_slice_speed");
    heat_map(&map, &speed_stem)?;
    let max = (0..nz)
        .flat_map(|k| (0..nx).map(move |i| (i, k)))
        .map(|(i, k)| {
            let u = at(i, k);
            u.x.hypot(u.z)
        })
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let scale = 0.9 * mm * h / max;
    let arrows = (0..nz)
        .flat_map(|k| (0..nx).map(move |i| (i, k)))
        .map(|(i, k)| {
            let u = at(i, k);
            Arrow {
                x: mm * (o.x + h * i as f64),
                y: mm * (o.z + h * k as f64),
                dx: scale * u.x,
                dy: scale * u.z,
                emphasis: false,
            }
        })
        .collect();
    let polylines = field
        .filaments
        .iter()
        .map(|f| f.nodes.iter().map(|p| (mm * p.x, mm * p.z)).collect())
        .collect();
    let panel = QuiverPanel {
        title: format!("in-plane velocity (longest arrow {:.3e} m/s)", max),
        polylines,
        arrows,
        x_label: "x (mm)".into(),
        y_label: "z (mm)".into(),
    };
    quiver_panels(&[panel], 1, stem, (900, 1400))
}
