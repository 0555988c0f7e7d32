//! The walls beside the floor: `[domain] sides = "walls"` (two walls at x = 0 and
//! x = width, of the `[side_walls]` material, and no periodicity) and `[[wall]]`
//! tables (a line through `point` with `normal` pointing into the grains, a material,
//! a prescribed motion), resolved into [`WallSpec`]s in that order: the side walls
//! first (walls 0 and 1), then the tables. Wall k is j = −2 − k in contacts.csv.

use super::{Check, DomainSpec, MaterialSpec};
use crate::error::RunError;
use forcechain_core::{Material, Wall, WallMotion};
use serde::{Deserialize, Serialize};

/// `[[wall]]` as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWall {
    /// A point of the wall at t = 0 (m).
    pub point: Option<[f64; 2]>,
    /// A segment's first end at t = 0 (m), with `to` (instead of `point` and `normal`).
    pub from: Option<[f64; 2]>,
    /// A segment's second end at t = 0 (m).
    pub to: Option<[f64; 2]>,
    /// Normal pointing into the grains (normalised).
    pub normal: Option<[f64; 2]>,
    /// Infinitely stiff.
    pub rigid: Option<bool>,
    /// E (Pa); default the grains'.
    pub youngs_modulus: Option<f64>,
    /// ν; default the grains'.
    pub poisson_ratio: Option<f64>,
    /// μ grain–wall; default the grains'.
    pub friction: Option<f64>,
    /// μ_r grain–wall; default the grains'.
    pub rolling_friction: Option<f64>,
    /// "fixed" (default), "velocity", "oscillate" or "servo".
    pub motion: Option<String>,
    /// velocity: (v_x, v_y) (m/s).
    pub velocity: Option<[f64; 2]>,
    /// servo: the normal force to hold (N).
    pub target: Option<f64>,
    /// servo: the normal stress to hold (N/m: force per unit length of a wall spanning
    /// the periodic width), instead of `target`.
    pub target_stress: Option<f64>,
    /// servo: gain G (m/(s·N)).
    pub gain: Option<f64>,
    /// servo: speed limit (m/s).
    pub max_speed: Option<f64>,
    /// oscillate: amplitude (m).
    pub amplitude: Option<f64>,
    /// oscillate: frequency (Hz).
    pub frequency: Option<f64>,
    /// oscillate, spring: direction (normalised).
    pub direction: Option<[f64; 2]>,
    /// spring: k (N/m).
    pub stiffness: Option<f64>,
    /// spring: the dashpot c (N s/m) beside it.
    pub damping: Option<f64>,
    /// spring: the wall's mass m (kg).
    pub mass: Option<f64>,
    /// spring: the anchor's speed v (m/s).
    pub speed: Option<f64>,
}

/// `[side_walls]` as written: the material of the walls of `sides = "walls"`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSideWalls {
    /// Infinitely stiff.
    pub rigid: Option<bool>,
    /// E (Pa); default the grains'.
    pub youngs_modulus: Option<f64>,
    /// ν; default the grains'.
    pub poisson_ratio: Option<f64>,
    /// μ grain–wall; default the grains'.
    pub friction: Option<f64>,
    /// μ_r grain–wall; default the grains'.
    pub rolling_friction: Option<f64>,
}

/// A wall, resolved (run.json's `config.walls[]`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WallSpec {
    /// A point of the wall at t = 0 (m); a segment's first end (`from`).
    pub point: [f64; 2],
    /// Unit normal pointing into the grains; a segment's: (to − from) turned by +90°.
    pub normal: [f64; 2],
    /// A segment's second end at t = 0 (m), `None` for a line (written only for a segment).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<[f64; 2]>,
    /// Infinitely stiff.
    pub rigid: bool,
    /// E (Pa).
    pub youngs_modulus: f64,
    /// ν.
    pub poisson_ratio: f64,
    /// μ grain–wall.
    pub friction: f64,
    /// μ_r grain–wall (recorded when not 0).
    #[serde(default, skip_serializing_if = "super::is_zero")]
    pub rolling_friction: f64,
    /// How it moves: `motion` and the keys of that motion, written beside the others.
    #[serde(flatten)]
    pub motion: Motion,
}

