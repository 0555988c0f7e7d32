//! `[deposit]`, `[settle]` and the rough floor's `roughness`: how the pile is
//! prepared. Each section serializes to nothing at its default (the lattice
//! deposit, no settling aid, the rough floor of grains of diameter d), so a
//! configuration that uses none of these keys resolves, and is recorded in
//! run.json, exactly as before they existed (and finished piles are reused).

use super::raw::{RawDeposit, RawSettle};
use super::{Check, DomainSpec};
use crate::error::RunError;
use serde::{Deserialize, Serialize};

/// Deposition protocols accepted by `[deposit] protocol`.
pub const PROTOCOLS: [&str; 3] = ["lattice", "rain", "gas"];

/// `[deposit]`, resolved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DepositSpec {
    /// "lattice", "rain" or "gas".
    pub protocol: String,
    /// Rain: height of an entering grain's lowest point above the local top (in d).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drop_height: Option<f64>,
    /// Rain: downward entry speed (m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub entry_speed: Option<f64>,
    /// Rain: grains per second per metre of width.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
    /// Rain from a source (a heap): its centre x (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source_x: Option<f64>,
    /// Rain from a source: its width (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source_width: Option<f64>,
    /// Gas: initial area fraction φ₀.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gas_fraction: Option<f64>,
}

impl Default for DepositSpec {
    fn default() -> Self {
        DepositSpec {
            protocol: "lattice".into(),
            drop_height: None,
            entry_speed: None,
            rate: None,
            source_x: None,
            source_width: None,
            gas_fraction: None,
        }
    }
}

impl DepositSpec {
    /// Whether this is today's lattice deposit (then it is not serialized).
    pub fn is_lattice(&self) -> bool {
        *self == DepositSpec::default()
    }
}

/// When the damped phase of `[settle]` starts.
pub const DAMPING_STARTS: [&str; 2] = ["release", "arrest"];

/// `[settle] local_damping` of the default configuration (and `paper`'s default):
/// YADE's default γ.
pub const DEFAULT_LOCAL_DAMPING: f64 = 0.2;

/// `[settle] arrest_kinetic` when `damping_start = "arrest"` names none:
/// E_k/(N m g d) at which the pile counts as arrested (see docs/protocols.md
/// for the study that chose it).
pub const ARREST_KINETIC: f64 = 1e-5;

/// `[settle]`, resolved.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SettleSpec {
    /// Cundall local damping γ of the damped phase; 0 = no damped phase.
    pub local_damping: f64,
    /// "arrest": the damped phase starts once the pile has arrested (after an
    /// undamped phase); absent: at release (the damped phase first).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_start: Option<String>,
    /// With "arrest": the threshold of E_k/(N m g d).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arrest_kinetic: Option<f64>,
}

impl SettleSpec {
    /// Whether there is no settling aid (then it is not serialized).
    pub fn is_off(&self) -> bool {
        self.local_damping == 0.0
    }

    /// The threshold of the arrest, when the damped phase starts at arrest.
    pub fn arrest(&self) -> Option<f64> {
        (self.damping_start.as_deref() == Some("arrest"))
            .then(|| self.arrest_kinetic.unwrap_or(ARREST_KINETIC))
    }
}

/// Default rain entry height (in d above the local top).
pub const RAIN_DROP_HEIGHT: f64 = 1.0;
/// Default rain rate (grains per second per metre of width): 20 grains per
/// second per d of width at d = 2.5 mm, about one grain per column every 0.05 s
/// against a fall of 0.02 s from one diameter.
pub const RAIN_RATE: f64 = 8000.0;
/// Default gas area fraction (the LAMMPS peer's dilute gas).
pub const GAS_FRACTION: f64 = 0.34;

