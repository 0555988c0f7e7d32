//! Writers of a run's outputs: CSV frames, VTK PolyData, the walls' record, traces.

pub mod csv;
pub mod drivers;
pub mod frames;
pub mod vtp;
