//! One implicit time step of several elastic rods together (all flagella of a robot): the
//! backward-Euler equations of [`super::dynamics`] for every rod, with the drag of all rods
//! coupled through the hydrodynamics.
//!
//! For rods `r = 1..N` with unknowns `q_r` the step solves, for every rod,
//!
//! `M_r (q_r - q_r^n - dt v_r^n) / dt^2 + [R (q - q^n)]_r / dt + l_r + grad E_r(q_r) - f_r = 0`
//!
//! by Newton's method, where `R` is the drag matrix frozen at the start of the step and `l_r`
//! an optional lagged force:
//! * **RFT** (`rss = None`): `R` is block diagonal, each rod's banded resistive-force matrix
//!   ([`super::dynamics::RftDrag::matrix`]); each rod's Newton system is banded and solved on
//!   its own (rods do not interact).
//! * **RSS, semi-implicit** (`rss = Some(options)`): `R` is the node resistance matrix of
//!   all rods together ([`super::hydro_coupling::node_resistance`], long-range interactions
//!   between rods included) plus the rotlet drag of each edge's spin; one dense Newton system
//!   over the unknowns of all rods (`sum_r (4 n_r + 3)`).
//!
//! * **Contact** (`contact = Some(model)`): the penalty energy `E_c` of every pair of edges
//!   within reach ([`super::contact::assembly`]) joins `E = sum_r E_r + E_c`; its Hessian
//!   couples the rods (and distant parts of one rod), so while any pair interacts the Newton
//!   system is the dense one (with RFT the banded drag matrices placed in it), otherwise the
//!   banded one as without contact. Each Newton update is scaled so that no node moves by
//!   more than half the smallest rod radius ([`CONTACT_STEP_LIMIT`]): an iterate cannot jump
//!   through another rod before the penalty, evaluated at every iterate, has seen it.
//!   The (capped) update is then backtracked, `q + alpha dq` with the largest
//!   `alpha = 2^-k` that lowers the residual norm by Armijo's condition (a line search on
//!   `|r|^2`, for which a Newton update is always a descent direction): without it Newton
//!   can cycle between an open and an overlapping iterate when soft rods collide fast.
//!   With a head (`head = Some(obstacle)`, the head at its pose at the end of the step) the
//!   penalty of every free node against it ([`super::contact::head`]) joins `E_c` too; its
//!   Hessian stays in each rod's band, and the head's reaction is reported.
//!
//! The constrained unknowns (clamped first edges) take their prescribed values; the
//! generalized force the constraints exert on each rod,
//! `f_c = M a + R v + l + grad E - f` at the constrained rows, is returned with the drag of
//! every node (the force on the fluid), so that the head feels `-f_c` (a force sensor at the
//! clamp: thrust, and the motor's torque).

use super::contact::assembly::{contact_terms, ContactTerms, HeadContact};
use super::contact::head::HeadObstacle;
use super::contact::ContactModel;
use super::dynamics::RodStepper;
use super::hydro_coupling::node_resistance;
use super::rod::BANDWIDTH;
use crate::elastic::dynamics::RodState;
use crate::geometry::Filament;
use crate::hydro::linear::LuFactor;
use crate::hydro::{HydroModel, Par, RssOptions};
use crate::{Result, Vec3};
use faer::Mat;

/// What one step of the rods did.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemReport {
    /// Newton iterations.
    pub iterations: usize,
    /// Force on the fluid at each node of each rod over the step (N).
    pub fluid_forces: Vec<Vec<Vec3>>,
    /// Generalized force of the constraints on each rod (zero at the free unknowns): N at
    /// node components, N m at edge angles.
    pub constraint_forces: Vec<Vec<f64>>,
    /// Contact energy `E_c` at the end of the step (J; 0 without contact).
    pub contact_energy: f64,
    /// The head's reaction to each rod's contact with it at the end of the step: force (N)
    /// and torque about the lab origin (N m), lab frame (zero without head contact).
    pub head_contact: Vec<(Vec3, Vec3)>,
    /// The smallest rod-head surface gap among the nodes within the penalty's reach (m),
    /// `None` when no node is that close or without head contact.
    pub min_head_gap: Option<f64>,
}

/// Several rods stepped together, each with its own [`RodStepper`] (rod, constraints,
/// load, local drag, time step), coupled by RSS drag when `rss` is given.
#[derive(Debug, Clone)]
pub struct RodSystem<'a> {
    /// The rods' steppers (their `dt` must agree).
    pub steppers: Vec<RodStepper<'a>>,
    /// RSS options of the semi-implicit coupling; `None`: each rod's RFT drag.
    pub rss: Option<RssOptions>,
    /// Rod-rod contact; `None`: the rods pass through each other.
    pub contact: Option<ContactModel>,
    /// The head the rods touch (with `contact` only); `None`: no rod-head contact.
    pub head: Option<HeadObstacle>,
}