pub(super) fn deposit(
    c: &Check<'_>,
    raw: Option<RawDeposit>,
    counted: bool,
    domain: &super::DomainSpec,
    diameter: f64,
) -> Result<DepositSpec, RunError> {
    let r = raw.unwrap_or_default();
    let protocol = c.choice(
        "deposit.protocol",
        r.protocol.unwrap_or_else(|| "lattice".into()),
        &PROTOCOLS,
    )?;
    if protocol != "lattice" && !counted {
        return Err(c.fail(
            "deposit.protocol",
            format!("\"{protocol}\" deposits [grains] count grains: not used with explicit grains"),
        ));
    }
    let only = |key: &str, given: bool, proto: &str| -> Result<(), RunError> {
        if given && protocol != proto {
            return Err(c.fail(
                key,
                format!("only used with deposit.protocol = \"{proto}\", not \"{protocol}\""),
            ));
        }
        Ok(())
    };
    only("deposit.drop_height", r.drop_height.is_some(), "rain")?;
    only("deposit.entry_speed", r.entry_speed.is_some(), "rain")?;
    only("deposit.rate", r.rate.is_some(), "rain")?;
    only("deposit.gas_fraction", r.gas_fraction.is_some(), "gas")?;
    only("deposit.source_x", r.source_x.is_some(), "rain")?;
    only("deposit.source_width", r.source_width.is_some(), "rain")?;
    let rain = protocol == "rain";
    let gas = protocol == "gas";
    // a heap from a source: either key makes one (x at the middle, 1 d wide by default),
    // in a box whose x is not periodic
    let sourced = r.source_x.is_some() || r.source_width.is_some();
    if sourced && domain.periodic {
        let key = if r.source_x.is_some() {
            "deposit.source_x"
        } else {
            "deposit.source_width"
        };
        return Err(c.fail(
            key,
            "a rain from a source builds a heap on a floor wider than it: set [domain] \
             periodic = false"
                .into(),
        ));
    }
    let (source_x, source_width) = if sourced {
        let x = r.source_x.unwrap_or(0.5 * domain.width);
        let x = c.num(
            "deposit.source_x",
            x,
            (0.0..=domain.width).contains(&x),
            "an x within [0, domain.width]",
        )?;
        let w = c.positive("deposit.source_width", r.source_width.unwrap_or(diameter))?;
        (Some(x), Some(w))
    } else {
        (None, None)
    };
    Ok(DepositSpec {
        source_x,
        source_width,
        drop_height: rain
            .then(|| {
                c.non_negative(
                    "deposit.drop_height",
                    r.drop_height.unwrap_or(RAIN_DROP_HEIGHT),
                )
            })
            .transpose()?,
        entry_speed: rain
            .then(|| c.non_negative("deposit.entry_speed", r.entry_speed.unwrap_or(0.0)))
            .transpose()?,
        rate: rain
            .then(|| c.positive("deposit.rate", r.rate.unwrap_or(RAIN_RATE)))
            .transpose()?,
        // a bi-periodic cell's gas fills the cell: its fraction is the cell's
        gas_fraction: (gas && !cell_gas(c, domain, r.gas_fraction.is_some())?)
            .then(|| {
                let f = r.gas_fraction.unwrap_or(GAS_FRACTION);
                c.num(
                    "deposit.gas_fraction",
                    f,
                    f > 0.0 && f <= 0.45,
                    "an area fraction in (0, 0.45] (random sequential addition jams near 0.547)",
                )
            })
            .transpose()?,
        protocol,
    })
}

pub(super) fn settle(
    c: &Check<'_>,
    raw: Option<RawSettle>,
    stop: &str,
    static_kinetic: f64,
) -> Result<SettleSpec, RunError> {
    let raw = raw.unwrap_or_default();
    let g = raw.local_damping.unwrap_or(0.0);
    let local_damping = c.num(
        "settle.local_damping",
        g,
        (0.0..1.0).contains(&g),
        "a damping fraction γ in [0, 1)",
    )?;
    if local_damping > 0.0 && stop != "static" {
        return Err(c.fail(
            "settle.local_damping",
            format!("the damped phase ends when the static rule holds: needs time.stop = \"static\", got \"{stop}\" (for a run to max_time set local_damping = 0 or remove [settle])"),
        ));
    }
    let start = raw
        .damping_start
        .map(|s| c.choice("settle.damping_start", s, &DAMPING_STARTS))
        .transpose()?;
    let arrest = start.as_deref() == Some("arrest");
    let arrest_kinetic = match raw.arrest_kinetic {
        Some(_) if !arrest => {
            return Err(c.fail(
                "settle.arrest_kinetic",
                "only used with settle.damping_start = \"arrest\"".to_string(),
            ))
        }
        Some(k) => Some(c.num(
            "settle.arrest_kinetic",
            k,
            k.is_finite() && k > static_kinetic,
            &format!(
                "a mean kinetic energy per grain in m g d above time.static_kinetic ({static_kinetic:e})"
            ),
        )?),
        None => None,
    };
    if local_damping == 0.0 {
        // no damped phase: when it would start does not matter (and is not recorded)
        return Ok(SettleSpec::default());
    }
    Ok(SettleSpec {
        local_damping,
        // "release" is the meaning of an absent key: recorded as absent
        damping_start: start.filter(|s| s == "arrest"),
        arrest_kinetic: arrest.then_some(arrest_kinetic.unwrap_or(ARREST_KINETIC)),
    })
}

pub(super) fn roughness(
    c: &Check<'_>,
    raw: Option<f64>,
    floor: &str,
) -> Result<Option<f64>, RunError> {
    match raw {
        None => Ok(None),
        Some(_) if floor != "rough" => Err(c.fail(
            "floor.roughness",
            format!("only used with domain.floor = \"rough\", not \"{floor}\""),
        )),
        Some(v) => c
            .num(
                "floor.roughness",
                v,
                v > 0.0 && v <= 2.0,
                "the rough floor's grain diameter in d, in (0, 2]",
            )
            .map(Some),
    }
}

