//! ParaView time series of a run: one `.vtp` per frame (every flagellum as a polyline with
//! its nodal force densities on the body, the head as an outline of its shape) and a `.pvd`
//! collection.

use super::vtk::{cylinder_surface, write_vtp, PolyLineSet, PvdCollection};
use crate::body::{HeadShape, Robot};
use crate::dynamics::frame::Frame;
use crate::Vec3;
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
            // Elastic flagella: `twist` (rad/m) and `curvature` (1/m) at the nodes.
            if let Some(scalars) = frame.point_scalars.get(j) {
                set.point_scalars.extend(scalars.iter().cloned());
            }
            pieces.push(set);
        }
        let centre = frame.translation;
        let axis = frame.rotation * crate::Vec3::z();
        let mut head = match robot.head.shape {
            HeadShape::Cylinder { radius, height } => cylinder_surface(
                [centre.x, centre.y, centre.z],
                [axis.x, axis.y, axis.z],
                radius,
                height,
                24,
            ),
            HeadShape::Sphere { radius } => round_outline(radius, radius, &to_inertial),
            HeadShape::Spheroid {
                semi_major,
                semi_minor,
            } => round_outline(semi_major, semi_minor, &to_inertial),
        };
        head.point_scalars
            .push(("flagellum".into(), vec![0.0; head.points.len()]));
        pieces.push(head);
        let name = format!("{stem}_{index:05}.vtp");
        write_vtp(&dir.join(&name), &pieces)?;
        collection.push(frame.time, name);
    }
    collection.write(&dir.join(format!("{stem}.pvd")))
}

/// A spheroid's outline (semi-axis `axial` along `z_B`, `lateral` across it) as 12 meridians
/// and 5 parallels, named `"head"`, mapped by `to_inertial`.
fn round_outline(axial: f64, lateral: f64, to_inertial: &dyn Fn(&Vec3) -> [f64; 3]) -> PolyLineSet {
    let (meridians, per_line) = (12, 24);
    let mut points = Vec::new();
    let mut lines = Vec::new();
    let point = |polar: f64, azimuth: f64| {
        Vec3::new(
            lateral * polar.sin() * azimuth.cos(),
            lateral * polar.sin() * azimuth.sin(),
            axial * polar.cos(),
        )
    };
    let pi = std::f64::consts::PI;
    for m in 0..meridians {
        let azimuth = 2.0 * pi * m as f64 / meridians as f64;
        let start = points.len();
        for k in 0..=per_line {
            points.push(to_inertial(&point(pi * k as f64 / per_line as f64, azimuth)));
        }
        lines.push((start..points.len()).collect());
    }
    for p in 1..=5 {
        let polar = pi * p as f64 / 6.0;
        let start = points.len();
        for k in 0..per_line {
            points.push(to_inertial(&point(polar, 2.0 * pi * k as f64 / per_line as f64)));
        }
        lines.push((start..points.len()).chain(std::iter::once(start)).collect());
    }
    PolyLineSet::new("head", points, lines)
}