/// With contact, the largest node displacement of one Newton update in units of the
/// smallest rod radius.
pub const CONTACT_STEP_LIMIT: f64 = 0.5;

impl RodSystem<'_> {
    /// Advances every rod by one step; `prescribed[r]` lists `(unknown, value at the end of
    /// the step)` of rod `r`'s constrained unknowns that move (the motor angle).
    pub fn step(&self, states: &mut [RodState], prescribed: &[Vec<(usize, f64)>]) -> Result<SystemReport> {
        let steppers: Vec<&RodStepper> = self.steppers.iter().collect();
        let lagged: Vec<Vec<f64>> = steppers.iter().map(|s| vec![0.0; s.rod.dof()]).collect();
        newton_step(
            &steppers,
            states,
            prescribed,
            self.rss.as_ref(),
            self.contact.as_ref(),
            self.head.as_ref(),
            &lagged,
        )
    }
}

/// Offsets of each rod's unknowns in the stacked vector, and their total.
fn offsets(steppers: &[&RodStepper]) -> (Vec<usize>, usize) {
    let mut off = Vec::with_capacity(steppers.len());
    let mut total = 0;
    for s in steppers {
        off.push(total);
        total += s.rod.dof();
    }
    (off, total)
}

/// The drag matrix of all rods over the stacked unknowns: the RSS node resistance of every
/// rod's nodes (at the states' configurations) and each edge's rotlet spin drag from its
/// local matrix `locals[r]`.
pub(super) fn dense_resistance(
    steppers: &[&RodStepper],
    states: &[RodState],
    locals: &[super::BandedMatrix],
    options: &RssOptions,
) -> Result<Mat<f64>> {
    let (off, total) = offsets(steppers);
    let filaments: Vec<Filament> = steppers
        .iter()
        .zip(states)
        .map(|(s, st)| {
            let nodes = st.config.nodes();
            let r = s.rod.material.radius;
            Filament::new(nodes.clone(), vec![r; nodes.len()], vec![r; nodes.len() - 1])
        })
        .collect();
    let viscosity = steppers[0].drag.local().viscosity;
    let rn = node_resistance(&HydroModel::Rss(*options), &filaments, viscosity)?;
    // Row of the stacked unknowns of each of the 3N node components.
    let mut pos = Vec::with_capacity(rn.nrows());
    for (r, f) in filaments.iter().enumerate() {
        for i in 0..f.node_count() {
            for c in 0..3 {
                pos.push(off[r] + 4 * i + c);
            }
        }
    }
    let mut full = Mat::<f64>::zeros(total, total);
    for a in 0..rn.nrows() {
        for b in 0..rn.ncols() {
            full[(pos[a], pos[b])] = rn[(a, b)];
        }
    }
    for (r, s) in steppers.iter().enumerate() {
        for j in 0..s.rod.rest_length.len() {
            let k = 4 * j + 3;
            full[(off[r] + k, off[r] + k)] = locals[r].get(k, k);
        }
    }
    Ok(full)
}

