//! ParaView time series of a run: one `.vtp` per frame and a `.pvd` collection (docs/paraview.md
//! says how to view it). Each frame holds
//!
//! * every flagellum as its centre-line polyline, with the point arrays
//!   `force_density_N_per_m` (the force per length the fluid exerts on it, inertial frame),
//!   `flagellum` (its number `1..N`) and `radius_m` (the filament radius at the node), which
//!   ParaView's Tube filter turns into the filament's surface (`Vary Radius: By Absolute
//!   Scalar`); elastic flagella also carry `twist` (rad/m) and `curvature` (1/m);
//! * the head as a closed surface (polygons): the cylinder with its two caps, or the sphere
//!   or spheroid, with `flagellum = 0` and `radius_m = 0`.
//!
//! Points are inertial: `x_I = rotation x_B + translation` of the frame's pose.

use super::vtk::{cylinder_surface, spheroid_surface, write_vtp, PolyLineSet, PvdCollection};
use crate::body::{HeadShape, Robot};
use crate::dynamics::frame::Frame;
use crate::Vec3;
use std::path::Path;

/// Points per circle of the head's surface.
pub const HEAD_SEGMENTS: usize = 32;
/// Parallels of a round head's surface.
const HEAD_RINGS: usize = 15;

/// Writes `dir/<stem>_NNNNN.vtp` for every frame and `dir/<stem>.pvd` collecting them.
pub fn write_frames(dir: &Path, stem: &str, robot: &Robot, frames: &[Frame]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut collection = PvdCollection::new();
    for (index, frame) in frames.iter().enumerate() {
        let name = format!("{stem}_{index:05}.vtp");
        write_vtp(&dir.join(&name), &frame_pieces(robot, frame))?;
        collection.push(frame.time, name);
    }
    collection.write(&dir.join(format!("{stem}.pvd")))
}

/// The pieces of one frame: the flagella, then the head.
pub fn frame_pieces(robot: &Robot, frame: &Frame) -> Vec<PolyLineSet> {
    let mut pieces: Vec<PolyLineSet> = frame
        .filaments
        .iter()
        .zip(&frame.densities)
        .enumerate()
        .map(|(j, (filament, density))| flagellum_piece(frame, j, filament, density))
        .collect();
    pieces.push(head_piece(robot, frame));
    pieces
}

fn to_inertial(frame: &Frame, x: &Vec3) -> [f64; 3] {
    let p = frame.rotation * x + frame.translation;
    [p.x, p.y, p.z]
}

/// Flagellum `j` (0-based) as its centre-line with its point arrays.
fn flagellum_piece(
    frame: &Frame,
    j: usize,
    filament: &crate::geometry::Filament,
    density: &[Vec3],
) -> PolyLineSet {
    let points: Vec<[f64; 3]> = filament.nodes.iter().map(|x| to_inertial(frame, x)).collect();
    let n = points.len();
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
        .push(("flagellum".into(), vec![(j + 1) as f64; n]));
    let mut radius = filament.node_radius.clone();
    radius.resize(n, filament.node_radius.last().copied().unwrap_or(0.0));
    set.point_scalars.push(("radius_m".into(), radius));
    // Elastic flagella: `twist` (rad/m) and `curvature` (1/m) at the nodes.
    if let Some(scalars) = frame.point_scalars.get(j) {
        set.point_scalars.extend(scalars.iter().cloned());
    }
    set
}

/// The head's closed surface at the frame's pose.
fn head_piece(robot: &Robot, frame: &Frame) -> PolyLineSet {
    let c = frame.translation;
    let a = frame.rotation * Vec3::z();
    let (centre, axis) = ([c.x, c.y, c.z], [a.x, a.y, a.z]);
    let mut head = match robot.head.shape {
        HeadShape::Cylinder { radius, height } => {
            cylinder_surface(centre, axis, radius, height, HEAD_SEGMENTS)
        }
        HeadShape::Sphere { radius } => {
            spheroid_surface(centre, axis, radius, radius, HEAD_RINGS, HEAD_SEGMENTS)
        }
        HeadShape::Spheroid {
            semi_major,
            semi_minor,
        } => spheroid_surface(centre, axis, semi_major, semi_minor, HEAD_RINGS, HEAD_SEGMENTS),
    };
    let n = head.points.len();
    head.point_scalars.push(("flagellum".into(), vec![0.0; n]));
    head.point_scalars.push(("radius_m".into(), vec![0.0; n]));
    head
}
