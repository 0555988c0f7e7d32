//! Configuration in two stages: [`raw`] mirrors the TOML file; [`RunSpec`] is the
//! validated, fully resolved configuration (every default filled in), which is
//! what `run.json` records and what a checkpoint is tied to.

pub mod bodies;
pub mod edit;
pub mod outflow;
pub mod protocol;
pub mod raw;
pub mod start;
mod tables;
pub mod walls;

use crate::error::RunError;
use forcechain_analysis::table::{self, Columns, Table};
use forcechain_core::contact::registry::{self, TangentialParams};
use forcechain_core::{deposit, GrainInit, Material};
pub use protocol::{DepositSpec, SettleSpec};
use raw::RawConfig;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The commented default configuration (the paper's pile).
pub const DEFAULT_TOML: &str = include_str!("default.toml");

/// Tangential law names accepted by `[contact] tangential`, the default first: those of
/// the core's registry ([`forcechain_core::contact::registry::TANGENTIAL`]).
pub const LAWS: [&str; registry::TANGENTIAL.len()] = registry::names(&registry::TANGENTIAL);

/// Normal damping names accepted by `[contact] damping`, the default first.
pub const DAMPINGS: [&str; registry::DAMPING.len()] = registry::names(&registry::DAMPING);

/// The names `contact.rolling` accepts, `"none"` (the default) first.
pub const ROLLINGS: [&str; registry::ROLLING.len()] = registry::names(&registry::ROLLING);

/// The names `contact.cohesion` accepts, `"none"` (the default) first.
pub const COHESIONS: [&str; registry::COHESION.len()] = registry::names(&registry::COHESION);

/// The default η_r of `contact.rolling_damping` (docs/contact-models.md).
pub const ROLLING_DAMPING: f64 = 0.3;

/// `[grains]`, resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GrainsSpec {
    /// Grains deposited (0 when grains are explicit).
    pub count: usize,
    /// Diameter (m).
    pub diameter: f64,
    /// Seed of the deposition.
    pub seed: u64,
    /// Lattice jitter (fraction of d).
    pub jitter: f64,
    /// "lattice" (`count` grains deposited, by the `[deposit] protocol`: lattice,
    /// rain or gas; the name predates the protocols), "table" (`[[grain]]`) or "file".
    pub source: String,
    /// The CSV file, when `source = "file"`.
    pub file: Option<String>,
    /// The size distribution (recorded when not "mono"; [`deposit::Sizes`]).
    #[serde(default = "mono", skip_serializing_if = "is_mono")]
    pub distribution: String,
    /// bidisperse: large/small; uniform: max/min (with those).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size_ratio: Option<f64>,
    /// bidisperse: the number fraction of large grains.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub large_fraction: Option<f64>,
    /// lognormal: σ of ln d.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread: Option<f64>,
}

fn mono() -> String {
    "mono".into()
}

fn is_mono(s: &str) -> bool {
    s == "mono"
}

/// `[grains] distribution` names, "mono" (the default) first.
pub const DISTRIBUTIONS: [&str; 4] = ["mono", "bidisperse", "uniform", "lognormal"];

impl GrainsSpec {
    /// The size distribution.
    pub fn sizes(&self) -> deposit::Sizes {
        match self.distribution.as_str() {
            "bidisperse" => deposit::Sizes::Bidisperse {
                size_ratio: self.size_ratio.unwrap_or(1.0),
                large_fraction: self.large_fraction.unwrap_or(0.0),
            },
            "uniform" => deposit::Sizes::Uniform {
                size_ratio: self.size_ratio.unwrap_or(1.0),
            },
            "lognormal" => deposit::Sizes::Lognormal {
                spread: self.spread.unwrap_or(0.0),
            },
            _ => deposit::Sizes::Mono,
        }
    }

    /// The deposited grains' diameters, drawn from the seed.
    pub fn diameters(&self) -> Vec<f64> {
        self.sizes().diameters(self.count, self.diameter, self.seed)
    }
}

