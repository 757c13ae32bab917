//! One module per CLI verb.

pub mod modes;
pub mod resistance;
pub mod run;
