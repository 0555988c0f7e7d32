//! Stage one of configuration: the TOML file as serde structs, exactly as
//! written (unknown keys are errors, absent keys are `None`).

use serde::Deserialize;

/// The whole file.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawConfig {
    /// `[grains]`
    pub grains: Option<RawGrains>,
    /// `[[grain]]`
    pub grain: Option<Vec<RawGrain>>,
    /// `[[wall]]`
    pub wall: Option<Vec<super::walls::RawWall>>,
    /// `[start]`
    pub start: Option<super::start::RawStart>,
    /// `[[body]]`
    pub body: Option<Vec<super::bodies::RawBody>>,
    /// `[side_walls]`
    pub side_walls: Option<super::walls::RawSideWalls>,
    /// `[material]`
    pub material: Option<RawMaterial>,
    /// `[contact]`
    pub contact: Option<RawContact>,
    /// `[domain]`
    pub domain: Option<RawDomain>,
    /// `[floor]`
    pub floor: Option<RawFloor>,
    /// `[time]`
    pub time: Option<RawTime>,
    /// `[output]`
    pub output: Option<RawOutput>,
    /// `[deposit]`
    pub deposit: Option<RawDeposit>,
    /// `[settle]`
    pub settle: Option<RawSettle>,
    /// `[cell]`
    pub cell: Option<RawCell>,
    /// `[outflow]`
    pub outflow: Option<super::outflow::RawOutflow>,
}

/// `[deposit]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDeposit {
    /// "lattice", "rain" or "gas".
    pub protocol: Option<String>,
    /// Rain: entry height of a grain's lowest point above the local top (in d).
    pub drop_height: Option<f64>,
    /// Rain: downward entry speed (m/s).
    pub entry_speed: Option<f64>,
    /// Rain: grains per second per metre of width.
    pub rate: Option<f64>,
    /// Rain from a source: its centre x (m).
    pub source_x: Option<f64>,
    /// Rain from a source: its width (m).
    pub source_width: Option<f64>,
    /// Gas: initial area fraction.
    pub gas_fraction: Option<f64>,
}

/// `[settle]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSettle {
    /// Cundall local damping γ of the damped phase (0 = none).
    pub local_damping: Option<f64>,
    /// When the damped phase starts: "release" or "arrest".
    pub damping_start: Option<String>,
    /// With "arrest": the threshold of E_k/(N m g d) that marks the arrest.
    pub arrest_kinetic: Option<f64>,
}

/// `[grains]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGrains {
    /// Number of grains to deposit.
    pub count: Option<i64>,
    /// Diameter (m).
    pub diameter: Option<f64>,
    /// RNG seed.
    pub seed: Option<i64>,
    /// Lattice jitter (fraction of d).
    pub jitter: Option<f64>,
    /// CSV of explicit grains.
    pub file: Option<String>,
    /// "mono" (default), "bidisperse", "uniform" or "lognormal".
    pub distribution: Option<String>,
    /// bidisperse: large/small; uniform: max/min.
    pub size_ratio: Option<f64>,
    /// bidisperse: the number fraction of large grains.
    pub large_fraction: Option<f64>,
    /// lognormal: σ of ln d.
    pub spread: Option<f64>,
}

/// One `[[grain]]`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGrain {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// vx (m/s).
    pub vx: Option<f64>,
    /// vy (m/s).
    pub vy: Option<f64>,
    /// ω (rad/s).
    pub omega: Option<f64>,
    /// Radius (m); defaults to half of `[grains] diameter`.
    pub radius: Option<f64>,
    /// Fixed in space.
    pub fixed: Option<bool>,
}

/// `[material]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMaterial {
    /// ρ (kg/m³).
    pub density: Option<f64>,
    /// E (Pa).
    pub youngs_modulus: Option<f64>,
    /// ν.
    pub poisson_ratio: Option<f64>,
    /// μ.
    pub friction: Option<f64>,
    /// μ_r, the rolling-resistance coefficient.
    pub rolling_friction: Option<f64>,
    /// w, the work of adhesion (J/m²).
    pub surface_energy: Option<f64>,
    /// e.
    pub restitution: Option<f64>,
}