/// `[material]`, resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MaterialSpec {
    /// ρ (kg/m³).
    pub density: f64,
    /// E (Pa).
    pub youngs_modulus: f64,
    /// ν.
    pub poisson_ratio: f64,
    /// μ.
    pub friction: f64,
    /// μ_r (recorded when not 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub rolling_friction: f64,
    /// w, the work of adhesion (J/m², recorded when not 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub surface_energy: f64,
    /// e.
    pub restitution: f64,
}

/// `true` for 0 (a key recorded in run.json only when it is set).
pub(crate) fn is_false(v: &bool) -> bool {
    !*v
}

pub(crate) fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// `[contact]`, resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactSpec {
    /// Law name.
    pub tangential: String,
    /// η_t/η_n.
    pub tangential_damping: f64,
    /// k_t (N/m) for linear-coulomb, if given.
    pub linear_stiffness: Option<f64>,
    /// α_ref (m) for linear-coulomb when k_t is not given.
    pub linear_reference_overlap: f64,
    /// "tsuji" or "tsuji-lammps2022".
    pub damping: String,
    /// The rolling law, `"epsd"` (recorded only then; absent: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rolling: Option<String>,
    /// η_r of the rolling dashpot (with `rolling`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rolling_damping: Option<f64>,
    /// The cohesion law, `"dmt"` (recorded only then; absent: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cohesion: Option<String>,
}

impl ContactSpec {
    /// The keys the registry builds the tangential law from.
    pub fn tangential_params(&self) -> TangentialParams {
        TangentialParams {
            linear_stiffness: self.linear_stiffness,
            linear_reference_overlap: self.linear_reference_overlap,
        }
    }
}

/// `[domain]`, resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DomainSpec {
    /// Periodic width (m).
    pub width: f64,
    /// Whether x is periodic.
    pub periodic: bool,
    /// "flat", "rough" or "none".
    pub floor: String,
    /// g (m/s²).
    pub gravity: f64,
    /// "walls" when the sides are walls (recorded only then).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sides: Option<String>,
    /// A bi-periodic cell (recorded only then).
    #[serde(default, skip_serializing_if = "is_false")]
    pub periodic_y: bool,
    /// The cell's period in y (m; recorded only for a cell).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
}

/// `[cell]`, resolved: how a bi-periodic cell is driven (absent: a cell of fixed size).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CellSpec {
    /// The servo's target mean stress (N/m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure: Option<f64>,
    /// An imposed isotropic strain rate (1/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strain_rate: Option<f64>,
    /// With `strain_rate`: the packing fraction Σ π R² / (W H) at which the strain stops
    /// and the cell keeps its size.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi: Option<f64>,
    /// The servo's largest strain rate (1/s); absent: 10⁻⁵ per time step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo_rate: Option<f64>,
    /// The servo's gain G: the fraction of the error corrected per pressure-wave
    /// crossing time (recorded with a servo).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo_gain: Option<f64>,
    /// The Lees–Edwards shear rate γ̇ (1/s); with `pressure`, the servo holds σ_yy by H
    /// alone (constant-pressure shear).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_rate: Option<f64>,
    /// The time t_r over which the shear rate rises linearly from rest to `shear_rate` (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_ramp: Option<f64>,
}

impl CellSpec {
    /// The servo's default largest strain rate, 10⁻⁵ per time step (1/s).
    pub const SERVO_RATE_PER_STEP: f64 = 1e-5;
    /// The servo's default gain G.
    pub const SERVO_GAIN: f64 = 0.1;

    /// The core's cell for time step `dt` (its drive, if any, and its shear rate), for
    /// grains of total area `grain_area` in a cell of area `area` (m²).
    pub fn cell(&self, dt: f64, grain_area: f64, area: f64) -> forcechain_core::cell::Cell {
        // a ramped shear starts from rest
        let rate = match self.shear_ramp {
            Some(_) => 0.0,
            None => self.shear_rate.unwrap_or(0.0),
        };
        forcechain_core::cell::Cell::of_area(self.drive(dt, grain_area), rate, area)
    }