/// The Newton iteration of one backward-Euler step of `steppers` (see the module
/// documentation), with the lagged forces `lagged[r]`.
pub(super) fn newton_step(
    steppers: &[&RodStepper],
    states: &mut [RodState],
    prescribed: &[Vec<(usize, f64)>],
    rss: Option<&RssOptions>,
    contact: Option<&ContactModel>,
    head: Option<&HeadObstacle>,
    lagged: &[Vec<f64>],
) -> Result<SystemReport> {
    let first = steppers[0];
    let dt = first.dt;
    let (off, total) = offsets(steppers);
    let locals = steppers
        .iter()
        .zip(states.iter())
        .map(|(s, st)| s.drag.local().matrix(s.rod, &st.config))
        .collect::<Result<Vec<_>>>()?;
    let dense = match rss {
        Some(options) => Some(dense_resistance(steppers, states, &locals, options)?),
        None => None,
    };
    let q_n: Vec<Vec<f64>> = states.iter().map(|s| s.config.q.clone()).collect();
    let mut q = q_n.clone();
    for (qr, p) in q.iter_mut().zip(prescribed) {
        for &(k, v) in p {
            qr[k] = v;
        }
    }
    let edge = steppers
        .iter()
        .flat_map(|s| s.rod.rest_length.iter().cloned())
        .fold(f64::INFINITY, f64::min);
    let time = states[0].time;
    let v_n: Vec<Vec<f64>> = states.iter().map(|s| s.velocity.clone()).collect();
    // Drag of the stacked increments `dq` (each rod's part).
    let drag_of = |dq: &[Vec<f64>]| -> Vec<Vec<f64>> {
        match &dense {
            Some(m) => {
                let flat: Vec<f64> = dq.iter().flatten().cloned().collect();
                let out: Vec<f64> = (0..total)
                    .map(|a| (0..total).map(|b| m[(a, b)] * flat[b]).sum())
                    .collect();
                off.iter()
                    .zip(dq)
                    .map(|(&o, d)| out[o..o + d.len()].to_vec())
                    .collect()
            }
            None => locals.iter().zip(dq).map(|(l, d)| l.mul_vec(d)).collect(),
        }
    };
    // Residual of rod `r` at unknowns `qr` (gradient `g`), drag of the increment `ddq`.
    let residual = |r: usize, qr: &[f64], g: &[f64], ddq: &[f64], k: usize| -> f64 {
        let s = steppers[r];
        let dq = qr[k] - q_n[r][k];
        s.mass[k] * (dq - dt * v_n[r][k]) / (dt * dt) + ddq[k] / dt + lagged[r][k] + g[k] - s.load[k]
    };
    let rods: Vec<&super::ElasticRod> = steppers.iter().map(|s| s.rod).collect();
    let fixed: Vec<&[bool]> = steppers.iter().map(|s| s.constraints.fixed.as_slice()).collect();
    let head = head.map(|obstacle| HeadContact {
        obstacle,
        fixed: &fixed,
    });
    let contact_at = |q: &[Vec<f64>]| contact.map(|m| contact_terms(m, &rods, q, &off, head));
    let limit = CONTACT_STEP_LIMIT
        * steppers
            .iter()
            .map(|s| s.rod.material.radius)
            .fold(f64::INFINITY, f64::min);
    // The norm of the step's residual at `q` (free unknowns), the merit of the line search.
    let residual_norm = |q: &[Vec<f64>]| -> f64 {
        let terms = contact_at(q);
        let ddq = drag_of(&increments(q, &q_n));
        let mut sum = 0.0;
        for (r, s) in steppers.iter().enumerate() {
            let (_, mut g, _) = s
                .rod
                .energy_gradient_hessian(&states[r].config.moved_to(q[r].clone()));
            if let Some(t) = &terms {
                g.iter_mut().zip(&t.gradient[r]).for_each(|(a, b)| *a += b);
            }
            for k in (0..s.rod.dof()).filter(|&k| !s.constraints.fixed[k]) {
                sum += residual(r, &q[r], &g, &ddq[r], k).powi(2);
            }
        }
        sum.sqrt()
    };
    for iteration in 1..=first.max_iterations {
        let terms = contact_at(&q);
        let mut grads = Vec::with_capacity(steppers.len());
        let mut hessians = Vec::with_capacity(steppers.len());
        for (r, s) in steppers.iter().enumerate() {
            let c = states[r].config.moved_to(q[r].clone());
            let (_, mut g, mut h) = s.rod.energy_gradient_hessian(&c);
            if let Some(t) = &terms {
                g.iter_mut().zip(&t.gradient[r]).for_each(|(a, b)| *a += b);
                for &(k, l, v) in &t.rod_hessian[r] {
                    h.add(k, l, v);
                }
            }
            grads.push(g);
            hessians.push(h);
        }
        let ddq = drag_of(&increments(&q, &q_n));
        let mut rhs: Vec<Vec<f64>> = (0..steppers.len())
            .map(|r| {
                (0..steppers[r].rod.dof())
                    .map(|k| {
                        if steppers[r].constraints.fixed[k] {
                            0.0
                        } else {
                            -residual(r, &q[r], &grads[r], &ddq[r], k)
                        }
                    })
                    .collect()
            })
            .collect();
        let residuals = rhs.clone();
        for (r, h) in hessians.iter_mut().enumerate() {
            for k in 0..steppers[r].rod.dof() {
                h.add(k, k, steppers[r].mass[k] / (dt * dt));
            }
        }
        let coupled = terms.as_ref().filter(|t| !t.hessian.is_empty());
        let local_dense = match (&dense, coupled) {
            (None, Some(_)) => Some(banded_dense(&locals, &off, total)),
            _ => None,
        };
        match dense.as_ref().or(local_dense.as_ref()) {
            Some(m) => {
                let a = dense_jacobian(steppers, m, &hessians, coupled, &off, total, dt);
                let lu = LuFactor::new(a, Par::Seq).map_err(|_| first.failure(time))?;
                let flat: Vec<f64> = rhs.iter().flatten().cloned().collect();
                let sol = lu.solve_vec(&flat);
                for (r, part) in rhs.iter_mut().enumerate() {
                    let len = part.len();
                    part.copy_from_slice(&sol[off[r]..off[r] + len]);
                }
            }
            None => {
                for (r, h) in hessians.into_iter().enumerate() {
                    let mut jac = h;
                    let n = steppers[r].rod.dof();
                    for k in 0..n {
                        for l in k.saturating_sub(BANDWIDTH)..=(k + BANDWIDTH).min(n - 1) {
                            let v = locals[r].get(k, l);
                            if v != 0.0 {
                                jac.add(k, l, v / dt);
                            }
                        }
                        if steppers[r].constraints.fixed[k] {
                            jac.fix(k);
                        }
                    }
                    jac.solve(&mut rhs[r]).map_err(|_| first.failure(time))?;
                }
            }
        }
        if contact.is_some() {
            let largest = rhs
                .iter()
                .flat_map(|d| d.iter().enumerate().filter(|(k, _)| k % 4 != 3))
                .fold(0.0f64, |m, (_, v)| m.max(v.abs()));
            if largest > limit {
                let scale = limit / largest;
                rhs.iter_mut().flatten().for_each(|v| *v *= scale);
            }
        }
        let mut step_x = 0.0f64;
        let mut step_t = 0.0f64;
        for (k, dx) in rhs.iter().flat_map(|d| d.iter().enumerate()) {
            if k % 4 == 3 {
                step_t = step_t.max(dx.abs());
            } else {
                step_x = step_x.max(dx.abs());
            }
        }
        // With contact, backtracking on the residual's norm (module doc): the penalty's stiff,
        // non-convex response otherwise lets Newton cycle between open and overlapping iterates.
        let alpha = match &terms {
            Some(_) => {
                let start = residuals.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
                line_search(&q, &rhs, start, &residual_norm)
            }
            None => 1.0,
        };
        for (qr, d) in q.iter_mut().zip(&rhs) {
            for (x, dx) in qr.iter_mut().zip(d) {
                *x += alpha * dx;
            }
        }
        if !q.iter().flatten().all(|v| v.is_finite()) {
            return Err(first.failure(time));
        }
        if step_x < first.tolerance * edge && step_t < first.tolerance {
            let terms = contact_at(&q);
            return Ok(finish(
                steppers,
                states,
                q,
                &q_n,
                Drag {
                    of: &drag_of,
                    residual: &residual,
                    lagged,
                },
                terms.as_ref(),
                iteration,
                dt,
            ));
        }
    }
    Err(first.failure(time))
}

