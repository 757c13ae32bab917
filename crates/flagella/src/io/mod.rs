//! Output writers (VTK for ParaView).

pub mod frames;
pub mod vtk;
