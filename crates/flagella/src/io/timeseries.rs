//! The time series of a run as a [`Table`] (`timeseries.csv`): one row per recorded step,
//! columns named with their units; per-flagellum columns carry the flagellum's number
//! `i = 1..N` (`omega{i}_rad_s`, `f{i}x_N`, `t{i}x_N_m`). Forces and torques are those
//! exerted on the body by each flagellum, body frame; torques are about the pivot (pivot),
//! or the COG (free, clamped). docs/outputs.md lists every column; elastic flagella add
//! their tips `tip{i}_x_m, tip{i}_y_m, tip{i}_z_m` (lab frame, docs/elastic.md).

use super::table::{vector_columns, Table};
use crate::dynamics::clamped::ClampedRun;
use crate::dynamics::free::FreeRun;
use crate::dynamics::pivot::PivotRun;
use crate::Vec3;

/// `omega1_rad_s`, ... for `n` flagella.
fn rate_columns(n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("omega{i}_rad_s")).collect()
}

/// `f1x_N, f1y_N, f1z_N, f2x_N, ...` then `t1x_N_m, ...` for `n` flagella.
fn load_columns(n: usize) -> Vec<String> {
    let mut header: Vec<String> = (1..=n)
        .flat_map(|i| vector_columns(&format!("f{i}"), "N"))
        .collect();
    header.extend((1..=n).flat_map(|i| vector_columns(&format!("t{i}"), "N_m")));
    header
}

/// Appends the forces then the torques of every flagellum.
fn push_loads(row: &mut Vec<f64>, force: &[Vec3], torque: &[Vec3]) {
    for v in force.iter().chain(torque) {
        row.extend(v.iter());
    }
}

/// `tip1_x_m, tip1_y_m, tip1_z_m, tip2_x_m, ...` for `n` elastic flagella (lab frame).
fn tip_columns(n: usize) -> Vec<String> {
    (1..=n)
        .flat_map(|i| vector_columns(&format!("tip{i}_"), "m"))
        .collect()
}

/// `position_x_m, .., q_w, q_x, q_y, q_z`: the pose of a free body.
pub fn pose_columns() -> Vec<String> {
    let mut header = vector_columns("position_", "m");
    header.extend(["q_w", "q_x", "q_y", "q_z"].iter().map(|s| s.to_string()));
    header
}

/// The values of [`pose_columns`] for `state`.
pub fn pose_values(state: &crate::dynamics::free::FreeState) -> Vec<f64> {
    let q = state.orientation.quaternion();
    let mut row: Vec<f64> = state.position.iter().copied().collect();
    row.extend([q.w, q.i, q.j, q.k]);
    row
}

/// The number of flagella of the first sample's rates.
fn count(first: Option<usize>) -> usize {
    first.unwrap_or(0)
}

