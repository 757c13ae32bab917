//! Outputs: atomic writes, named-column tables (CSV), the time series of runs, the data files
//! of a run directory, VTK for ParaView (polylines, and flow fields as image data).

pub mod atomic;
pub mod finite;
pub mod frames;
pub mod image_data;
pub mod output;
pub mod run_files;
pub mod table;
pub mod timeseries;
pub mod vtk;

pub use table::Table;
