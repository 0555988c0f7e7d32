//! The state a checkpoint saves: everything that determines a world's future.

use crate::contact::table::ContactTable;
use crate::particles::Particles;
use serde::{Deserialize, Serialize};

/// Everything that determines the future of a world, for checkpoints.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldState<H> {
    /// Grain state, forces included.
    pub particles: Particles,
    /// Grain–grain contact table.
    pub pairs: ContactTable<H>,
    /// Floor contacts of the grains near the floor, keyed by grain id.
    pub walls: ContactTable<H, u32>,
    /// Positions at the last neighbour rebuild: with them the saved lists stay
    /// valid on load and the rebuild schedule is that of an uninterrupted run.
    pub ref_x: Vec<f64>,
    /// See `ref_x`.
    pub ref_y: Vec<f64>,
    /// Steps taken.
    pub step: u64,
}