/// A wall's or a body's motion, resolved: run.json writes `motion` (its name) and the keys
/// it uses beside the table's other keys, as the configuration does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "motion", rename_all = "lowercase")]
pub enum Motion {
    /// At rest.
    Fixed,
    /// Constant velocity from t = 0.
    Velocity {
        /// (v_x, v_y) (m/s).
        velocity: [f64; 2],
    },
    /// A sin(2π f t) d about its start.
    Oscillate {
        /// A (m).
        amplitude: f64,
        /// f (Hz).
        frequency: f64,
        /// The unit direction d.
        direction: [f64; 2],
    },
    /// Force-controlled (see [`WallMotion::Servo`]).
    Servo {
        /// A body's unit direction it pushes along (a wall pushes along its normal).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        direction: Option<[f64; 2]>,
        /// A wall's target stress σ (N/m) when given so: `target` is then σ W, W the
        /// width it spans.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        target_stress: Option<f64>,
        /// The force to hold (N).
        target: f64,
        /// G (m/(s·N)).
        gain: f64,
        /// The speed limit (m/s).
        max_speed: f64,
    },
    /// A body only: moves under gravity and the grains' force.
    Free {
        /// m (kg).
        mass: f64,
    },
    /// Pulled through a spring by an anchor moving at `speed` along `direction` (see
    /// [`WallMotion::Spring`]).
    Spring {
        /// k (N/m).
        stiffness: f64,
        /// c (N s/m), 0 for none (recorded when not 0).
        #[serde(default, skip_serializing_if = "super::is_zero")]
        damping: f64,
        /// m (kg).
        mass: f64,
        /// The anchor's speed v (m/s).
        speed: f64,
        /// The unit direction d.
        direction: [f64; 2],
    },
}

impl Motion {
    /// The name in configuration files (`motion = "…"`).
    pub fn name(&self) -> &'static str {
        match self {
            Motion::Fixed => "fixed",
            Motion::Velocity { .. } => "velocity",
            Motion::Oscillate { .. } => "oscillate",
            Motion::Servo { .. } => "servo",
            Motion::Free { .. } => "free",
            Motion::Spring { .. } => "spring",
        }
    }

    /// The engine's motion.
    pub fn engine(&self) -> WallMotion {
        match *self {
            Motion::Fixed => WallMotion::Fixed,
            Motion::Velocity { velocity } => WallMotion::Velocity { v: velocity },
            Motion::Oscillate {
                amplitude,
                frequency,
                direction,
            } => WallMotion::Oscillate {
                amplitude,
                frequency,
                direction,
            },
            Motion::Servo {
                target,
                gain,
                max_speed,
                ..
            } => WallMotion::Servo {
                target,
                gain,
                max_speed,
            },
            Motion::Free { mass } => WallMotion::Free { mass },
            Motion::Spring {
                stiffness,
                damping,
                mass,
                speed,
                direction,
            } => WallMotion::Spring {
                stiffness,
                damping,
                mass,
                speed,
                direction,
            },
        }
    }
}

/// Wall motions accepted by `[[wall]] motion`.
pub const MOTIONS: [&str; 5] = ["fixed", "velocity", "oscillate", "servo", "spring"];

/// Body motions accepted by `[[body]] motion`.
pub const BODY_MOTIONS: [&str; 6] = ["fixed", "velocity", "oscillate", "servo", "free", "spring"];

impl WallSpec {
    /// The engine's wall (material density: the grains', unused by a wall).
    pub fn wall(&self, density: f64) -> Wall {
        let material = Material {
            density,
            youngs_modulus: if self.rigid {
                f64::INFINITY
            } else {
                self.youngs_modulus
            },
            poisson_ratio: self.poisson_ratio,
            friction: self.friction,
            rolling_friction: self.rolling_friction,
        };
        Wall {
            point: self.point,
            normal: self.normal,
            end: self.to,
            material,
            motion: self.motion.engine(),
        }
    }
}

