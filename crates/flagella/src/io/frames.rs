//! ParaView time series of a run: one `.vtp` per frame (both flagella as polylines with their
//! nodal force densities on the body, the head as a cylinder) and a `.pvd` collection.

use super::vtk::{cylinder_surface, write_vtp, PolyLineSet, PvdCollection};
use crate::body::Robot;
use crate::dynamics::pivot::Frame;
use std::path::Path;

/// Writes `dir/<stem>_NNNNN.vtp` for every frame and `dir/<stem>.pvd` collecting them.
pub fn write_frames(dir: &Path, stem: &str, robot: &Robot, frames: &[Frame]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut collection = PvdCollection::new();
    for (index, frame) in frames.iter().enumerate() {
        let to_inertial = |x: &crate::Vec3| {
            let p = frame.rotation * x + frame.translation;
            [p.x, p.y, p.z]
        };
        let mut pieces = Vec::new();
        for (j, (filament, density)) in frame.filaments.iter().zip(&frame.densities).enumerate() {
            let points: Vec<[f64; 3]> = filament.nodes.iter().map(to_inertial).collect();
            let mut set = PolyLineSet::polyline(format!("flagellum {}", j + 1), points);
            // Force density exerted by the fluid on the flagellum (N/m), inertial frame.
            let on_body: Vec<[f64; 3]> = density
                .iter()
                .map(|f| {
                    let v = frame.rotation * (-f);
                    [v.x, v.y, v.z]
                })
                .collect();
            set.point_vectors.push(("force_density_N_per_m".into(), on_body));
            set.point_scalars
                .push(("flagellum".into(), vec![(j + 1) as f64; filament.nodes.len()]));
            pieces.push(set);
        }
        let centre = frame.translation;
        let axis = frame.rotation * crate::Vec3::z();
        let mut head = cylinder_surface(
            [centre.x, centre.y, centre.z],
            [axis.x, axis.y, axis.z],
            robot.head.radius,
            robot.head.height,
            24,
        );
        head.point_scalars
            .push(("flagellum".into(), vec![0.0; head.points.len()]));
        pieces.push(head);
        let name = format!("{stem}_{index:05}.vtp");
        write_vtp(&dir.join(&name), &pieces)?;
        collection.push(frame.time, name);
    }
    collection.write(&dir.join(format!("{stem}.pvd")))
}
