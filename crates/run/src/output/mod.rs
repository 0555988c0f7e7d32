//! Writers of a run's outputs: CSV frames, VTK PolyData, traces.

pub mod csv;
pub mod vtp;
