//! The two-helix problem of the NumPy/SciPy peer benchmark (`numpy_rss.py`, "what a
//! typical researcher would write": dense assembly + LU), solved by `flagella` with the
//! same nodes, so that the two run times compare one solve of the same linear system.
//!
//! Geometry (the peer's `paper_problem`): two right-handed helices `R = 6.36 mm`,
//! `lambda = 31.8 mm`, axial length 95.4 mm, `r0 = 1.58 mm`, `eps = 1.031 r0`, axes along
//! `z` at `x = -+11 mm`, `N/2` nodes each equally spaced in the helix parameter (hence in
//! arclength); viscosity 1 Pa s; helix 1 spins at +1 rad/s and helix 2 at -1 rad/s about
//! their own axes. One solve is assembly + factorisation (dense LU or the preconditioner) +
//! the solve for that one right-hand side, as the peer times it.
//!
//! ```sh
//! cargo run --release -p flagella --example peer_problem -- 64 256 1024 2048 [--solver auto] [--threads 1] [--repeats 5]
//! ```
//!
//! One JSON object per size on stdout: the best of `--repeats` wall-clock times (s) and
//! its phases, the solver, the GMRES iterations and the axial force and torque of helix 1
//! on the fluid (`F1z_N`, `T1z_N_m`, about its axis point at `z = 0`), which match the
//! peer's `F1z`, `T1z` (its sign convention: force exerted on the fluid).
//! `tools/compare_numpy_peer.py` runs both and prints the ratios.

use flagella::geometry::Filament;
use flagella::hydro::solver::SolverChoice;
use flagella::hydro::{HydroModel, HydroSystem, Regularization, RssOptions};
use flagella::Vec3;
use std::time::Instant;

const HELIX_RADIUS: f64 = 6.36e-3;
const PITCH: f64 = 31.8e-3;
const AXIAL_LENGTH: f64 = 95.4e-3;
const FILAMENT_RADIUS: f64 = 1.58e-3;
const EPSILON_FACTOR: f64 = 1.031;
const SPACING: f64 = 0.022;

/// The peer's `helix_nodes(R, pitch, axial_len, n, +1, center)`.
fn helix_nodes(nodes: usize, center_x: f64) -> Vec<Vec3> {
    let turns_angle = 2.0 * std::f64::consts::PI * AXIAL_LENGTH / PITCH;
    (0..nodes)
        .map(|k| {
            let t = turns_angle * k as f64 / (nodes - 1) as f64;
            Vec3::new(
                HELIX_RADIUS * t.cos() + center_x,
                HELIX_RADIUS * t.sin(),
                PITCH * t / (2.0 * std::f64::consts::PI),
            )
        })
        .collect()
}

fn parse_args() -> Result<(Vec<usize>, SolverChoice, usize, usize), String> {
    let mut sizes = Vec::new();
    let (mut solver, mut threads, mut repeats) = (SolverChoice::Auto, 1, 5);
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match arg.as_str() {
            "--solver" => {
                solver = match value("--solver")?.as_str() {
                    "auto" => SolverChoice::Auto,
                    "dense" => SolverChoice::Dense,
                    "iterative" => SolverChoice::Iterative,
                    "fast" => SolverChoice::Fast,
                    other => return Err(format!("--solver {other}: one of auto, dense, iterative, fast")),
                }
            }
            "--threads" => {
                threads = value("--threads")?
                    .parse()
                    .map_err(|e| format!("--threads: {e}"))?
            }
            "--repeats" => {
                repeats = value("--repeats")?
                    .parse()
                    .map_err(|e| format!("--repeats: {e}"))?
            }
            n => sizes.push(n.parse().map_err(|e| format!("size {n}: {e}"))?),
        }
    }
    if sizes.is_empty() {
        sizes = vec![64, 256, 1024, 2048];
    }
    if let Some(n) = sizes.iter().find(|&&n| n < 8) {
        return Err(format!("size {n}: at least 8 nodes (4 per helix)"));
    }
    if threads == 0 || repeats == 0 {
        return Err("--threads and --repeats must be at least 1".into());
    }
    Ok((sizes, solver, threads, repeats))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (sizes, solver, threads, repeats) = parse_args()?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    // The factorisations use the threads asked for (faer's parallel LU, bit-identical to the
    // sequential one).
    let par = if threads > 1 {
        faer::Par::rayon(threads)
    } else {
        faer::Par::Seq
    };
    for total in sizes {
        let per_helix = total / 2;
        let centers = [-SPACING / 2.0, SPACING / 2.0];
        let filaments: Vec<Filament> = centers
            .iter()
            .map(|&x| {
                let nodes = helix_nodes(per_helix, x);
                let segments = nodes.len() - 1;
                Filament::new(
                    nodes,
                    vec![FILAMENT_RADIUS; per_helix],
                    vec![FILAMENT_RADIUS; segments],
                )
            })
            .collect();
        let model = HydroModel::Rss(RssOptions {
            regularization: Regularization::RadiusFactor(EPSILON_FACTOR),
            // The peer estimates no condition number: neither does this timing.
            check_condition: false,
            solver,
            ..RssOptions::default()
        });
        let spins = [1.0, -1.0];
        let velocities: Vec<Vec<Vec3>> = filaments
            .iter()
            .zip(centers.iter().zip(spins))
            .map(|(f, (&x, spin))| {
                let axis_point = Vec3::new(x, 0.0, 0.0);
                let omega = Vec3::new(0.0, 0.0, spin);
                f.nodes.iter().map(|p| omega.cross(&(p - axis_point))).collect()
            })
            .collect();
        let mut best: Option<(f64, serde_json::Value)> = None;
        for _ in 0..repeats {
            let (elapsed, record) = pool.install(|| -> flagella::Result<(f64, serde_json::Value)> {
                let start = Instant::now();
                let system = HydroSystem::new(&model, &filaments, 1.0, par)?;
                let density = system.force_densities(&velocities)?;
                let elapsed = start.elapsed().as_secs_f64();
                let axis_point = Vec3::new(centers[0], 0.0, 0.0);
                let (force, torque) = system.filament_totals(0, &density[0], &axis_point, &Vec3::zeros());
                let record = serde_json::json!({
                    "nodes": system.node_count(),
                    "unknowns": system.unknowns(),
                    "solver": system.solver().map(|s| s.name()),
                    "gmres_iterations": system.iterations(),
                    "threads": threads,
                    "total_s": elapsed,
                    "timing_s": system.timing(),
                    "F1z_N": force.z,
                    "T1z_N_m": torque.z,
                });
                Ok((elapsed, record))
            })?;
            if best.as_ref().is_none_or(|(t, _)| elapsed < *t) {
                best = Some((elapsed, record));
            }
        }
        if let Some((_, record)) = best {
            println!("{record}");
        }
    }
    Ok(())
}
