//! The direct load provider: discretise, assemble and factorise at the requested phases
//! (and, with a wall, the robot's pose).

use super::{phase_response_from, scene_response, LoadProvider, LoadRequest, PhaseResponse};
use crate::body::Robot;
use crate::hydro::solver::HydroTiming;
use crate::hydro::wall::Wall;
use crate::hydro::HydroModel;
use crate::Result;
use nalgebra::Isometry3;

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
    /// A no-slip plane wall, inertial frame.
    pub wall: Option<Wall>,
    /// The robot's pose (body to inertial frame), for the wall.
    pose: Isometry3<f64>,
    checked: bool,
    last: Option<(Vec<f64>, Isometry3<f64>, PhaseResponse)>,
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
            wall: None,
            pose: Isometry3::identity(),
            checked: !request.check_condition,
            last: None,
            timing: HydroTiming::default(),
        }
    }

    /// The same provider with a no-slip plane `wall` (inertial frame) in the solve.
    pub fn with_wall(mut self, wall: Option<Wall>) -> Self {
        self.wall = wall;
        self
    }

    /// Whether the solve is that of a scene (head surface or wall, [`scene_response`]).
    pub fn uses_scene(&self) -> bool {
        self.robot.head.is_surface() || self.wall.is_some()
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
        if self.uses_scene() {
            let wall = match &self.wall {
                Some(w) => Some(w.transformed(&self.pose.inverse())?),
                None => None,
            };
            return scene_response(
                &self.robot,
                &self.model,
                self.viscosity,
                self.segment_length,
                phase,
                &request,
                wall,
            );
        }
        phase_response_from(
            &self.robot,
            &self.model,
            self.viscosity,
            self.segment_length,
            phase,
            &request,
            self.last.as_ref().map(|(_, _, r)| r),
        )
    }
}

impl LoadProvider for DirectLoads {
    fn response(&mut self, phase: &[f64]) -> Result<PhaseResponse> {
        if let Some((p, pose, r)) = &self.last {
            if p.as_slice() == phase && (self.wall.is_none() || *pose == self.pose) {
                return Ok(r.clone());
            }
        }
        let r = self.solve(phase, !self.checked)?;
        self.timing.accumulate(&r.timing);
        self.checked = true;
        self.last = Some((phase.to_vec(), self.pose, r.clone()));
        Ok(r)
    }

    fn set_pose(&mut self, pose: &Isometry3<f64>) {
        self.pose = *pose;
    }

    fn hydro_timing(&self) -> HydroTiming {
        self.timing
    }
}