    /// The shear rate's ramp from rest, with `shear_ramp`.
    pub fn ramp(&self) -> Option<forcechain_core::cell::ShearRamp> {
        Some(forcechain_core::cell::ShearRamp {
            target: self.shear_rate?,
            time: self.shear_ramp?,
        })
    }

    /// The core's drive for time step `dt` and grains of total area `grain_area` (m²).
    pub fn drive(&self, dt: f64, grain_area: f64) -> Option<forcechain_core::cell::CellDrive> {
        use forcechain_core::cell::CellDrive;
        match (self.pressure, self.strain_rate) {
            (Some(target), _) => Some(CellDrive::Pressure {
                target,
                gain: self.servo_gain.unwrap_or(Self::SERVO_GAIN),
                rate: self.servo_rate.unwrap_or(Self::SERVO_RATE_PER_STEP / dt),
                height_only: self.shear_rate.is_some(),
            }),
            (None, Some(rate)) => Some(match self.phi {
                Some(phi) => CellDrive::StrainTo {
                    rate,
                    area: grain_area / phi,
                },
                None => CellDrive::Strain { rate },
            }),
            (None, None) => None,
        }
    }
}

/// `[floor]`, resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FloorSpec {
    /// Infinitely stiff.
    pub rigid: bool,
    /// E (Pa).
    pub youngs_modulus: f64,
    /// ν.
    pub poisson_ratio: f64,
    /// μ grain–floor.
    pub friction: f64,
    /// μ_r grain–floor (recorded when not 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub rolling_friction: f64,
    /// Rough floor: its fixed grains' diameter in units of d (absent: 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness: Option<f64>,
}

/// `[time]`, resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeSpec {
    /// Δt / T_R.
    pub step_fraction: f64,
    /// Simulated time limit (s).
    pub max_time: f64,
    /// "static", "max_time", "displacement" or "force".
    pub stop: String,
    /// "displacement" and "force": the driver k (walls, then bodies) whose displacement
    /// or force ends the run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_driver: Option<usize>,
    /// "displacement": the distance (m) from its position at t = 0 that ends the run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_distance: Option<f64>,
    /// "force": the magnitude (N) of the grains' force on it that ends the run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_force: Option<f64>,
    /// KE threshold (× m g d per grain).
    pub static_kinetic: f64,
    /// Unbalanced-force-ratio threshold.
    pub static_unbalanced: f64,
    /// Window (simulated s).
    pub static_window: f64,
    /// Optional per-grain imbalance threshold (× m g).
    pub static_max_imbalance: Option<f64>,
    /// Steps between checks.
    pub check_every: u64,
}

/// `[output]`, resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OutputSpec {
    /// Wall seconds between checkpoints.
    pub checkpoint_every: f64,
    /// Per-step trace files.
    pub trace: bool,
    /// Steps between the rows of drivers.csv (recorded only when given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub record_every: Option<u64>,
    /// Simulated seconds between the frames of DIR/frames (recorded only when given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frames_every: Option<f64>,
}

/// A validated configuration with every default filled in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Grains.
    pub grains: GrainsSpec,
    /// Material.
    pub material: MaterialSpec,
    /// Contact laws.
    pub contact: ContactSpec,
    /// Domain.
    pub domain: DomainSpec,
    /// Floor material.
    pub floor: FloorSpec,
    /// Time stepping and stop rule.
    pub time: TimeSpec,
    /// Outputs.
    pub output: OutputSpec,
    /// Deposition protocol (not serialized for the lattice deposit).
    #[serde(default, skip_serializing_if = "DepositSpec::is_lattice")]
    pub deposit: DepositSpec,
    /// Settling aid (not serialized when off).
    #[serde(default, skip_serializing_if = "SettleSpec::is_off")]
    pub settle: SettleSpec,
    /// A bi-periodic cell's drive, `[cell]` (not serialized when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell: Option<CellSpec>,
    /// Grains leaving below a line, `[outflow]` (not serialized when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outflow: Option<outflow::OutflowSpec>,
    /// The walls beside the floor: the side walls, then `[[wall]]` (not serialized
    /// when there is none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub walls: Vec<walls::WallSpec>,
    /// The driven bodies, `[[body]]`, after the walls (not serialized when there is
    /// none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<bodies::BodySpec>,
    /// How the run starts among its walls and bodies (not serialized when default).
    #[serde(default, skip_serializing_if = "start::StartSpec::is_default")]
    pub start: start::StartSpec,
    /// Explicit grains (from `[[grain]]` or the CSV file); not echoed in run.json.
    #[serde(skip)]
    pub explicit: Vec<GrainInit>,
    /// The configuration file it was read from (named in errors found later, by the
    /// run); not echoed in run.json.
    #[serde(skip)]
    pub path: PathBuf,
}

