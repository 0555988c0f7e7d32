//! # forcechain-core
//!
//! The engine of forcechain: contact mechanics of elastic spheres with coplanar
//! centres (Hertz normal force, Mindlin–Deresiewicz tangential force with full
//! loading history) and, on top of it, the DEM time stepper. This crate does no
//! I/O and knows nothing about TOML, CSV or plotting: see `ARCHITECTURE.md`.
//!
//! Units are SI throughout. Motion is two-dimensional (x horizontal, y up) but
//! mass, inertia and contact mechanics are those of 3D spheres.

pub mod cell;
pub mod contact;
pub mod deposit;
pub mod discs;
pub mod domain;
mod integrate;
pub mod material;
pub mod neighbor;
mod pair_kernel;
pub mod particles;
pub mod protocol;
pub mod settings;
mod simd;
pub mod snapshot;
pub mod stop;
pub mod timestep;
pub mod walls;
pub mod world;

pub use contact::normal::{self as normal, hertz, NormalForce};
pub use contact::tangential::{
    ExactHistory, LinearCoulomb, LinearHistory, MdHistory, MindlinDeresiewicz,
    MindlinDeresiewiczExact, MindlinNoSlip, NoSlipHistory, TangentialForce, TangentialInput,
    TangentialLaw,
};
pub use discs::Disc;
pub use domain::{Domain, Floor};
pub use integrate::LocalDamping;
pub use material::{Body, Material, PairParams};
pub use particles::{GrainInit, Particles};
pub use walls::{Wall, WallMotion, Walls};
pub use world::{Diagnostics, Instability, Settings, World, WorldState};
