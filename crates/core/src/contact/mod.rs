//! Contact laws between two bodies: one law per file, named after the law.
//!
//! * [`normal`]: Hertz elastic normal force, computed from the overlap directly.
//! * [`damping`]: viscous normal damping (Tsuji form) or none.
//! * [`tangential`]: the tangential laws (`mindlin-deresiewicz`,
//!   `mindlin-no-slip`, `linear-coulomb`, `mindlin-deresiewicz-exact`), each with its
//!   own per-contact history.
//! * [`cohesion`]: attraction between surfaces in contact (`dmt`).
//! * [`rolling`]: rolling resistance (`epsd`), a moment with its own history.
//! * [`registry`]: the one list of these sub-models by slot and name, which the
//!   configuration, `run`, `bench`, `export-lammps` and docs/contact-models.md read.
//!
//! The laws are pure functions of their inputs and of a small `Copy` history
//! owned by the caller (the engine's contact table).

pub mod cohesion;
pub mod damping;
pub mod normal;
pub mod registry;
pub mod rolling;
pub mod table;
pub mod tangential;
