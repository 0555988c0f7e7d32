//! The command line's integration tests, one test binary (one link instead of one per file).
//! Each file below is a module; `cargo test --release -p forcechain --test cli FILE::` runs one.

#[path = "analyze_cmd.rs"]
mod analyze_cmd;
#[path = "arrest_default.rs"]
mod arrest_default;
#[path = "bad_config.rs"]
mod bad_config;
#[path = "bench_cmd.rs"]
mod bench_cmd;
#[path = "bodies.rs"]
mod bodies;
#[path = "cell_studies.rs"]
mod cell_studies;
#[path = "cells.rs"]
mod cells;
mod common;
#[path = "contact_models.rs"]
mod contact_models;
#[path = "evolve_cmd.rs"]
mod evolve_cmd;
#[path = "exact_law.rs"]
mod exact_law;
#[path = "flows.rs"]
mod flows;
#[path = "full_size.rs"]
mod full_size;
#[path = "grain_files.rs"]
mod grain_files;
#[path = "lammps_interop.rs"]
mod lammps_interop;
#[path = "loading_studies.rs"]
mod loading_studies;
#[path = "one_writer.rs"]
mod one_writer;
#[path = "outputs_documented.rs"]
mod outputs_documented;
#[path = "outside_programs.rs"]
mod outside_programs;
#[path = "paper_cmd.rs"]
mod paper_cmd;
#[path = "paper_laws.rs"]
mod paper_laws;
#[path = "pile.rs"]
mod pile;
#[path = "protocols.rs"]
mod protocols;
#[path = "run_scenarios.rs"]
mod run_scenarios;
#[path = "set_keys.rs"]
mod set_keys;
#[path = "slurm.rs"]
mod slurm;
#[path = "trust.rs"]
mod trust;
#[path = "walls.rs"]
mod walls;