/// The motion keys of a `[[wall]]` or `[[body]]` table, as written.
pub(super) struct RawMotion {
    pub motion: Option<String>,
    pub velocity: Option<[f64; 2]>,
    pub amplitude: Option<f64>,
    pub frequency: Option<f64>,
    pub direction: Option<[f64; 2]>,
    pub target: Option<f64>,
    pub gain: Option<f64>,
    pub max_speed: Option<f64>,
    pub mass: Option<f64>,
    pub stiffness: Option<f64>,
    pub damping: Option<f64>,
    pub speed: Option<f64>,
}

/// What moves: a wall (a servo along its normal, no free motion) or a body (a servo
/// along its `direction`, and `free` with a `mass`).
#[derive(Clone, Copy, PartialEq)]
pub(super) enum Mover {
    Wall,
    Body,
}

/// Checks table `t`'s motion keys: the motion named, the keys it needs present and
/// valid, the keys it does not use absent. `normal` is an oscillation's default
/// direction.
pub(super) fn motion(
    c: &Check,
    t: &str,
    w: RawMotion,
    normal: [f64; 2],
    mover: Mover,
) -> Result<Motion, RunError> {
    let key = |name: &str| format!("{t}.{name}");
    let allowed: &[&str] = match mover {
        Mover::Wall => &MOTIONS,
        Mover::Body => &BODY_MOTIONS,
    };
    let motion = c.choice(
        &key("motion"),
        w.motion.unwrap_or_else(|| "fixed".into()),
        allowed,
    )?;
    let unused = |name: &str, given: bool| -> Result<(), RunError> {
        if given {
            Err(c.fail(
                &key(name),
                format!("not used with motion = \"{motion}\": remove it"),
            ))
        } else {
            Ok(())
        }
    };
    let need = |name: &str, v: Option<f64>| {
        v.ok_or_else(|| c.fail(&key(name), format!("missing for motion = \"{motion}\"")))
    };
    let servo = motion == "servo";
    unused("target", !servo && w.target.is_some())?;
    unused("gain", !servo && w.gain.is_some())?;
    unused("max_speed", !servo && w.max_speed.is_some())?;
    let spring = motion == "spring";
    unused("mass", motion != "free" && !spring && w.mass.is_some())?;
    unused("stiffness", !spring && w.stiffness.is_some())?;
    unused("damping", !spring && w.damping.is_some())?;
    unused("speed", !spring && w.speed.is_some())?;
    unused("velocity", motion != "velocity" && w.velocity.is_some())?;
    let directed = motion == "oscillate" || spring || (servo && mover == Mover::Body);
    unused("direction", !directed && w.direction.is_some())?;
    unused("amplitude", motion != "oscillate" && w.amplitude.is_some())?;
    unused("frequency", motion != "oscillate" && w.frequency.is_some())?;
    Ok(match motion.as_str() {
        "velocity" => {
            let v = w.velocity.ok_or_else(|| {
                c.fail(
                    &key("velocity"),
                    "missing: give velocity = [vx, vy] (m/s)".into(),
                )
            })?;
            if !(v[0].is_finite() && v[1].is_finite()) {
                return Err(c.fail(&key("velocity"), format!("expected finite, got {v:?}")));
            }
            Motion::Velocity { velocity: v }
        }
        "oscillate" => Motion::Oscillate {
            amplitude: c.non_negative(&key("amplitude"), need("amplitude", w.amplitude)?)?,
            frequency: c.positive(&key("frequency"), need("frequency", w.frequency)?)?,
            direction: unit(c, &key("direction"), w.direction.unwrap_or(normal))?,
        },
        "servo" => {
            let target = c.non_negative(&key("target"), need("target", w.target)?)?;
            let gain = c.positive(&key("gain"), need("gain", w.gain)?)?;
            let max_speed = c.positive(&key("max_speed"), need("max_speed", w.max_speed)?)?;
            let direction = match mover {
                Mover::Body => {
                    let d = w.direction.ok_or_else(|| {
                        c.fail(
                            &key("direction"),
                            "missing for motion = \"servo\": the direction it pushes, [x, y]"
                                .into(),
                        )
                    })?;
                    Some(unit(c, &key("direction"), d)?)
                }
                Mover::Wall => None,
            };
            Motion::Servo {
                direction,
                target_stress: None,
                target,
                gain,
                max_speed,
            }
        }
        "free" => Motion::Free {
            mass: c.positive(&key("mass"), need("mass", w.mass)?)?,
        },
        "spring" => {
            let d = w.direction.ok_or_else(|| {
                c.fail(
                    &key("direction"),
                    "missing for motion = \"spring\": the direction the anchor moves, [x, y]"
                        .into(),
                )
            })?;
            Motion::Spring {
                stiffness: c.positive(&key("stiffness"), need("stiffness", w.stiffness)?)?,
                damping: c.non_negative(&key("damping"), w.damping.unwrap_or(0.0))?,
                mass: c.positive(&key("mass"), need("mass", w.mass)?)?,
                speed: c.num(
                    &key("speed"),
                    need("speed", w.speed)?,
                    true,
                    "a finite speed (m/s)",
                )?,
                direction: unit(c, &key("direction"), d)?,
            }
        }
        _ => Motion::Fixed,
    })
}