/// Backtracking along the Newton update `dq` from `q`, whose residual norm is `start`: the
/// largest `alpha = 2^-k` (`k <= 10`) with `|r(q + alpha dq)| <= (1 - 1e-4 alpha) start`
/// (Armijo's condition on `|r|^2`, for which the Newton update is always a descent
/// direction), else the `alpha` tried with the smallest residual.
/// The step's increments `q - q_n`, rod by rod.
fn increments(q: &[Vec<f64>], q_n: &[Vec<f64>]) -> Vec<Vec<f64>> {
    q.iter()
        .zip(q_n)
        .map(|(a, b)| a.iter().zip(b).map(|(x, y)| x - y).collect())
        .collect()
}

fn line_search(q: &[Vec<f64>], dq: &[Vec<f64>], start: f64, norm: &dyn Fn(&[Vec<f64>]) -> f64) -> f64 {
    let mut alpha = 1.0;
    let mut best = (f64::INFINITY, 1.0);
    for _ in 0..=10 {
        let trial: Vec<Vec<f64>> = q
            .iter()
            .zip(dq)
            .map(|(a, d)| a.iter().zip(d).map(|(x, dx)| x + alpha * dx).collect())
            .collect();
        let value = norm(&trial);
        if value <= (1.0 - 1e-4 * alpha) * start {
            return alpha;
        }
        if value < best.0 {
            best = (value, alpha);
        }
        alpha *= 0.5;
    }
    best.1
}

/// The local (banded) drag matrices of every rod placed in one dense stacked matrix.
fn banded_dense(locals: &[super::BandedMatrix], off: &[usize], total: usize) -> Mat<f64> {
    let mut m = Mat::<f64>::zeros(total, total);
    for (l, &o) in locals.iter().zip(off) {
        let n = l.dim();
        for i in 0..n {
            for j in i.saturating_sub(BANDWIDTH)..(i + BANDWIDTH + 1).min(n) {
                m[(o + i, o + j)] = l.get(i, j);
            }
        }
    }
    m
}

