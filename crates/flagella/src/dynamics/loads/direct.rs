//! The direct load provider: discretise, assemble and factorise at the requested phases.

use super::{phase_response_from, LoadProvider, LoadRequest, PhaseResponse};
use crate::body::Robot;
use crate::hydro::solver::HydroTiming;
use crate::hydro::HydroModel;
use crate::Result;

/// The direct path: a fresh hydrodynamic solve at every new set of phases (the last one is
/// kept, so a robot whose flagella do not turn costs one solve for a whole run).
#[derive(Debug, Clone)]
pub struct DirectLoads {
    /// The robot.
    pub robot: Robot,
    /// The hydrodynamic model.
    pub model: HydroModel,
    /// Viscosity (Pa s).
    pub viscosity: f64,
    /// Segment length (m).
    pub segment_length: f64,
    /// Reference point and options.
    pub request: LoadRequest,
    checked: bool,
    last: Option<(Vec<f64>, PhaseResponse)>,
    timing: HydroTiming,
}

impl DirectLoads {
    /// A direct provider; the condition number is checked on the first call only (the
    /// geometry only rotates, so it does not change).
    pub fn new(
        robot: Robot,
        model: HydroModel,
        viscosity: f64,
        segment_length: f64,
        request: LoadRequest,
    ) -> Self {
        DirectLoads {
            robot,
            model,
            viscosity,
            segment_length,
            request,
            checked: !request.check_condition,
            last: None,
            timing: HydroTiming::default(),
        }
    }

    /// The response at `phase` with the condition number estimated (whatever the request).
    pub fn checked_response(&self, phase: &[f64]) -> Result<PhaseResponse> {
        self.solve(phase, true)
    }

    /// A fresh solve at `phase`, estimating the condition number if `check`; the iterative
    /// solvers start from the last response (the previous time step's).
    fn solve(&self, phase: &[f64], check: bool) -> Result<PhaseResponse> {
        let request = LoadRequest {
            check_condition: check,
            ..self.request
        };
        phase_response_from(
            &self.robot,
            &self.model,
            self.viscosity,
            self.segment_length,
            phase,
            &request,
            self.last.as_ref().map(|(_, r)| r),
        )
    }
}

impl LoadProvider for DirectLoads {
    fn response(&mut self, phase: &[f64]) -> Result<PhaseResponse> {
        if let Some((p, r)) = &self.last {
            if p.as_slice() == phase {
                return Ok(r.clone());
            }
        }
        let r = self.solve(phase, !self.checked)?;
        self.timing.accumulate(&r.timing);
        self.checked = true;
        self.last = Some((phase.to_vec(), r.clone()));
        Ok(r)
    }

    fn hydro_timing(&self) -> HydroTiming {
        self.timing
    }
}