struct Check<'a> {
    path: &'a Path,
}

impl Check<'_> {
    fn fail(&self, key: &str, message: String) -> RunError {
        RunError::Invalid {
            path: self.path.to_path_buf(),
            key: key.to_string(),
            message,
        }
    }

    fn num(&self, key: &str, v: f64, ok: bool, expected: &str) -> Result<f64, RunError> {
        if v.is_finite() && ok {
            Ok(v)
        } else {
            Err(self.fail(key, format!("expected {expected}, got {v}")))
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<f64, RunError> {
        self.num(key, v, v > 0.0, "a positive number")
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<f64, RunError> {
        self.num(key, v, v >= 0.0, "a number ≥ 0")
    }

    fn poisson(&self, key: &str, v: f64) -> Result<f64, RunError> {
        self.num(key, v, v > -1.0 && v < 0.5, "a Poisson ratio in (−1, 0.5)")
    }

    fn choice(&self, key: &str, v: String, allowed: &[&str]) -> Result<String, RunError> {
        if allowed.contains(&v.as_str()) {
            Ok(v)
        } else {
            Err(self.fail(key, format!("expected one of {allowed:?}, got \"{v}\"")))
        }
    }
}

/// `text` with the `--set` edits `sets` applied; `path` names it in errors.
pub fn with_sets(text: &str, sets: &[String], path: &Path) -> Result<String, RunError> {
    let mut e = edit::Edit::parse(text).map_err(|e| RunError::Parse {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    })?;
    e.apply_sets(sets).map_err(RunError::Usage)?;
    Ok(e.text())
}

impl RunSpec {
    /// Reads and validates a configuration file.
    pub fn from_file(path: &Path) -> Result<RunSpec, RunError> {
        let text = std::fs::read_to_string(path).map_err(|source| RunError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_str(&text, path)
    }

    /// Reads a configuration file with the `--set KEY=VALUE` edits `sets` applied
    /// ([`edit::Edit::apply_sets`]), then validates it: a value out of range is the same
    /// error, naming the file and the key, as when written in the file.
    pub fn from_file_with(path: &Path, sets: &[String]) -> Result<RunSpec, RunError> {
        if sets.is_empty() {
            return Self::from_file(path);
        }
        let text = std::fs::read_to_string(path).map_err(|source| RunError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_str(&with_sets(&text, sets, path)?, path)
    }

    /// Parses and validates configuration text; `path` names it in errors and
    /// anchors relative file names.
    pub fn from_str(text: &str, path: &Path) -> Result<RunSpec, RunError> {
        let raw: RawConfig = toml::from_str(text).map_err(|e| RunError::Parse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        Self::validate(raw, path)
    }

    fn validate(raw: RawConfig, path: &Path) -> Result<RunSpec, RunError> {
        let c = Check { path };
        let g = raw.grains.unwrap_or_default();
        let diameter = c.positive("grains.diameter", g.diameter.unwrap_or(2.5e-3))?;
        let seed = g.seed.unwrap_or(1);
        if seed < 0 {
            return Err(c.fail(
                "grains.seed",
                format!("expected an integer ≥ 0, got {seed}"),
            ));
        }
        let jitter = c.num(
            "grains.jitter",
            g.jitter.unwrap_or(0.1),
            (0.0..0.125).contains(&g.jitter.unwrap_or(0.1)),
            "a jitter in [0, 0.125) (grains must not overlap at the start)",
        )?;
        let (distribution, size_ratio, large_fraction, spread) = tables::sizes(&c, &g)?;
        let material = tables::material(&c, raw.material.unwrap_or_default())?;
        let contact = tables::contact(&c, raw.contact.unwrap_or_default(), diameter)?;
        let domain = tables::domain(&c, raw.domain.unwrap_or_default())?;
        let floor = tables::floor(&c, raw.floor.unwrap_or_default(), &material, &domain)?;
        let time = tables::time(&c, raw.time.unwrap_or_default())?;
        let output = tables::output(&c, raw.output.unwrap_or_default(), &time)?;
        let walls = walls::walls(&c, raw.wall, raw.side_walls, &domain, &material)?;
        let bodies = bodies::bodies(&c, raw.body, &material)?;
        let (source, explicit, count) = tables::grains(&c, raw.grain, &g, path, diameter)?;
        let deposit = protocol::deposit(&c, raw.deposit, source == "lattice", &domain, diameter)?;
        if distribution != "mono" && source != "lattice" {
            return Err(c.fail(
                "grains.distribution",
                format!(
                    "\"{distribution}\" draws the sizes of the deposited grains, not of explicit \
                     grains (give each its radius)"
                ),
            ));
        }
        let settle = protocol::settle(&c, raw.settle, &time.stop, time.static_kinetic)?;
        let cell = tables::cell(&c, raw.cell, &domain)?;
        let outflow = outflow::outflow(&c, raw.outflow)?;
        let spec = RunSpec {
            grains: GrainsSpec {
                count,
                diameter,
                seed: seed as u64,
                jitter,
                source: source.into(),
                file: g.file,
                distribution,
                size_ratio,
                large_fraction,
                spread,
            },
            material,
            contact,
            domain,
            floor,
            time,
            output,
            deposit,
            settle,
            cell,
            outflow,
            walls,
            bodies,
            start: start::StartSpec::from_raw(raw.start),
            explicit,
            path: path.to_path_buf(),
        };
        tables::across_tables(&c, &spec)?;
        outflow::across(&c, &spec)?;
        Ok(spec)
    }

    /// The top of the floor: 0, or the rough floor's grain diameter.
    pub fn floor_top(&self) -> f64 {
        if self.domain.floor == "rough" {
            self.grains.diameter * self.floor.roughness.unwrap_or(1.0)
        } else {
            0.0
        }
    }

    /// The gas deposit's grains (random sequential addition), if it finds room: in a
    /// bi-periodic cell, the whole cell filled.
    fn gas(&self) -> Option<Vec<GrainInit>> {
        if let Some(h) = self.domain.height {
            return deposit::cell_gas(
                &self.grains.diameters(),
                self.domain.width,
                h,
                self.grains.seed,
            );
        }
        deposit::gas_sized(
            &self.grains.diameters(),
            self.domain.width,
            self.floor_top(),
            self.deposit.gas_fraction.unwrap_or(protocol::GAS_FRACTION),
            self.grains.seed,
        )
    }

    /// The rain of a rain deposit.
    pub fn rain(&self) -> Option<deposit::Rain> {
        (self.deposit.protocol == "rain").then(|| deposit::Rain {
            count: self.grains.count,
            diameter: self.grains.diameter,
            width: self.domain.width,
            drop_height: self
                .deposit
                .drop_height
                .unwrap_or(protocol::RAIN_DROP_HEIGHT),
            entry_speed: self.deposit.entry_speed.unwrap_or(0.0),
            rate: self.deposit.rate.unwrap_or(protocol::RAIN_RATE),
            floor_top: self.floor_top(),
            seed: self.grains.seed,
            source: self
                .deposit
                .source_x
                .zip(self.deposit.source_width)
                .map(|(x, w)| [x, w]),
            sizes: self.grains.sizes(),
        })
    }

    /// The largest grain diameter (m): of the explicit grains, or the largest the size
    /// distribution draws.
    pub fn max_diameter(&self) -> f64 {
        self.explicit.iter().map(|g| 2.0 * g.radius).fold(
            if self.explicit.is_empty() {
                self.grains.sizes().max_diameter(self.grains.diameter)
            } else {
                0.0
            },
            f64::max,
        )
    }

    /// The grains' material.
    pub fn grain_material(&self) -> Material {
        Material {
            density: self.material.density,
            youngs_modulus: self.material.youngs_modulus,
            poisson_ratio: self.material.poisson_ratio,
            friction: self.material.friction,
            rolling_friction: self.material.rolling_friction,
        }
    }

    /// The initial grains: the floor's fixed grains (rough floor) first, then the
    /// deposited or explicit grains.
    pub fn initial_grains(&self) -> Vec<GrainInit> {
        let mut out = Vec::new();
        let y0 = self.floor_top();
        if self.domain.floor == "rough" {
            out.extend(deposit::rough_floor(y0, self.domain.width));
        }
        if self.grains.source != "lattice" {
            out.extend(self.explicit.iter().copied());
        } else if self.deposit.protocol == "rain" {
            // the rain's grains enter during the run
        } else if self.deposit.protocol == "gas" {
            out.extend(self.gas().unwrap_or_default());
        } else {
            out.extend(deposit::lattice_sized(
                &self.grains.diameters(),
                self.domain.width,
                y0,
                self.grains.jitter,
                self.grains.seed,
            ));
        }
        out
    }

    /// A fingerprint of everything that determines the run (for checkpoints).
    pub fn fingerprint(&self) -> u32 {
        let mut h = crc32fast::Hasher::new();
        h.update(serde_json::to_string(self).unwrap_or_default().as_bytes());
        for g in &self.explicit {
            for v in [g.x, g.y, g.vx, g.vy, g.omega, g.radius] {
                h.update(&v.to_le_bytes());
            }
            h.update(&[g.fixed as u8]);
        }
        h.finalize()
    }
}

fn resolve(config: &Path, file: &str) -> PathBuf {
    let p = Path::new(file);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        config.parent().unwrap_or(Path::new(".")).join(p)
    }
}

/// The columns of a `[grains] file`: `x,y,radius`, optionally `vx,vy,omega` (0 when absent)
/// and `fixed` (0/1, false when absent), in any order; `id` and `mass` are accepted and not
/// read, so that a run's grains.csv can start another run (the mass follows from the
/// density). Any other column is an error naming it.
pub const GRAIN_FILE_COLUMNS: Columns = Columns {
    required: &["x", "y", "radius"],
    optional: &["vx", "vy", "omega", "fixed"],
    unused: &["id", "mass"],
    others_allowed: false,
};

/// Reads explicit grains from a CSV file with the columns [`GRAIN_FILE_COLUMNS`], through the
/// analysis' table reader (the one reader of grains.csv).
pub fn read_grain_csv(path: &Path) -> Result<Vec<GrainInit>, RunError> {
    let mut t = Table::open(path, GRAIN_FILE_COLUMNS).map_err(RunError::from_table)?;
    let mut out = Vec::new();
    t.for_each(|r| {
        let radius = r.f64("radius")?;
        if radius <= 0.0 {
            return Err(r.err(
                "radius",
                format!("expected a positive number, found {radius}"),
            ));
        }
        out.push(GrainInit {
            x: r.f64("x")?,
            y: r.f64("y")?,
            vx: r.parse_or("vx", 0.0, table::finite)?,
            vy: r.parse_or("vy", 0.0, table::finite)?,
            omega: r.parse_or("omega", 0.0, table::finite)?,
            radius,
            fixed: r.parse_or("fixed", false, table::boolean)?,
        });
        Ok(())
    })
    .map_err(RunError::from_table)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loading run started `--from` another reads that run's configuration back from its
    /// run.json and checks the checkpoint's fingerprint against it: every number must come
    /// back with its bits (serde_json's `float_roundtrip`; without it 28.279059471229118
    /// came back as 28.27905947122912 and the checkpoint was refused).
    #[test]
    fn the_fingerprint_survives_run_json() {
        let text = "[grains]\ncount = 10\n[time]\nmax_time = 28.279059471229118\n\
                    stop_unused = 0\n";
        // the unknown key is refused: the configuration is strict
        assert!(RunSpec::from_str(text, Path::new("c.toml")).is_err());
        let text = "[grains]\ncount = 10\n[material]\nfriction = 0.30000000000000004\n\
                    [time]\nmax_time = 28.279059471229118\nstatic_window = 0.07000000000000001\n";
        let spec = RunSpec::from_str(text, Path::new("c.toml")).unwrap();
        let json = serde_json::to_string_pretty(&spec).unwrap();
        let value: serde_json::Value = serde_json::from_str(&json).unwrap();
        let back: RunSpec = serde_json::from_value(value).unwrap();
        assert_eq!(
            back.time.max_time.to_bits(),
            28.279059471229118f64.to_bits()
        );
        assert_eq!(back.fingerprint(), spec.fingerprint());
    }

    /// Walls and bodies of every motion come back from run.json as they went in (their
    /// motion written flat beside their other keys, read back through its own type).
    #[test]
    fn every_motion_survives_run_json() {
        let text = "[grains]\ncount = 10\n[domain]\nsides = \"walls\"\n\
            [[wall]]\npoint = [0.0, 0.05]\nnormal = [0.0, -1.0]\nmotion = \"servo\"\n\
            target = 1.0\ngain = 0.0010000000000000002\nmax_speed = 0.01\n\
            [[wall]]\npoint = [0.0, 0.06]\nnormal = [0.0, -1.0]\nmotion = \"oscillate\"\n\
            amplitude = 0.001\nfrequency = 10.000000000000002\n\
            [[wall]]\npoint = [0.0, 0.07]\nnormal = [0.0, -1.0]\nmotion = \"velocity\"\n\
            velocity = [0.0, -0.01]\n\
            [[body]]\ncentre = [0.01, 0.09]\nradius = 0.003\nmotion = \"servo\"\ntarget = 1.0\n\
            gain = 0.001\nmax_speed = 0.01\ndirection = [0.0, -2.0]\n\
            [[body]]\ncentre = [0.02, 0.09]\nradius = 0.003\nmotion = \"free\"\nmass = 0.01\n\
            [[body]]\ncentre = [0.02, 0.15]\nradius = 0.003\n";
        let spec = RunSpec::from_str(text, Path::new("c.toml")).unwrap();
        let names: Vec<&str> = spec.walls.iter().map(|w| w.motion.name()).collect();
        assert_eq!(names, ["fixed", "fixed", "servo", "oscillate", "velocity"]);
        let json = serde_json::to_value(&spec).unwrap();
        // flat, as the configuration writes them
        assert_eq!(json["walls"][2]["motion"], "servo");
        assert_eq!(json["walls"][2]["gain"], 0.0010000000000000002);
        assert!(json["walls"][2].get("direction").is_none());
        assert_eq!(
            json["walls"][3]["direction"],
            serde_json::json!([0.0, -1.0])
        );
        assert_eq!(
            json["bodies"][0]["direction"],
            serde_json::json!([0.0, -1.0])
        );
        assert_eq!(json["bodies"][1]["mass"], 0.01);
        assert_eq!(json["bodies"][2]["motion"], "fixed");
        let mut back: RunSpec = serde_json::from_str(&json.to_string()).unwrap();
        back.path = spec.path.clone(); // not written (the file it was read from)
        assert_eq!(back, spec);
        assert_eq!(back.fingerprint(), spec.fingerprint());
        assert_eq!(back.bodies[0].disc(1.0).axis, [0.0, -1.0]);
    }
}