/// A finite vector of positive length, normalised.
pub(super) fn unit(c: &Check, key: &str, v: [f64; 2]) -> Result<[f64; 2], RunError> {
    let l = v[0].hypot(v[1]);
    if !(l.is_finite() && l > 0.0) {
        return Err(c.fail(key, format!("expected a non-zero vector [x, y], got {v:?}")));
    }
    Ok([v[0] / l, v[1] / l])
}

/// A material of a wall: each key defaults to the grains'.
pub(super) fn material(
    c: &Check,
    table: &str,
    (rigid, e, nu, mu): (Option<bool>, Option<f64>, Option<f64>, Option<f64>),
    grains: &MaterialSpec,
) -> Result<(bool, f64, f64, f64), RunError> {
    let key = |k: &str| format!("{table}.{k}");
    Ok((
        rigid.unwrap_or(false),
        c.positive(&key("youngs_modulus"), e.unwrap_or(grains.youngs_modulus))?,
        c.poisson(&key("poisson_ratio"), nu.unwrap_or(grains.poisson_ratio))?,
        c.non_negative(&key("friction"), mu.unwrap_or(grains.friction))?,
    ))
}

/// A wall's or body's μ_r, `{table}.rolling_friction`: the grains' by default, ≥ 0.
pub(super) fn rolling(
    c: &Check,
    table: &str,
    mu_r: Option<f64>,
    grains: &MaterialSpec,
) -> Result<f64, RunError> {
    let key = format!("{table}.rolling_friction");
    c.non_negative(&key, mu_r.unwrap_or(grains.rolling_friction))
}

