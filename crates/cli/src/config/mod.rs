//! Configuration in two stages: [`raw`] mirrors the TOML file; [`RunSpec`] is the
//! validated, fully resolved configuration (every default filled in), which is
//! what `run.json` records and what a checkpoint is tied to.

pub mod edit;
pub mod protocol;
pub mod raw;

use crate::error::CliError;
use forcechain_analysis::table::{self, Columns, Table};
use forcechain_core::{deposit, GrainInit, Material};
pub use protocol::{DepositSpec, SettleSpec};
use raw::RawConfig;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The commented default configuration (the paper's pile).
pub const DEFAULT_TOML: &str = include_str!("default.toml");

/// Tangential law names accepted by `[contact] tangential`.
pub const LAWS: [&str; 4] = [
    "mindlin-deresiewicz",
    "mindlin-no-slip",
    "linear-coulomb",
    "mindlin-deresiewicz-exact",
];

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
    /// e.
    pub restitution: f64,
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
    /// "static" or "max_time".
    pub stop: String,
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
    /// Explicit grains (from `[[grain]]` or the CSV file); not echoed in run.json.
    #[serde(skip)]
    pub explicit: Vec<GrainInit>,
}

struct Check<'a> {
    path: &'a Path,
}

impl Check<'_> {
    fn fail(&self, key: &str, message: String) -> CliError {
        CliError::Invalid {
            path: self.path.to_path_buf(),
            key: key.to_string(),
            message,
        }
    }

    fn num(&self, key: &str, v: f64, ok: bool, expected: &str) -> Result<f64, CliError> {
        if v.is_finite() && ok {
            Ok(v)
        } else {
            Err(self.fail(key, format!("expected {expected}, got {v}")))
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<f64, CliError> {
        self.num(key, v, v > 0.0, "a positive number")
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<f64, CliError> {
        self.num(key, v, v >= 0.0, "a number ≥ 0")
    }

    fn poisson(&self, key: &str, v: f64) -> Result<f64, CliError> {
        self.num(key, v, v > -1.0 && v < 0.5, "a Poisson ratio in (−1, 0.5)")
    }

    fn choice(&self, key: &str, v: String, allowed: &[&str]) -> Result<String, CliError> {
        if allowed.contains(&v.as_str()) {
            Ok(v)
        } else {
            Err(self.fail(key, format!("expected one of {allowed:?}, got \"{v}\"")))
        }
    }
}

impl RunSpec {
    /// Reads and validates a configuration file.
    pub fn from_file(path: &Path) -> Result<RunSpec, CliError> {
        let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_str(&text, path)
    }

    /// Parses and validates configuration text; `path` names it in errors and
    /// anchors relative file names.
    pub fn from_str(text: &str, path: &Path) -> Result<RunSpec, CliError> {
        let raw: RawConfig = toml::from_str(text).map_err(|e| CliError::Parse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        Self::validate(raw, path)
    }

    fn validate(raw: RawConfig, path: &Path) -> Result<RunSpec, CliError> {
        let c = Check { path };
        let g = raw.grains.unwrap_or_default();
        let m = raw.material.unwrap_or_default();
        let k = raw.contact.unwrap_or_default();
        let d = raw.domain.unwrap_or_default();
        let f = raw.floor.unwrap_or_default();
        let t = raw.time.unwrap_or_default();
        let o = raw.output.unwrap_or_default();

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
        let material = MaterialSpec {
            density: c.positive("material.density", m.density.unwrap_or(2650.0))?,
            youngs_modulus: c
                .positive("material.youngs_modulus", m.youngs_modulus.unwrap_or(100e6))?,
            poisson_ratio: c.poisson("material.poisson_ratio", m.poisson_ratio.unwrap_or(0.3))?,
            friction: c.non_negative("material.friction", m.friction.unwrap_or(0.5))?,
            restitution: {
                let e = m.restitution.unwrap_or(0.5);
                c.num(
                    "material.restitution",
                    e,
                    e > 0.0 && e <= 1.0,
                    "a restitution in (0, 1]",
                )?
            },
        };
        let tangential = c.choice(
            "contact.tangential",
            k.tangential.unwrap_or_else(|| LAWS[0].to_string()),
            &LAWS,
        )?;
        let contact = ContactSpec {
            tangential,
            tangential_damping: c.non_negative(
                "contact.tangential_damping",
                k.tangential_damping.unwrap_or(0.0),
            )?,
            linear_stiffness: k
                .linear_stiffness
                .map(|v| c.positive("contact.linear_stiffness", v))
                .transpose()?,
            linear_reference_overlap: c.positive(
                "contact.linear_reference_overlap",
                k.linear_reference_overlap.unwrap_or(1e-3 * diameter),
            )?,
            damping: c.choice(
                "contact.damping",
                k.damping.unwrap_or_else(|| "tsuji".into()),
                &["tsuji", "tsuji-lammps2022"],
            )?,
        };
        let periodic = d.periodic.unwrap_or(true);
        let domain = DomainSpec {
            width: c.positive("domain.width", d.width.unwrap_or(0.25))?,
            periodic,
            floor: c.choice(
                "domain.floor",
                d.floor.unwrap_or_else(|| "flat".into()),
                &["flat", "rough", "none"],
            )?,
            gravity: c.non_negative("domain.gravity", d.gravity.unwrap_or(9.8))?,
        };
        let floor = FloorSpec {
            rigid: f.rigid.unwrap_or(false),
            youngs_modulus: c.positive(
                "floor.youngs_modulus",
                f.youngs_modulus.unwrap_or(material.youngs_modulus),
            )?,
            poisson_ratio: c.poisson(
                "floor.poisson_ratio",
                f.poisson_ratio.unwrap_or(material.poisson_ratio),
            )?,
            friction: c.non_negative("floor.friction", f.friction.unwrap_or(material.friction))?,
            roughness: protocol::roughness(&c, f.roughness, &domain.floor)?,
        };
        let stop = c.choice(
            "time.stop",
            t.stop.unwrap_or_else(|| "static".into()),
            &["static", "max_time"],
        )?;
        let step_fraction = t.step_fraction.unwrap_or(0.2);
        let time = TimeSpec {
            step_fraction: c.num(
                "time.step_fraction",
                step_fraction,
                step_fraction > 0.0 && step_fraction <= 1.0,
                "a fraction of the Rayleigh time in (0, 1]",
            )?,
            max_time: c.positive("time.max_time", t.max_time.unwrap_or(60.0))?,
            stop,
            static_kinetic: c.positive("time.static_kinetic", t.static_kinetic.unwrap_or(1e-7))?,
            static_unbalanced: c.positive(
                "time.static_unbalanced",
                t.static_unbalanced.unwrap_or(1e-3),
            )?,
            static_window: c.non_negative("time.static_window", t.static_window.unwrap_or(0.05))?,
            static_max_imbalance: t
                .static_max_imbalance
                .map(|v| c.positive("time.static_max_imbalance", v))
                .transpose()?,
            check_every: {
                let n = t.check_every.unwrap_or(100);
                if n < 1 {
                    return Err(c.fail(
                        "time.check_every",
                        format!("expected an integer ≥ 1, got {n}"),
                    ));
                }
                n as u64
            },
        };
        let output = OutputSpec {
            checkpoint_every: c.positive(
                "output.checkpoint_every",
                o.checkpoint_every.unwrap_or(60.0),
            )?,
            trace: o.trace.unwrap_or(false),
        };

        // Grains: `[[grain]]` tables, a CSV file, or a deposited lattice.
        let (source, explicit, count) = match (raw.grain, &g.file) {
            (Some(_), Some(_)) => {
                return Err(c.fail(
                    "grain",
                    "give either [[grain]] tables or grains.file, not both".into(),
                ))
            }
            (Some(list), None) => {
                let mut out = Vec::new();
                for (n, r) in list.iter().enumerate() {
                    let key = |k: &str| format!("grain[{n}].{k}");
                    let radius = c.positive(&key("radius"), r.radius.unwrap_or(0.5 * diameter))?;
                    out.push(GrainInit {
                        x: c.num(&key("x"), r.x, true, "a number")?,
                        y: c.num(&key("y"), r.y, true, "a number")?,
                        vx: c.num(&key("vx"), r.vx.unwrap_or(0.0), true, "a number")?,
                        vy: c.num(&key("vy"), r.vy.unwrap_or(0.0), true, "a number")?,
                        omega: c.num(&key("omega"), r.omega.unwrap_or(0.0), true, "a number")?,
                        radius,
                        fixed: r.fixed.unwrap_or(false),
                    });
                }
                ("table", out, 0)
            }
            (None, Some(file)) => {
                let p = resolve(path, file);
                ("file", read_grain_csv(&p)?, 0)
            }
            (None, None) => {
                let n = g.count.unwrap_or(12000);
                if n < 1 {
                    return Err(c.fail("grains.count", format!("expected an integer ≥ 1, got {n}")));
                }
                ("lattice", Vec::new(), n as usize)
            }
        };
        if g.count.is_some() && source != "lattice" {
            return Err(c.fail(
                "grains.count",
                "not used with explicit grains: remove it".into(),
            ));
        }
        if source != "lattice" && explicit.is_empty() {
            return Err(c.fail("grain", "no grains given".into()));
        }
        let deposit = protocol::deposit(&c, raw.deposit, source == "lattice")?;
        let settle = protocol::settle(&c, raw.settle, &time.stop, time.static_kinetic)?;
        let spec = RunSpec {
            grains: GrainsSpec {
                count,
                diameter,
                seed: seed as u64,
                jitter,
                source: source.into(),
                file: g.file,
            },
            material,
            contact,
            domain,
            floor,
            time,
            output,
            deposit,
            settle,
            explicit,
        };
        if spec.domain.periodic {
            for (n, gr) in spec.explicit.iter().enumerate() {
                if gr.x < 0.0 || gr.x >= spec.domain.width {
                    return Err(c.fail(
                        &format!("grain[{n}].x"),
                        format!(
                            "expected x in [0, domain.width = {}), got {}",
                            spec.domain.width, gr.x
                        ),
                    ));
                }
            }
        }
        if spec.domain.periodic && spec.domain.width < 3.0 * diameter.max(spec.max_diameter()) {
            return Err(c.fail(
                "domain.width",
                format!(
                    "expected at least 3 grain diameters, got {}",
                    spec.domain.width
                ),
            ));
        }
        if spec.deposit.protocol == "gas" && spec.gas().is_none() {
            return Err(c.fail(
                "deposit.gas_fraction",
                "random sequential addition found no free place for some grain: expected a lower fraction".into(),
            ));
        }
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

    /// The gas deposit's grains (random sequential addition), if it finds room.
    fn gas(&self) -> Option<Vec<GrainInit>> {
        deposit::gas(
            self.grains.count,
            self.grains.diameter,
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
        })
    }

    /// The largest grain diameter (m).
    pub fn max_diameter(&self) -> f64 {
        self.explicit.iter().map(|g| 2.0 * g.radius).fold(
            if self.explicit.is_empty() {
                self.grains.diameter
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
        }
    }

    /// The initial grains: the floor's fixed grains (rough floor) first, then the
    /// deposited or explicit grains.
    pub fn initial_grains(&self) -> Vec<GrainInit> {
        let d = self.grains.diameter;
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
            out.extend(deposit::lattice(
                self.grains.count,
                d,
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
pub fn read_grain_csv(path: &Path) -> Result<Vec<GrainInit>, CliError> {
    let mut t = Table::open(path, GRAIN_FILE_COLUMNS).map_err(CliError::from_table)?;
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
    .map_err(CliError::from_table)?;
    Ok(out)
}