/// `[contact]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawContact {
    /// Tangential law name.
    pub tangential: Option<String>,
    /// η_t/η_n.
    pub tangential_damping: Option<f64>,
    /// k_t for linear-coulomb (N/m).
    pub linear_stiffness: Option<f64>,
    /// α_ref for linear-coulomb (m).
    pub linear_reference_overlap: Option<f64>,
    /// Damping convention: "tsuji" (default) or "tsuji-lammps2022".
    pub damping: Option<String>,
    /// Rolling resistance: "none" (default) or "epsd".
    pub rolling: Option<String>,
    /// η_r, the rolling dashpot's fraction of critical damping.
    pub rolling_damping: Option<f64>,
    /// Cohesion: "none" (default) or "dmt".
    pub cohesion: Option<String>,
}

/// `[domain]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDomain {
    /// Width (m): the period in x, or the distance between the side walls.
    pub width: Option<f64>,
    /// "flat", "rough" or "none".
    pub floor: Option<String>,
    /// g (m/s²).
    pub gravity: Option<f64>,
    /// Whether x is periodic (default true).
    pub periodic: Option<bool>,
    /// "periodic" (default) or "walls": walls at x = 0 and x = width, no periodicity.
    pub sides: Option<String>,
    /// A bi-periodic cell: y periodic too, with period `height` (default false).
    pub periodic_y: Option<bool>,
    /// The cell's period in y (m).
    pub height: Option<f64>,
}

/// `[cell]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCell {
    /// The servo's target mean stress (N/m).
    pub pressure: Option<f64>,
    /// An imposed isotropic strain rate (1/s).
    pub strain_rate: Option<f64>,
    /// The packing fraction at which the imposed strain stops.
    pub phi: Option<f64>,
    /// The servo's largest strain rate (1/s).
    pub servo_rate: Option<f64>,
    /// The servo's gain (per pressure-wave crossing).
    pub servo_gain: Option<f64>,
    /// The Lees–Edwards shear rate γ̇ (1/s).
    pub shear_rate: Option<f64>,
    /// The time over which the shear rate rises from rest (s).
    pub shear_ramp: Option<f64>,
}

/// `[floor]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFloor {
    /// Infinitely stiff.
    pub rigid: Option<bool>,
    /// E (Pa).
    pub youngs_modulus: Option<f64>,
    /// ν.
    pub poisson_ratio: Option<f64>,
    /// μ grain–floor.
    pub friction: Option<f64>,
    /// μ_r grain–floor.
    pub rolling_friction: Option<f64>,
    /// Rough floor: its fixed grains' diameter in units of d.
    pub roughness: Option<f64>,
}

/// `[time]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTime {
    /// Δt / T_R.
    pub step_fraction: Option<f64>,
    /// Simulated time limit (s).
    pub max_time: Option<f64>,
    /// "static", "max_time", "displacement" or "force".
    pub stop: Option<String>,
    /// "displacement"/"force": the driver whose motion or force ends the run.
    pub stop_driver: Option<i64>,
    /// "displacement": distance (m).
    pub stop_distance: Option<f64>,
    /// "force": |F| (N).
    pub stop_force: Option<f64>,
    /// KE threshold (× m g d per grain).
    pub static_kinetic: Option<f64>,
    /// Unbalanced force ratio threshold.
    pub static_unbalanced: Option<f64>,
    /// Window (simulated s).
    pub static_window: Option<f64>,
    /// Per-grain imbalance threshold (× m g).
    pub static_max_imbalance: Option<f64>,
    /// Steps between checks.
    pub check_every: Option<i64>,
}

/// `[output]`
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOutput {
    /// Wall seconds between checkpoints.
    pub checkpoint_every: Option<f64>,
    /// Per-step trace files.
    pub trace: Option<bool>,
    /// Steps between the rows of drivers.csv (a multiple of time.check_every).
    pub record_every: Option<i64>,
    /// Simulated seconds between frames of the frames store.
    pub frames_every: Option<f64>,
}
