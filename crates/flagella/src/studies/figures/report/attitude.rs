//! The report's section about the flexible robot's attitude map (`attitude_map`): the map of
//! the steady pitch beside the rigid robot's, and how it compares with the rigid robot's four
//! modes (which survive, where flexibility changes the pitch, where the rods touch).

use super::verdicts;
use crate::studies::figures::attitude_map::{AttitudeMap, AttitudeMapRow, SETTLED_DEG, SETTLED_RELATIVE};
use crate::studies::figures::checks::Check;
use std::fmt::Write as _;

fn cell_words(r: &AttitudeMapRow) -> String {
    format!("({}, {}) rad/s", r.omega1_rad_s, r.omega2_rad_s)
}

pub(super) fn section(f: &AttitudeMap, checks: &[Check]) -> String {
    let q = &f.request;
    let s = f.summary();
    let n = q.grid;
    let mut r = String::from("## The flexible robot's attitude map (`attitude_map`)\n\n");
    let _ = writeln!(
        r,
        "Beyond the paper (its future work: flexible flagella). The paper's robot on its pivot with flexible \
         flagella (discrete elastic rods, E = {:.1e} Pa, density 1000 kg/m^3, rod-rod contact on; \
         `examples/flexible_robot.toml`), resistive-force drag (Gray & Hancock), {} mm segments, dt = {} s, {} s \
         per cell started at the rigid robot's steady pitch of the cell (what remains is the flagella's own \
         effect, not the pitch's slow rise from zero), initial phases (0, pi), over a {n} x {n} grid of the two motor speeds in [-{}, {}] \
         rad/s. Flexible: the mean pitch over the last {:.3} s (the common period of the grid's speeds); rigid: \
         the analytic steady pitch `m g r_m sin(beta) = <tau>` of rigid flagella of the same cell ({} phases). \
         Entries are flexible / rigid steady pitch (deg); `*` the rods came within a tenth of a filament radius, \
         `~` the pitch moved by more than {SETTLED_DEG} deg + {:.0} % over the last window.\n",
        q.youngs_modulus,
        q.segment_length * 1e3,
        q.dt,
        q.duration,
        q.omega_max,
        q.omega_max,
        q.window(),
        q.phase_samples,
        100.0 * SETTLED_RELATIVE
    );
    let omegas = q.omegas();
    r.push_str("| omega2 \\ omega1 (rad/s) |");
    for w in &omegas {
        let _ = write!(r, " {w:.2} |");
    }
    r.push_str("\n|---|");
    r.push_str(&"---|".repeat(n));
    r.push('\n');
    for i2 in (0..n).rev() {
        let _ = write!(r, "| **{:.2}** |", omegas[i2]);
        for i1 in 0..n {
            let Some(c) = f.at(i1, i2) else { continue };
            let marks = format!(
                "{}{}",
                if f.touched(c) { "*" } else { "" },
                if c.settled == 0 { "~" } else { "" }
            );
            let _ = write!(
                r,
                " {:.2} / {:.2}{marks} |",
                c.pitch_flexible_deg, c.pitch_rigid_deg
            );
        }
        r.push('\n');
    }
    r.push('\n');
    let corner = |mode: u8| s.corners.iter().find(|c| c.mode == mode);
    let mut p = String::new();
    if let (Some(m1), Some(m2)) = (corner(1), corner(2)) {
        let kept = m1.pitch_flexible_deg > 0.0 && m2.pitch_flexible_deg < 0.0;
        let full = f
            .rows
            .iter()
            .find(|c| c.rigid_mode == 1 && c.omega1_rad_s == q.omega_max && c.omega2_rad_s == -q.omega_max);
        let drift = match full {
            Some(c) if c.settled == 0 => format!(
                ", still drifting at {:.3} deg/s at the end of the run (the flexible robot relaxes more slowly \
                 than the rigid one: its plateau lies beyond the end-of-run pitch, on the side of the drift)",
                c.pitch_rate_deg_s
            ),
            _ => String::new(),
        };
        let _ = write!(
            p,
            "Against the rigid robot's four modes (paper Fig. 4; on the pivot the robot can only pitch): the \
             turning modes 1 (omega1 > 0 > omega2, left turn) and 2 (its mirror) {} with flexible flagella: at full \
             counter-rotation the flexible robot holds {:.2} and {:.2} deg after {} s against the rigid plateau \
             {:.2} and {:.2} deg ({:.0} % of it){drift}. ",
            if kept { "survive" } else { "do not survive" },
            m1.pitch_flexible_deg,
            m2.pitch_flexible_deg,
            q.duration,
            m1.pitch_rigid_deg,
            m2.pitch_rigid_deg,
            100.0 * m1.pitch_flexible_deg / m1.pitch_rigid_deg
        );
    }
    if let (Some(m3), Some(m4)) = (corner(3), corner(4)) {
        let kept = m3.thrust_flexible_n > 0.0 && m4.thrust_flexible_n < 0.0;
        let _ = write!(
            p,
            "Modes 3 and 4 (both motors the same way: up and down when free) hold the pitch at zero on the whole \
             diagonal (largest |pitch| {:.1e} deg) and {} their thrust: {:.3e} and {:.3e} N on the head against \
             the rigid {:.3e} and {:.3e} N. ",
            s.diagonal_pitch_deg,
            if kept { "keep the direction of" } else { "lose the direction of" },
            m3.thrust_flexible_n,
            m4.thrust_flexible_n,
            m3.thrust_rigid_n,
            m4.thrust_rigid_n
        );
    }
    let changed = f
        .rows
        .iter()
        .filter(|c| c.pitch_rigid_deg.abs() > 0.5)
        .max_by(|a, b| {
            let d = |c: &AttitudeMapRow| (c.pitch_flexible_deg / c.pitch_rigid_deg - 1.0).abs();
            d(a).total_cmp(&d(b))
        });
    if let Some(c) = changed {
        let _ = write!(
            p,
            "At the end of the run flexibility changes the pitch most at {} ({:.2} against {:.2} deg, {:+.0} %); ",
            cell_words(c),
            c.pitch_flexible_deg,
            c.pitch_rigid_deg,
            100.0 * (c.pitch_flexible_deg / c.pitch_rigid_deg - 1.0)
        );
    }
    let touching: Vec<String> = f.rows.iter().filter(|c| f.touched(c)).map(cell_words).collect();
    let _ = write!(
        p,
        "the rods {} (smallest gap over the map {:.3e} m, {:.2} filament radii){}; {} of {} cells bundled, {} did \
         not settle.\n\n",
        if touching.is_empty() {
            "never touch".to_string()
        } else {
            let cells = if touching.len() == 1 { "cell" } else { "cells" };
            format!("touch in {} {cells}: {}", touching.len(), touching.join(", "))
        },
        s.smallest_gap_m,
        s.smallest_gap_m / f.filament_radius,
        if touching.is_empty() {
            ""
        } else {
            ", contact keeping them apart"
        },
        s.bundled_cells,
        f.rows.len(),
        s.unsettled_cells
    );
    r.push_str(&p);
    verdicts(&mut r, checks);
    r
}
