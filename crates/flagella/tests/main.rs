//! The library's integration tests, one test binary (compiling and linking each file as its
//! own binary cost minutes of CI on two cores). Each module is one file of this directory and
//! one subject; run one with `cargo test --release --workspace --test integration NAME::`.
//! `every_test_file_is_a_module` in crates/flagella-cli/tests/main.rs keeps a new file from
//! being silently left out (`autotests = false` in Cargo.toml).
//!
//! The library's unit tests are here too, in the `unit_*` files (one module per source
//! module, named after it, e.g. `unit_hydro_kernel::batch` tests `flagella::hydro::kernel::batch`):
//! kept in the sources they made `cargo test` build a second, `cfg(test)` copy of the
//! library (`[lib] test = false` in Cargo.toml; the doctests still run).

mod common;

mod attitude_map;
mod block_preconditioner;
mod bodies;
mod config_errors;
mod config_fuzz;
mod control;
mod elastic_contact;
mod elastic_dynamics;
mod elastic_energies;
mod elastic_free;
mod elastic_head_contact;
mod elastic_modulus;
mod elastic_pivot;
mod elastic_rigid_limit;
mod elastic_simulation;
mod elastic_statics;
mod fast_paths;
mod figure_maps;
mod head_surface;
mod optimal_control;
mod resistance_invariants;
mod rft_closed_form;
mod robot_free;
mod robot_layouts;
mod robot_modes;
mod robot_pivot;
mod rss_kernel_quadrature;
mod solvers;
mod spheroid_chwang_wu;
mod sweep;
mod unit_body;
mod unit_config;
mod unit_core;
mod unit_dynamics;
mod unit_elastic;
mod unit_elastic_contact;
mod unit_figures;
mod unit_geometry;
mod unit_hydro_kernel;
mod unit_hydro_operators;
mod unit_hydro_pair;
mod unit_hydro_solvers;
mod unit_io;
mod unit_io_vtk;
mod unit_sweep_plan;
mod unit_sweep_run;
mod unit_sweep_store;
mod walls;
