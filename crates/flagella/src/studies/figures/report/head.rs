//! The report's section about the head and the tank wall in the Stokes solve
//! (`head_wall_drag`): the predicted head drag factors beside the paper's fitted ones, and how
//! head and wall change the loads and the dynamics.

use super::verdicts;
use crate::studies::figures::checks::Check;
use crate::studies::figures::head_wall::{FactorRow, HeadWallDrag, OMEGA};
use std::fmt::Write as _;

/// `a / b - 1` in per cent.
fn change(a: f64, b: f64) -> f64 {
    100.0 * (a / b - 1.0)
}

fn place(r: &FactorRow) -> String {
    if r.gap_m.is_finite() {
        format!("{}, gap {:.1} mm", r.surroundings, r.gap_m * 1e3)
    } else {
        "free fluid".to_string()
    }
}

pub(super) fn section(f: &HeadWallDrag, checks: &[Check]) -> String {
    let q = &f.request;
    let mut r = String::from("## The head and the tank wall in the Stokes solve (`head_wall_drag`)\n\n");
    let _ = writeln!(
        r,
        "Paper: the head drag is Stokes' law with two prefactors, \"-C_t 6 pi mu r_h x'\" and \"-C_r 8 pi d_r^3 \
         omega\" (d_r = h, mu restored), \"determined by drop and rotation test\": C_t = {}, C_r = {}. Ours: the \
         head as a capped-cylinder regularized Stokeslet surface ({} force cells per quarter circumference) in \
         one solve with the flagella at their initial phases, and a no-slip wall by regularized images: a tank \
         floor normal to the axis a gap beyond the flagella tips, or a side wall parallel to the axis a gap from \
         the robot's side (the paper's tank, 45 cm wide, puts its side walls about 200 mm from a centred robot). \
         The head's factors are its share of the robot's resistance (the robot's less the flagella's in the \
         same surroundings) about its centre over the paper's formulas: C_t = K / (6 pi mu r_h), C_r = K / (8 \
         pi mu h^3). Thrust: the z_B force on the fluid of flagellum 1 spinning alone at {OMEGA} rad/s (the rest \
         held); turnover torque: the y_B torque of the pair counter-rotating.\n",
        f.fitted.0, f.fitted.1, q.resolution
    );
    r.push_str(
        "| surroundings | head C_t axial | head C_t lateral | head C_r tumble | head C_r spin | robot C_t axial | \
         robot C_r tumble | thrust (N) | without head (N) | turnover torque (N m) | without head (N m) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let _ = writeln!(
        r,
        "| **paper (fitted, whole robot)** | {0} | {0} | {1} | {1} | - | - | - | - | - | - |",
        f.fitted.0, f.fitted.1
    );
    let a = f.head_alone;
    let _ = writeln!(
        r,
        "| head alone, free fluid | {:.3} | {:.3} | {:.3} | {:.3} | - | - | - | - | - | - |",
        a[0], a[1], a[2], a[3]
    );
    for row in &f.factors {
        let _ = writeln!(
            r,
            "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.4e} | {:.4e} | {:.4e} | {:.4e} |",
            place(row),
            row.head_c_t_axial,
            row.head_c_t_lateral,
            row.head_c_r_tumble,
            row.head_c_r_spin,
            row.robot_c_t_axial,
            row.robot_c_r_tumble,
            row.thrust_n,
            row.thrust_without_head_n,
            row.turnover_torque_n_m,
            row.turnover_torque_without_head_n_m
        );
    }
    let _ = writeln!(
        r,
        "\nResolution: from {} to {} force cells per quarter circumference the free factors (head alone and in \
         the robot) change by at most {:.2} %.\n",
        q.coarse_resolution,
        q.resolution,
        100.0 * f.resolution_change()
    );
    if let Some(free) = f.free() {
        let _ = writeln!(
            r,
            "- The predicted head is {:.1} times below the fitted C_t and {:.1} times below the fitted C_r (in the \
             robot, free); even the whole robot held rigid reaches C_t = {:.3}, C_r = {:.3}. The fitted factors \
             absorb the flagella's drag and the tank, as docs/model.md suspects.\n\
             - The head changes flagellum 1's thrust by {:+.0} % and the turnover torque by {:+.0} % (free fluid): \
             the flow the helices pump along their axes drags on the head.\n",
            f.fitted.0 / free.head_c_t_axial,
            f.fitted.1 / free.head_c_r_tumble,
            free.robot_c_t_axial,
            free.robot_c_r_tumble,
            change(free.thrust_n, free.thrust_without_head_n),
            change(free.turnover_torque_n_m, free.turnover_torque_without_head_n_m)
        );
    }
    let _ = writeln!(
        r,
        "Dynamics (run configs; pivot: period averages over {} phases, counter-rotating at ({OMEGA}, -{OMEGA}) \
         rad/s, the steady pitch m g r_m sin(beta) = <tau/c>/<1/c>, near the wall iterated {} times at the pitch \
         itself; the free swimmer co-rotating with phases 0 and pi, its speed the overdamped one at the start \
         pose averaged over {} phases; the floor {:.1} mm beyond the tips). The first row is the paper's model (the fitted drag):\n",
        q.phases,
        q.wall_iterations,
        q.free_phases,
        q.dynamics_gap * 1e3
    );
    r.push_str(
        "| head | coupling | surroundings | thrust <F_z> of flagellum 1 (N) | turnover torque <T_y> (N m) | \
         damping c (N m s) | steady pitch (deg) | free speed (mm/s) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for d in &f.dynamics {
        let _ = writeln!(
            r,
            "| {} | {} | {} | {:.4e} | {:.4e} | {:.4e} | {:.2} | {:.3} |",
            d.head,
            d.coupling,
            d.surroundings,
            d.thrust_n,
            d.turnover_torque_n_m,
            d.damping_n_m_s,
            d.steady_pitch_deg,
            d.free_speed_mm_s
        );
    }
    if let [paper, surface, floor] = f.dynamics.as_slice() {
        let _ = writeln!(
            r,
            "\n- The surface head (coupled) against the paper's model: turnover torque {:+.0} %, steady pitch \
             {:.2} to {:.2} deg, free speed {:.2} to {:.2} mm/s. The floor: turnover torque {:+.0} %, damping \
             {:+.0} %, steady pitch {:.2} deg, free speed {:.2} mm/s.\n",
            change(surface.turnover_torque_n_m, paper.turnover_torque_n_m),
            paper.steady_pitch_deg,
            surface.steady_pitch_deg,
            paper.free_speed_mm_s,
            surface.free_speed_mm_s,
            change(floor.turnover_torque_n_m, surface.turnover_torque_n_m),
            change(floor.damping_n_m_s, surface.damping_n_m_s),
            floor.steady_pitch_deg,
            floor.free_speed_mm_s
        );
    }
    verdicts(&mut r, checks);
    r
}
