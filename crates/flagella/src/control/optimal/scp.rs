//! The sequential-convex-programming iteration of the trajectory optimiser
//! ([`super::trajectory`]): the decision variables, the residual linearised by forward
//! differences, the convex QP under the motor limits and a trust region (solved by Clarabel,
//! [`super::qp`]), and the ratio test that accepts or shrinks the step (Nocedal & Wright,
//! "Numerical Optimization", ch. 4 and 18).

use super::qp::{upper_csc_of, QuadraticProgram, Row};
use super::trajectory::{energy, propagate, residual, step, PlanRequest, PlanSettings};
use crate::{Result, Vec3};
use nalgebra::{DMatrix, DVector, UnitQuaternion};

/// The SCP problem at one horizon.
pub(super) struct Scp<'a> {
    pub(super) request: &'a PlanRequest<'a>,
    pub(super) settings: PlanSettings,
    pub(super) knots: usize,
    pub(super) h: f64,
    /// Energy normalisation (J).
    pub(super) energy_scale: f64,
}

impl Scp<'_> {
    pub(super) fn n(&self) -> usize {
        self.request.start_rates.len()
    }

    pub(super) fn w_max(&self) -> f64 {
        self.request.limits.max_spin_rate
    }

    /// Knot rates from the normalised variables `x` (knots 1..K).
    pub(super) fn rates(&self, x: &DVector<f64>) -> Vec<Vec<f64>> {
        let n = self.n();
        let mut r = vec![self.request.start_rates.clone()];
        for k in 0..self.knots {
            r.push((0..n).map(|j| x[k * n + j] * self.w_max()).collect());
        }
        r
    }

    pub(super) fn variables(&self, rates: &[Vec<f64>]) -> DVector<f64> {
        let n = self.n();
        DVector::from_iterator(
            n * self.knots,
            rates[1..=self.knots]
                .iter()
                .flat_map(|r| r.iter().map(|w| (w / self.w_max()).clamp(-1.0, 1.0))),
        )
    }

    /// Normalised energy `E / E_ref` as `1/2 x^T H x + g^T x + c`: (H, g).
    pub(super) fn energy_quadratic(&self) -> (DMatrix<f64>, DVector<f64>) {
        let n = self.n();
        let m = n * self.knots;
        let p = &self.request.model.power * (self.w_max() * self.w_max() / self.energy_scale);
        let mut hess = DMatrix::zeros(m, m);
        let mut grad = DVector::zeros(m);
        let c = self.h / 3.0;
        let u0 = DVector::from_iterator(n, self.request.start_rates.iter().map(|w| w / self.w_max()));
        for k in 0..self.knots {
            // Interval k joins knot k (variable block k - 1, or the fixed start) and k + 1.
            let b = k * n;
            for r in 0..n {
                for s in 0..n {
                    hess[(b + r, b + s)] += 2.0 * c * p[(r, s)];
                }
            }
            if k == 0 {
                let pg = &p * &u0;
                for r in 0..n {
                    grad[r] += c * pg[r];
                }
            } else {
                let a = (k - 1) * n;
                for r in 0..n {
                    for s in 0..n {
                        hess[(a + r, a + s)] += 2.0 * c * p[(r, s)];
                        hess[(a + r, b + s)] += c * p[(r, s)];
                        hess[(b + r, a + s)] += c * p[(r, s)];
                    }
                }
            }
        }
        (hess, grad)
    }

    pub(super) fn evaluate(&self, x: &DVector<f64>) -> (Vec<UnitQuaternion<f64>>, [f64; 6], f64) {
        let rates = self.rates(x);
        let q = propagate(
            self.request.model,
            self.request.start,
            &rates,
            self.h,
            self.settings.substeps,
        );
        let r = residual(self.request, q.last().unwrap(), rates.last().unwrap());
        let e = energy(self.request.model, &rates, self.h);
        (q, r, e)
    }

    /// Jacobian of the residual (6 x nK) by the chain rule over the intervals: each step's
    /// sensitivities to the body-frame attitude error `eps` (`q exp(eps)`) and to its two
    /// knots by forward differences, then `lambda_K = dr/deps_K`,
    /// `lambda_k = lambda_{k+1} Phi_k` backwards.
    pub(super) fn jacobian(&self, x: &DVector<f64>, q: &[UnitQuaternion<f64>], r: &[f64; 6]) -> DMatrix<f64> {
        let n = self.n();
        let model = self.request.model;
        let sub = self.settings.substeps;
        let eta = 1e-7;
        let du = 1e-6;
        let rates = self.rates(x);
        let k_max = self.knots;
        let error_of = |reference: &UnitQuaternion<f64>, perturbed: &UnitQuaternion<f64>| -> Vec3 {
            (reference.inverse() * perturbed).scaled_axis()
        };
        // Residual sensitivities at the end: to eps_K and to the last knot.
        let q_t = q[k_max];
        let last = &rates[k_max];
        let mut c = DMatrix::zeros(6, 3);
        for i in 0..3 {
            let qp = q_t * UnitQuaternion::from_scaled_axis(Vec3::ith(i, eta));
            let rp = residual(self.request, &qp, last);
            for row in 0..6 {
                c[(row, i)] = (rp[row] - r[row]) / eta;
            }
        }
        let mut jac = DMatrix::zeros(6, x.len());
        for j in 0..n {
            let mut lp = last.clone();
            lp[j] += du * self.w_max();
            let rp = residual(self.request, &q_t, &lp);
            for row in 0..6 {
                jac[(row, (k_max - 1) * n + j)] += (rp[row] - r[row]) / du;
            }
        }
        let mut lambda = c;
        for k in (0..k_max).rev() {
            let base = q[k + 1];
            // Knot sensitivities of the step k -> k + 1.
            for (knot, slot) in [(k, 0usize), (k + 1, 1)] {
                if knot == 0 {
                    continue;
                }
                for j in 0..n {
                    let (mut a, mut b) = (rates[k].clone(), rates[k + 1].clone());
                    if slot == 0 {
                        a[j] += du * self.w_max();
                    } else {
                        b[j] += du * self.w_max();
                    }
                    let e = error_of(&base, &step(model, q[k], &a, &b, self.h, sub)) / du;
                    let col = lambda.clone() * e;
                    for row in 0..6 {
                        jac[(row, (knot - 1) * n + j)] += col[row];
                    }
                }
            }
            // Phi_k.
            let mut phi = DMatrix::zeros(3, 3);
            for i in 0..3 {
                let qp = q[k] * UnitQuaternion::from_scaled_axis(Vec3::ith(i, eta));
                let e = error_of(&base, &step(model, qp, &rates[k], &rates[k + 1], self.h, sub)) / eta;
                for row in 0..3 {
                    phi[(row, i)] = e[row];
                }
            }
            lambda *= phi;
        }
        jac
    }

    pub(super) fn constraints(&self) -> Vec<Row> {
        let n = self.n();
        let a = self.request.limits.max_spin_acceleration * self.h / self.w_max();
        let mut rows = Vec::new();
        for k in 0..self.knots {
            for j in 0..n {
                let v = k * n + j;
                if k == 0 {
                    let u0 = self.request.start_rates[j] / self.w_max();
                    rows.push(Row {
                        terms: vec![(v, 1.0)],
                        bound: a + u0,
                    });
                    rows.push(Row {
                        terms: vec![(v, -1.0)],
                        bound: a - u0,
                    });
                } else {
                    let p = v - n;
                    rows.push(Row {
                        terms: vec![(v, 1.0), (p, -1.0)],
                        bound: a,
                    });
                    rows.push(Row {
                        terms: vec![(v, -1.0), (p, 1.0)],
                        bound: a,
                    });
                }
            }
        }
        rows
    }

    /// The nearest point of `guess` that meets the limits.
    pub(super) fn project(&self, guess: &DVector<f64>) -> Result<DVector<f64>> {
        let m = guess.len();
        QuadraticProgram {
            hessian: clarabel::algebra::CscMatrix::identity(m),
            gradient: -guess,
            lower: vec![-1.0; m],
            upper: vec![1.0; m],
            rows: self.constraints(),
            equalities: vec![],
        }
        .solve()
    }

    /// Minimises `w_e E/E_ref + w_r |r|^2` from `x`.
    pub(super) fn solve(&self, x: DVector<f64>, w_e: f64, w_r: f64) -> Result<(DVector<f64>, usize)> {
        let mut x = self.project(&x)?;
        let (he, ge) = self.energy_quadratic();
        let rows = self.constraints();
        let merit =
            |e: f64, r: &[f64; 6]| w_e * e / self.energy_scale + w_r * r.iter().map(|v| v * v).sum::<f64>();
        let (mut q, mut r, mut e) = self.evaluate(&x);
        let mut current = merit(e, &r);
        let mut delta: f64 = 0.5;
        let mut iterations = 0;
        let m = x.len();
        let prox = 1e-8;
        // Variables [x; y] with y = r + J (x' - x) (equalities): the Hessian
        // [w_e H_E + prox I, 0; 0, 2 w_r I], the same at every iteration, stays banded.
        let hessian = upper_csc_of(m + 6, |i, j| match (i < m, j < m) {
            (true, true) => he[(i, j)] * w_e + if i == j { prox } else { 0.0 },
            (false, false) if i == j => 2.0 * w_r,
            _ => 0.0,
        });
        for _ in 0..self.settings.max_iterations {
            iterations += 1;
            let jac = self.jacobian(&x, &q, &r);
            let rv = DVector::from_column_slice(&r);
            let mut gradient = DVector::zeros(m + 6);
            gradient.rows_mut(0, m).copy_from(&(&ge * w_e - &x * prox));
            let jx = &jac * &x;
            let equalities = (0..6)
                .map(|i| {
                    let mut terms: Vec<(usize, f64)> = (0..m)
                        .filter(|&k| jac[(i, k)] != 0.0)
                        .map(|k| (k, -jac[(i, k)]))
                        .collect();
                    terms.push((m + i, 1.0));
                    Row {
                        terms,
                        bound: rv[i] - jx[i],
                    }
                })
                .collect();
            let mut lower: Vec<f64> = x.iter().map(|v| (v - delta).max(-1.0)).collect();
            let mut upper: Vec<f64> = x.iter().map(|v| (v + delta).min(1.0)).collect();
            lower.extend([-1e3; 6]);
            upper.extend([1e3; 6]);
            let qp = QuadraticProgram {
                hessian: hessian.clone(),
                gradient,
                lower,
                upper,
                rows: rows.clone(),
                equalities,
            };
            let trial = match qp.solve() {
                Ok(t) => t.rows(0, m).into_owned(),
                Err(_) => {
                    delta *= 0.25;
                    if delta < 1e-7 {
                        break;
                    }
                    continue;
                }
            };
            let d = &trial - &x;
            let lin = &rv + &jac * &d;
            let predicted_e = 0.5 * (trial.transpose() * &he * &trial)[(0, 0)] + ge.dot(&trial)
                - (0.5 * (x.transpose() * &he * &x)[(0, 0)] + ge.dot(&x));
            let predicted = -(w_e * predicted_e + w_r * (lin.norm_squared() - rv.norm_squared()));
            let (tq, tr, te) = self.evaluate(&trial);
            let next = merit(te, &tr);
            let actual = current - next;
            let step = d.amax();
            if predicted > 0.0 && actual > 0.1 * predicted {
                x = trial;
                q = tq;
                r = tr;
                e = te;
                let converged = actual < 1e-12 * current.max(1e-300) || step < 1e-7;
                current = next;
                if actual > 0.75 * predicted && step > 0.9 * delta {
                    delta = (2.0 * delta).min(2.0);
                }
                if converged {
                    break;
                }
            } else {
                delta = 0.25 * step.min(delta);
                if delta < 1e-7 || predicted <= 1e-14 * current {
                    break;
                }
            }
        }
        let _ = e;
        Ok((x, iterations))
    }
}
