//! One module per CLI verb.

pub mod control;
pub mod figures;
pub mod flow;
pub mod modes;
pub mod resistance;
pub mod run;
pub mod sweep;
pub mod sweep_plots;