/// The walls of the configuration: the side walls of `sides = "walls"` (walls 0 and
/// 1), then each `[[wall]]` table.
pub(super) fn walls(
    c: &Check,
    tables: Option<Vec<RawWall>>,
    sides: Option<RawSideWalls>,
    domain: &DomainSpec,
    grains: &MaterialSpec,
) -> Result<Vec<WallSpec>, RunError> {
    let mut out = Vec::new();
    match (domain.sides.as_deref(), sides) {
        (Some("walls"), s) => {
            let s = s.unwrap_or_default();
            let m = (s.rigid, s.youngs_modulus, s.poisson_ratio, s.friction);
            let (rigid, youngs_modulus, poisson_ratio, friction) =
                material(c, "side_walls", m, grains)?;
            let rolling_friction = rolling(c, "side_walls", s.rolling_friction, grains)?;
            for (x, nx) in [(0.0, 1.0), (domain.width, -1.0)] {
                out.push(WallSpec {
                    point: [x, 0.0],
                    normal: [nx, 0.0],
                    to: None,
                    rigid,
                    youngs_modulus,
                    poisson_ratio,
                    friction,
                    rolling_friction,
                    motion: Motion::Fixed,
                });
            }
        }
        (_, Some(_)) => {
            return Err(c.fail(
                "side_walls",
                "only used with [domain] sides = \"walls\": remove it or set sides".into(),
            ))
        }
        (_, None) => {}
    }
    for (k, w) in tables.unwrap_or_default().into_iter().enumerate() {
        let t = format!("wall[{k}]");
        let key = |name: &str| format!("{t}.{name}");
        let finite = |name: &str, v: [f64; 2]| {
            if v[0].is_finite() && v[1].is_finite() {
                Ok(v)
            } else {
                Err(c.fail(&key(name), format!("expected finite [x, y], got {v:?}")))
            }
        };
        let (point, normal, to) = match (w.from, w.to) {
            (None, None) => {
                let point = w.point.ok_or_else(|| {
                    c.fail(
                        &key("point"),
                        "missing: give point = [x, y] (m), or a segment's from and to".into(),
                    )
                })?;
                let point = finite("point", point)?;
                let normal = w.normal.ok_or_else(|| {
                    c.fail(
                        &key("normal"),
                        "missing: give normal = [nx, ny], pointing into the grains".into(),
                    )
                })?;
                (point, unit(c, &key("normal"), normal)?, None)
            }
            (Some(from), Some(to)) => {
                for (name, given) in [("point", w.point.is_some()), ("normal", w.normal.is_some())]
                {
                    if given {
                        return Err(c.fail(
                            &key(name),
                            "a segment (from, to) has no point or normal: remove it".into(),
                        ));
                    }
                }
                let (from, to) = (finite("from", from)?, finite("to", to)?);
                let probe = Wall::segment(
                    from,
                    to,
                    forcechain_core::Material::PAPER_SAND,
                    WallMotion::Fixed,
                );
                let Some(seg) = probe else {
                    return Err(c.fail(
                        &key("to"),
                        format!("a segment of zero length: from and to are both {from:?}"),
                    ));
                };
                (from, seg.normal, Some(to))
            }
            (Some(_), None) => {
                return Err(c.fail(
                    &key("to"),
                    "missing: a segment needs from and to = [x, y] (m)".into(),
                ))
            }
            (None, Some(_)) => {
                return Err(c.fail(
                    &key("from"),
                    "missing: a segment needs from and to = [x, y] (m)".into(),
                ))
            }
        };
        let m = (w.rigid, w.youngs_modulus, w.poisson_ratio, w.friction);
        let (rigid, youngs_modulus, poisson_ratio, friction) = material(c, &t, m, grains)?;
        let rolling_friction = rolling(c, &t, w.rolling_friction, grains)?;
        // a stress servo: the force σ W on a wall across the periodic width W
        let target = match (w.target, w.target_stress) {
            (Some(_), Some(_)) => {
                return Err(c.fail(
                    &key("target_stress"),
                    "a servo holds a force (target) or a stress (target_stress), not both: \
                     remove one"
                        .into(),
                ))
            }
            (None, Some(sigma)) => {
                if w.motion.as_deref() != Some("servo") {
                    return Err(c.fail(
                        &key("target_stress"),
                        "belongs to motion = \"servo\": set it, or remove target_stress".into(),
                    ));
                }
                let sigma = c.non_negative(&key("target_stress"), sigma)?;
                if normal[0] != 0.0 {
                    return Err(c.fail(
                        &key("target_stress"),
                        format!(
                            "a stress servo needs a wall across the width (normal [0, ±1]), \
                             got normal {normal:?}: give its force as target"
                        ),
                    ));
                }
                Some(sigma * domain.width)
            }
            (t, None) => t,
        };
        let raw = RawMotion {
            motion: w.motion,
            velocity: w.velocity,
            amplitude: w.amplitude,
            frequency: w.frequency,
            direction: w.direction,
            target,
            gain: w.gain,
            max_speed: w.max_speed,
            mass: w.mass,
            stiffness: w.stiffness,
            damping: w.damping,
            speed: w.speed,
        };
        out.push(WallSpec {
            point,
            normal,
            to,
            rigid,
            youngs_modulus,
            poisson_ratio,
            friction,
            rolling_friction,
            motion: match motion(c, &t, raw, normal, Mover::Wall)? {
                Motion::Servo {
                    direction,
                    target,
                    gain,
                    max_speed,
                    ..
                } => Motion::Servo {
                    direction,
                    target_stress: w.target_stress,
                    target,
                    gain,
                    max_speed,
                },
                m => m,
            },
        });
    }
    Ok(out)
}
