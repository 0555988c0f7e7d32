//! Numerical and dissipation settings of a world (time step, skin, damping, material).

use crate::contact::cohesion::Cohesion;
use crate::contact::damping::NormalDamping;
use crate::contact::rolling::Rolling;
use crate::material::Material;
use serde::{Deserialize, Serialize};

/// Numerical and dissipation settings of a world.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Time step Δt (s).
    pub dt: f64,
    /// Verlet skin added to the contact distance in the neighbour list (m).
    pub skin: f64,
    /// Normal damping law.
    pub damping: NormalDamping,
    /// Tangential viscous damping as a ratio of the normal coefficient: η_t = γ_t η_n.
    pub tangential_damping: f64,
    /// The grains' material (all grains share it).
    pub material: Material,
    /// Rolling resistance at every contact ([`Rolling`]), or none (no moment).
    #[serde(default)]
    pub rolling: Option<Rolling>,
    /// Cohesion at every contact ([`Cohesion`]), or none.
    #[serde(default)]
    pub cohesion: Option<Cohesion>,
}