/// Whether the gas fills a bi-periodic cell (then `deposit.gas_fraction` is refused).
fn cell_gas(c: &Check, domain: &DomainSpec, fraction_given: bool) -> Result<bool, RunError> {
    if domain.periodic_y && fraction_given {
        return Err(c.fail(
            "deposit.gas_fraction",
            "in a bi-periodic cell the gas fills the cell: its fraction is set by grains.count, \
             domain.width and domain.height; remove gas_fraction"
                .into(),
        ));
    }
    Ok(domain.periodic_y)
}

#[cfg(test)]
mod tests {
    use crate::config::RunSpec;
    use std::path::Path;

    /// `run.json`'s "config" written by the binary before these keys existed
    /// (commit 0cde287) for the configuration below.
    const BEFORE: &str = r#"{"grains":{"count":400,"diameter":0.0025,"seed":3,"jitter":0.1,"source":"lattice","file":null},"material":{"density":2650.0,"youngs_modulus":100000000.0,"poisson_ratio":0.3,"friction":0.5,"restitution":0.5},"contact":{"tangential":"mindlin-deresiewicz","tangential_damping":0.0,"linear_stiffness":null,"linear_reference_overlap":2.5e-06,"damping":"tsuji"},"domain":{"width":0.05,"periodic":true,"floor":"flat","gravity":9.8},"floor":{"rigid":false,"youngs_modulus":100000000.0,"poisson_ratio":0.3,"friction":0.5},"time":{"step_fraction":0.2,"max_time":0.3,"stop":"static","static_kinetic":1e-07,"static_unbalanced":0.001,"static_window":0.05,"static_max_imbalance":null,"check_every":100},"output":{"checkpoint_every":60.0,"trace":false}}"#;

    /// The default configuration's `[settle]` is the constants' (which `paper`'s flags
    /// and an absent `arrest_kinetic` use).
    #[test]
    fn the_default_configuration_damps_after_the_arrest() {
        let spec = RunSpec::from_str(crate::config::DEFAULT_TOML, Path::new("d")).unwrap();
        let s = &spec.settle;
        assert_eq!(s.local_damping, super::DEFAULT_LOCAL_DAMPING);
        assert_eq!(s.damping_start.as_deref(), Some("arrest"));
        assert_eq!(s.arrest_kinetic, Some(super::ARREST_KINETIC));
        assert_eq!(s.arrest(), Some(super::ARREST_KINETIC));
    }

    const CONFIG: &str = "[grains]\ncount = 400\nseed = 3\n[material]\nfriction = 0.5\n\
                          [domain]\nwidth = 0.05\n[time]\nmax_time = 0.3\nstop = \"static\"\n";

    fn config_json(text: &str) -> serde_json::Value {
        let spec = RunSpec::from_str(text, Path::new("t.toml")).unwrap();
        serde_json::to_value(&spec).unwrap()
    }

    /// A configuration without the protocol keys, or naming only their defaults,
    /// serializes exactly as before they existed (so `paper` reuses finished
    /// piles and checkpoints keep their fingerprints).
    #[test]
    fn configs_without_protocol_keys_serialize_as_before() {
        let before: serde_json::Value = serde_json::from_str(BEFORE).unwrap();
        assert_eq!(config_json(CONFIG), before);
        let named =
            format!("{CONFIG}[deposit]\nprotocol = \"lattice\"\n[settle]\nlocal_damping = 0\n");
        assert_eq!(config_json(&named), before);
        let a = RunSpec::from_str(CONFIG, Path::new("t.toml")).unwrap();
        let b = RunSpec::from_str(&named, Path::new("t.toml")).unwrap();
        assert_eq!(a.fingerprint(), b.fingerprint());
        // the default configuration (the paper's pile) has the same fields (values
        // aside), and its [settle] (damping after the arrest); forcechain-paper checks
        // that its piles have the default's fields
        let paper = config_json(crate::config::DEFAULT_TOML);
        let keys = |v: &serde_json::Value| -> Vec<String> {
            v.as_object()
                .unwrap()
                .iter()
                .flat_map(|(k, s)| {
                    s.as_object()
                        .unwrap()
                        .keys()
                        .map(move |f| format!("{k}.{f}"))
                })
                .collect()
        };
        let mut expected = keys(&before);
        expected.extend(
            ["arrest_kinetic", "damping_start", "local_damping"].map(|k| format!("settle.{k}")),
        );
        expected.sort();
        let mut got = keys(&paper);
        got.sort();
        assert_eq!(got, expected);
    }

    /// The protocol keys appear in the record when used.
    #[test]
    fn protocol_keys_are_recorded_when_used() {
        let rain = config_json(&format!("{CONFIG}[deposit]\nprotocol = \"rain\"\n"));
        assert_eq!(rain["deposit"]["protocol"], "rain");
        assert_eq!(rain["deposit"]["drop_height"], super::RAIN_DROP_HEIGHT);
        assert_eq!(rain["deposit"]["rate"], super::RAIN_RATE);
        assert!(rain["deposit"].get("gas_fraction").is_none());
        let settle = config_json(&format!("{CONFIG}[settle]\nlocal_damping = 0.7\n"));
        assert_eq!(settle["settle"]["local_damping"], 0.7);
    }
}
