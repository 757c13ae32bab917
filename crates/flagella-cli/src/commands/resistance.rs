//! `flagella resistance CONFIG.toml`: the grand resistance matrix as JSON on stdout.

use crate::diagnostics::{read_config, report};
use flagella::config::ResistanceConfig;
use flagella::hydro::{resistance_matrix, HydroSystem};
use serde_json::json;
use std::path::Path;

/// Runs the verb.
pub fn run(path: &Path) -> miette::Result<()> {
    let source = read_config(path)?;
    let config = ResistanceConfig::from_toml(&source).map_err(|e| report(e, path, &source))?;
    let problem = config.build().map_err(|e| report(e, path, &source))?;
    let system = HydroSystem::new(
        &problem.model,
        &problem.filaments,
        problem.viscosity,
        faer::Par::Seq,
    )
    .map_err(|e| report(e, path, &source))?;
    let k = resistance_matrix(&system, &problem.reference_point).map_err(|e| report(e, path, &source))?;
    flagella::io::finite::check("the resistance matrix", &k.matrix).map_err(|e| miette::miette!("{e}"))?;
    let rows: Vec<Vec<f64>> = (0..6)
        .map(|i| (0..6).map(|j| k.matrix[(i, j)]).collect())
        .collect();
    let scale = problem
        .filaments
        .iter()
        .map(|f| f.contour_length())
        .fold(0.0, f64::max);
    let output = json!({
        "model": problem.model.name(),
        "reference_point": [k.reference_point.x, k.reference_point.y, k.reference_point.z],
        "resistance": rows,
        "resistance_layout": "row-major 6x6; [F; T] on the body = -K [U; Omega]; rows/cols (x, y, z, rot_x, rot_y, rot_z)",
        "units": {
            "force_velocity": "N s/m",
            "force_rotation": "N s",
            "torque_rotation": "N m s",
        },
        "axial": {
            "drag_A_N_s_per_m": k.matrix[(2, 2)],
            "thrust_B_N_s": k.matrix[(2, 5)],
            "torque_D_N_m_s": k.matrix[(5, 5)],
        },
        "relative_asymmetry": k.relative_asymmetry(scale),
        "viscosity_Pa_s": problem.viscosity,
        "nodes": system.node_count(),
        "filaments": problem.filaments.len(),
        "rotlet_correction": problem.model.rotlet_correction(),
        "condition_estimate_1norm": system.condition_estimate(),
        "unknowns": system.unknowns(),
        "solver": system.solver().map(|s| s.name()),
        "gmres_iterations": system.iterations(),
        "timing_s": system.timing(),
    });
    let text = serde_json::to_string_pretty(&output).map_err(|e| miette::miette!("{e}"))?;
    crate::stdout::print(&(text + "\n"))
}