/// The dense Newton matrix `M/dt^2 + R/dt + H + H_c` over the stacked unknowns (`hessians`
/// already hold `M/dt^2`), with the constrained rows and columns replaced by the identity.
fn dense_jacobian(
    steppers: &[&RodStepper],
    drag: &Mat<f64>,
    hessians: &[super::BandedMatrix],
    contact: Option<&ContactTerms>,
    off: &[usize],
    total: usize,
    dt: f64,
) -> Mat<f64> {
    let mut a = Mat::<f64>::zeros(total, total);
    for i in 0..total {
        for j in 0..total {
            a[(i, j)] = drag[(i, j)] / dt;
        }
    }
    for (r, h) in hessians.iter().enumerate() {
        let n = steppers[r].rod.dof();
        for i in 0..n {
            for j in i.saturating_sub(BANDWIDTH)..(i + BANDWIDTH + 1).min(n) {
                a[(off[r] + i, off[r] + j)] += h.get(i, j);
            }
        }
    }
    for &(i, j, v) in contact.map_or(&[][..], |t| &t.hessian) {
        a[(i, j)] += v;
    }
    for (r, s) in steppers.iter().enumerate() {
        for k in (0..s.rod.dof()).filter(|&k| s.constraints.fixed[k]) {
            let g = off[r] + k;
            for j in 0..total {
                a[(g, j)] = 0.0;
                a[(j, g)] = 0.0;
            }
            a[(g, g)] = 1.0;
        }
    }
    a
}

/// The drag of stacked increments, rod by rod.
type DragOf<'a> = &'a dyn Fn(&[Vec<f64>]) -> Vec<Vec<f64>>;
/// The residual of rod `r` at unknowns, gradient, drag of the increment, row `k`.
type Residual<'a> = &'a dyn Fn(usize, &[f64], &[f64], &[f64], usize) -> f64;

/// The step's drag, residual and lagged forces, for [`finish`].
struct Drag<'a> {
    of: DragOf<'a>,
    residual: Residual<'a>,
    lagged: &'a [Vec<f64>],
}

/// Accepts the converged unknowns `q`: new states, the drag on the fluid and the constraint
/// forces.
fn finish(
    steppers: &[&RodStepper],
    states: &mut [RodState],
    q: Vec<Vec<f64>>,
    q_n: &[Vec<f64>],
    drag: Drag,
    contact: Option<&ContactTerms>,
    iterations: usize,
    dt: f64,
) -> SystemReport {
    let Drag {
        of: drag_of,
        residual,
        lagged,
    } = drag;
    let dq: Vec<Vec<f64>> = q
        .iter()
        .zip(q_n)
        .map(|(a, b)| a.iter().zip(b).map(|(x, y)| x - y).collect())
        .collect();
    let ddq = drag_of(&dq);
    let mut fluid_forces = Vec::with_capacity(steppers.len());
    let mut constraint_forces = Vec::with_capacity(steppers.len());
    for (r, s) in steppers.iter().enumerate() {
        let config = states[r].config.moved_to(q[r].clone());
        let (_, mut g, _) = s.rod.energy_gradient_hessian(&config);
        if let Some(t) = contact {
            g.iter_mut().zip(&t.gradient[r]).for_each(|(a, b)| *a += b);
        }
        constraint_forces.push(
            (0..s.rod.dof())
                .map(|k| {
                    if s.constraints.fixed[k] {
                        residual(r, &q[r], &g, &ddq[r], k)
                    } else {
                        0.0
                    }
                })
                .collect(),
        );
        fluid_forces.push(
            (0..=s.rod.rest_length.len())
                .map(|i| Vec3::from_fn(|c, _| (ddq[r][4 * i + c]) / dt + lagged[r][4 * i + c]))
                .collect(),
        );
        let state = &mut states[r];
        state.velocity = dq[r].iter().map(|d| d / dt).collect();
        state.config = config;
        state.time += dt;
    }
    SystemReport {
        iterations,
        fluid_forces,
        constraint_forces,
        contact_energy: contact.map_or(0.0, |t| t.energy),
        head_contact: contact.map_or_else(
            || vec![(Vec3::zeros(), Vec3::zeros()); steppers.len()],
            |t| t.head_load.clone(),
        ),
        min_head_gap: contact.and_then(|t| t.min_head_gap),
    }
}