/// Pivot runs: time, pitch, pitch rate, rates, per-flagellum loads about the pivot, the
/// total torque (its `y` part includes the coupled model's resistance to the pitch rate),
/// the paper's approximate torque and the damping.
pub fn pivot(run: &PivotRun) -> Table {
    let n = count(run.samples.first().map(|s| s.omega.len()));
    let mut header: Vec<String> = ["time_s", "pitch_rad", "pitch_deg", "pitch_rate_rad_s"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    header.extend(rate_columns(n));
    header.extend(load_columns(n));
    header.extend(vector_columns("torque_", "N_m"));
    header.extend(["torque_approx_y_N_m".to_string(), "damping_N_m_s".to_string()]);
    header.extend(tip_columns(run.samples.first().map_or(0, |s| s.tips.len())));
    let rods = run.samples.first().is_some_and(|s| s.min_gap.is_some());
    header.extend(rod_pair_columns(rods));
    let mut table = Table::new(header);
    for s in &run.samples {
        let total = s.torque.iter().fold(Vec3::zeros(), |a, t| a + t);
        let mut row = vec![s.time, s.beta, s.beta.to_degrees(), s.rate];
        row.extend(&s.omega);
        push_loads(&mut row, &s.force, &s.torque);
        row.extend([total.x, s.torque_y, total.z, s.torque_approx_y, s.damping]);
        s.tips.iter().for_each(|t| row.extend(t.iter()));
        push_rod_pair(&mut row, rods, s.min_gap, &s.tips);
        table.push(row);
    }
    table
}

/// Free runs: time, position, orientation quaternion, body-frame velocities, the axis,
/// tilt, rates, per-flagellum loads about the COG and the total torque (elastic flagella:
/// the tips, and with two or more rods the gap and tip separation).
pub fn free(run: &FreeRun) -> Table {
    let n = count(run.samples.first().map(|s| s.omega.len()));
    let mut header: Vec<String> = vec!["time_s".into()];
    header.extend(pose_columns());
    header.extend(vector_columns("velocity_body_", "m_s"));
    header.extend(vector_columns("angular_velocity_body_", "rad_s"));
    header.extend(vector_columns("axis_", "dimensionless"));
    header.push("tilt_rad".into());
    header.extend(rate_columns(n));
    header.extend(load_columns(n));
    header.extend(vector_columns("torque_", "N_m"));
    header.extend(tip_columns(run.samples.first().map_or(0, |s| s.tips.len())));
    let rods = run.samples.first().is_some_and(|s| s.min_gap.is_some());
    header.extend(rod_pair_columns(rods));
    let mut table = Table::new(header);
    for s in &run.samples {
        let mut row = vec![s.time];
        row.extend(pose_values(&s.state));
        row.extend(s.state.velocity.iter());
        row.extend(s.state.angular_velocity.iter());
        row.extend(s.state.axis().iter());
        row.push(s.state.tilt());
        row.extend(&s.omega);
        push_loads(&mut row, &s.force, &s.torque);
        row.extend(s.torque.iter().fold(Vec3::zeros(), |a, t| a + t).iter());
        s.tips.iter().for_each(|t| row.extend(t.iter()));
        push_rod_pair(&mut row, rods, s.min_gap, &s.tips);
        table.push(row);
    }
    table
}

/// Clamped runs: time, rates, per-flagellum loads about the COG, the total force and torque.
pub fn clamped(run: &ClampedRun) -> Table {
    let n = count(run.samples.first().map(|s| s.omega.len()));
    let mut header: Vec<String> = vec!["time_s".into()];
    header.extend(rate_columns(n));
    header.extend(load_columns(n));
    header.extend(vector_columns("force_", "N"));
    header.extend(vector_columns("torque_", "N_m"));
    header.extend(tip_columns(run.samples.first().map_or(0, |s| s.tips.len())));
    let rods = run.samples.first().is_some_and(|s| s.min_gap.is_some());
    header.extend(rod_pair_columns(rods));
    let mut table = Table::new(header);
    for s in &run.samples {
        let mut row = vec![s.time];
        row.extend(&s.omega);
        push_loads(&mut row, &s.force, &s.torque);
        row.extend(s.force.iter().fold(Vec3::zeros(), |a, f| a + f).iter());
        row.extend(s.torque.iter().fold(Vec3::zeros(), |a, t| a + t).iter());
        s.tips.iter().for_each(|t| row.extend(t.iter()));
        push_rod_pair(&mut row, rods, s.min_gap, &s.tips);
        table.push(row);
    }
    table
}

/// Elastic runs with two or more rods: `min_gap_m` (the smallest surface gap between two
/// rods; negative: overlap) and `tip_separation_m` (between the tips of flagella 1 and 2).
fn rod_pair_columns(rods: bool) -> Vec<String> {
    if rods {
        vec!["min_gap_m".into(), "tip_separation_m".into()]
    } else {
        Vec::new()
    }
}

fn push_rod_pair(row: &mut Vec<f64>, rods: bool, min_gap: Option<f64>, tips: &[Vec3]) {
    if rods {
        row.push(min_gap.unwrap_or(f64::NAN));
        row.push(crate::dynamics::summary::tip_separation(tips).unwrap_or(f64::NAN));
    }
}
