//! The checks of each configuration table: a raw table in, its resolved spec out,
//! every default filled in and every bad value refused naming its key
//! ([`Check`]). [`RunSpec::from_str`](super::RunSpec::from_str) calls them in the
//! order of the default configuration's tables.

use super::raw::{
    RawContact, RawDomain, RawFloor, RawGrain, RawGrains, RawMaterial, RawOutput, RawTime,
};
use super::DISTRIBUTIONS;
use super::{
    protocol, read_grain_csv, resolve, Check, ContactSpec, DomainSpec, FloorSpec, MaterialSpec,
    OutputSpec, RunSpec, TimeSpec, COHESIONS, DAMPINGS, LAWS, ROLLINGS, ROLLING_DAMPING,
};
use crate::error::RunError;
use forcechain_core::GrainInit;
use std::path::Path;

/// `[grains]`'s size distribution: (distribution, size_ratio, large_fraction, spread), each
/// key only with its distribution.
#[allow(clippy::type_complexity)]
pub(super) fn sizes(
    c: &Check,
    g: &RawGrains,
) -> Result<(String, Option<f64>, Option<f64>, Option<f64>), RunError> {
    let dist = c.choice(
        "grains.distribution",
        g.distribution
            .clone()
            .unwrap_or_else(|| DISTRIBUTIONS[0].into()),
        &DISTRIBUTIONS,
    )?;
    let only = |key: &str, given: bool, with: &[&str]| -> Result<(), RunError> {
        match given && !with.contains(&dist.as_str()) {
            true => Err(c.fail(
                key,
                format!("only used with distribution {with:?}, not \"{dist}\": remove it"),
            )),
            false => Ok(()),
        }
    };
    only(
        "grains.size_ratio",
        g.size_ratio.is_some(),
        &["bidisperse", "uniform"],
    )?;
    only(
        "grains.large_fraction",
        g.large_fraction.is_some(),
        &["bidisperse"],
    )?;
    only("grains.spread", g.spread.is_some(), &["lognormal"])?;
    let ratio = |default: f64| -> Result<Option<f64>, RunError> {
        let r = g.size_ratio.unwrap_or(default);
        c.num(
            "grains.size_ratio",
            r,
            (1.0..=10.0).contains(&r),
            "a ratio in [1, 10]",
        )
        .map(Some)
    };
    Ok(match dist.as_str() {
        "bidisperse" => {
            let f = g.large_fraction.unwrap_or(0.5);
            let f = c.num(
                "grains.large_fraction",
                f,
                (0.0..=1.0).contains(&f),
                "a number fraction in [0, 1]",
            )?;
            (dist, ratio(1.4)?, Some(f), None)
        }
        "uniform" => (dist, ratio(2.0)?, None, None),
        "lognormal" => {
            let s = g.spread.unwrap_or(0.2);
            let s = c.num(
                "grains.spread",
                s,
                (0.0..=0.5).contains(&s),
                "a σ of ln d in [0, 0.5]",
            )?;
            (dist, None, None, Some(s))
        }
        _ => (dist, None, None, None),
    })
}

/// `[material]`.
pub(super) fn material(c: &Check, m: RawMaterial) -> Result<MaterialSpec, RunError> {
    let material = MaterialSpec {
        density: c.positive("material.density", m.density.unwrap_or(2650.0))?,
        youngs_modulus: c.positive("material.youngs_modulus", m.youngs_modulus.unwrap_or(100e6))?,
        poisson_ratio: c.poisson("material.poisson_ratio", m.poisson_ratio.unwrap_or(0.3))?,
        friction: c.non_negative("material.friction", m.friction.unwrap_or(0.5))?,
        rolling_friction: c.non_negative(
            "material.rolling_friction",
            m.rolling_friction.unwrap_or(0.0),
        )?,
        surface_energy: c
            .non_negative("material.surface_energy", m.surface_energy.unwrap_or(0.0))?,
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
    Ok(material)
}

/// `[contact]`; `diameter` sets the default reference overlap of the linear law.
pub(super) fn contact(c: &Check, k: RawContact, diameter: f64) -> Result<ContactSpec, RunError> {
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
            k.damping.unwrap_or_else(|| DAMPINGS[0].into()),
            &DAMPINGS,
        )?,
        rolling: match c.choice(
            "contact.rolling",
            k.rolling.unwrap_or_else(|| ROLLINGS[0].into()),
            &ROLLINGS,
        )? {
            none if none == ROLLINGS[0] => None,
            law => Some(law),
        },
        rolling_damping: None,
        cohesion: match c.choice(
            "contact.cohesion",
            k.cohesion.unwrap_or_else(|| COHESIONS[0].into()),
            &COHESIONS,
        )? {
            none if none == COHESIONS[0] => None,
            law => Some(law),
        },
    };
    let contact = match (&contact.rolling, k.rolling_damping) {
        (None, Some(_)) => {
            return Err(c.fail(
                "contact.rolling_damping",
                "used only with a rolling law: set contact.rolling = \"epsd\" or remove it".into(),
            ))
        }
        (None, None) => contact,
        (Some(_), eta) => ContactSpec {
            rolling_damping: Some(
                c.non_negative("contact.rolling_damping", eta.unwrap_or(ROLLING_DAMPING))?,
            ),
            ..contact
        },
    };
    Ok(contact)
}

/// `[domain]`.
pub(super) fn domain(c: &Check, d: RawDomain) -> Result<DomainSpec, RunError> {
    let sides = c.choice(
        "domain.sides",
        d.sides.unwrap_or_else(|| "periodic".into()),
        &["periodic", "walls"],
    )?;
    let walled = sides == "walls";
    if walled && d.periodic == Some(true) {
        return Err(c.fail(
            "domain.periodic",
            "sides = \"walls\" is not periodic: remove periodic".into(),
        ));
    }
    let periodic = d.periodic.unwrap_or(!walled);
    let periodic_y = d.periodic_y.unwrap_or(false);
    let height = match (periodic_y, d.height) {
        (true, Some(h)) => Some(c.positive("domain.height", h)?),
        (true, None) => {
            return Err(c.fail(
                "domain.height",
                "a bi-periodic cell (periodic_y = true) needs its period in y, height (m)".into(),
            ))
        }
        (false, Some(_)) => return Err(c.fail(
            "domain.height",
            "height is the period in y of a bi-periodic cell: set periodic_y = true, or remove it"
                .into(),
        )),
        (false, None) => None,
    };
    let floor = c.choice(
        "domain.floor",
        d.floor
            .unwrap_or_else(|| if periodic_y { "none" } else { "flat" }.into()),
        &["flat", "rough", "none"],
    )?;
    if periodic_y && (floor != "none" || walled || !periodic) {
        return Err(c.fail(
            "domain.periodic_y",
            format!(
                "a bi-periodic cell has no floor and periodic sides: expected floor = \"none\" \
                 (got \"{floor}\"), sides = \"periodic\" and periodic = true"
            ),
        ));
    }
    let domain = DomainSpec {
        width: c.positive("domain.width", d.width.unwrap_or(0.25))?,
        periodic,
        floor,
        gravity: c.non_negative(
            "domain.gravity",
            d.gravity.unwrap_or(if periodic_y { 0.0 } else { 9.8 }),
        )?,
        sides: walled.then(|| "walls".to_string()),
        periodic_y,
        height,
    };
    Ok(domain)
}

/// `[cell]`: an imposed strain rate or a pressure servo, for a bi-periodic cell only.
pub(super) fn cell(
    c: &Check,
    raw: Option<super::raw::RawCell>,
    domain: &DomainSpec,
) -> Result<Option<super::CellSpec>, RunError> {
    let Some(r) = raw else {
        return Ok(None);
    };
    if !domain.periodic_y {
        let key = match (r.pressure, r.strain_rate, r.shear_rate) {
            (Some(_), _, _) => "cell.pressure",
            (None, Some(_), _) => "cell.strain_rate",
            (None, None, Some(_)) => "cell.shear_rate",
            _ => "cell",
        };
        return Err(c.fail(
            key,
            "deforms a bi-periodic cell: expected domain.periodic_y = true".into(),
        ));
    }
    if r.pressure.is_some() && r.strain_rate.is_some() {
        return Err(c.fail(
            "cell.strain_rate",
            "a cell is driven by a pressure or by a strain rate, not both: remove one".into(),
        ));
    }
    let pressure = r
        .pressure
        .map(|p| c.positive("cell.pressure", p))
        .transpose()?;
    let strain_rate = r
        .strain_rate
        .map(|e| {
            c.num(
                "cell.strain_rate",
                e,
                e.is_finite(),
                "a finite strain rate (1/s)",
            )
        })
        .transpose()?;
    let phi = match (r.phi, strain_rate) {
        (None, _) => None,
        (Some(_), None) => {
            return Err(c.fail(
                "cell.phi",
                "is where an imposed strain stops: set cell.strain_rate, or remove it".into(),
            ))
        }
        (Some(phi), Some(_)) => Some(c.num(
            "cell.phi",
            phi,
            phi > 0.0 && phi < 1.0,
            "a packing fraction in (0, 1)",
        )?),
    };
    for (key, given) in [
        ("cell.servo_rate", r.servo_rate.is_some()),
        ("cell.servo_gain", r.servo_gain.is_some()),
    ] {
        if given && pressure.is_none() {
            return Err(c.fail(
                key,
                "belongs to the pressure servo: set cell.pressure, or remove it".into(),
            ));
        }
    }
    let servo_gain = match r.servo_gain {
        Some(g) => Some(c.num(
            "cell.servo_gain",
            g,
            g > 0.0 && g <= 1.0,
            "a gain in (0, 1]: the fraction of the error corrected per pressure-wave crossing",
        )?),
        None => pressure.map(|_| super::CellSpec::SERVO_GAIN),
    };
    let servo_rate = r
        .servo_rate
        .map(|v| c.positive("cell.servo_rate", v))
        .transpose()?;
    let shear_rate = r
        .shear_rate
        .map(|g| {
            c.num(
                "cell.shear_rate",
                g,
                g.is_finite(),
                "a finite shear rate (1/s)",
            )
        })
        .transpose()?;
    let shear_ramp = match (r.shear_ramp, shear_rate) {
        (None, _) => None,
        (Some(_), None) => {
            return Err(c.fail(
                "cell.shear_ramp",
                "is the rise of a shear rate from rest: set cell.shear_rate, or remove it".into(),
            ))
        }
        (Some(t), Some(_)) => Some(c.num(
            "cell.shear_ramp",
            t,
            t > 0.0 && t.is_finite(),
            "a positive, finite time (s)",
        )?),
    };
    Ok(Some(super::CellSpec {
        pressure,
        strain_rate,
        phi,
        servo_rate,
        servo_gain,
        shear_rate,
        shear_ramp,
    }))
}

/// `[floor]`: the flat floor's material (the grains' by default) and the rough floor's roughness.
pub(super) fn floor(
    c: &Check,
    f: RawFloor,
    material: &MaterialSpec,
    domain: &DomainSpec,
) -> Result<FloorSpec, RunError> {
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
        rolling_friction: c.non_negative(
            "floor.rolling_friction",
            f.rolling_friction.unwrap_or(material.rolling_friction),
        )?,
        roughness: protocol::roughness(c, f.roughness, &domain.floor)?,
    };
    Ok(floor)
}

/// `[time]`: the step, the time limit and the stop rule.
pub(super) fn time(c: &Check, t: RawTime) -> Result<TimeSpec, RunError> {
    let stop = c.choice(
        "time.stop",
        t.stop.unwrap_or_else(|| "static".into()),
        &["static", "max_time", "displacement", "force", "clog"],
    )?;
    let unused = |key: &str, given: bool| -> Result<(), RunError> {
        match given {
            true => Err(c.fail(key, format!("not used with stop = \"{stop}\": remove it"))),
            false => Ok(()),
        }
    };
    let driven = stop == "displacement" || stop == "force";
    unused("time.stop_driver", !driven && t.stop_driver.is_some())?;
    unused(
        "time.stop_distance",
        stop != "displacement" && t.stop_distance.is_some(),
    )?;
    unused("time.stop_force", stop != "force" && t.stop_force.is_some())?;
    let stop_driver = match (driven, t.stop_driver) {
        (false, _) => None,
        (true, None) => Some(0),
        (true, Some(k)) if k >= 0 => Some(k as usize),
        (true, Some(k)) => {
            return Err(c.fail(
                "time.stop_driver",
                format!("expected a driver index ≥ 0 (walls, then bodies), got {k}"),
            ))
        }
    };
    let need = |key: &str, v: Option<f64>| {
        v.ok_or_else(|| c.fail(key, format!("missing for stop = \"{stop}\"")))
    };
    let stop_distance = match stop.as_str() {
        "displacement" => Some(c.positive(
            "time.stop_distance",
            need("time.stop_distance", t.stop_distance)?,
        )?),
        _ => None,
    };
    let stop_force = match stop.as_str() {
        "force" => Some(c.positive("time.stop_force", need("time.stop_force", t.stop_force)?)?),
        _ => None,
    };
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
        stop_driver,
        stop_distance,
        stop_force,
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
    Ok(time)
}

/// `[output]`.
// `u64::is_multiple_of` is newer than the workspace's rust-version (1.85)
#[allow(clippy::manual_is_multiple_of)]
pub(super) fn output(c: &Check, o: RawOutput, time: &TimeSpec) -> Result<OutputSpec, RunError> {
    let record_every = match o.record_every {
        None => None,
        Some(n) if n >= 1 && (n as u64) % time.check_every == 0 => Some(n as u64),
        Some(n) => {
            return Err(c.fail(
                "output.record_every",
                format!(
                    "expected a positive multiple of time.check_every = {}, got {n}",
                    time.check_every
                ),
            ))
        }
    };
    let output = OutputSpec {
        checkpoint_every: c.positive(
            "output.checkpoint_every",
            o.checkpoint_every.unwrap_or(60.0),
        )?,
        trace: o.trace.unwrap_or(false),
        record_every,
        frames_every: o
            .frames_every
            .map(|v| c.positive("output.frames_every", v))
            .transpose()?,
    };
    Ok(output)
}

/// The grains: `[[grain]]` tables, a CSV file (`grains.file`, relative to the
/// configuration at `path`), or a deposited lattice of `grains.count`; returns the
/// source's name, the explicit grains and the count.
pub(super) fn grains(
    c: &Check,
    list: Option<Vec<RawGrain>>,
    g: &RawGrains,
    path: &Path,
    diameter: f64,
) -> Result<(&'static str, Vec<GrainInit>, usize), RunError> {
    // Grains: `[[grain]]` tables, a CSV file, or a deposited lattice.
    let (source, explicit, count) = match (list, &g.file) {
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
    Ok((source, explicit, count))
}

/// Checks across tables: explicit grains inside a periodic box, a box at least three
/// diameters wide, and a gas deposit that found room for every grain.
pub(super) fn across_tables(c: &Check, spec: &RunSpec) -> Result<(), RunError> {
    let drivers = spec.walls.len() + spec.bodies.len();
    if let Some(k) = spec.time.stop_driver {
        if k >= drivers {
            return Err(c.fail(
                "time.stop_driver",
                format!(
                    "driver {k} does not exist: the configuration has {drivers} (walls, then bodies, from 0)"
                ),
            ));
        }
    }
    if !(spec.walls.is_empty() && spec.bodies.is_empty()) && spec.deposit.protocol == "rain" {
        return Err(c.fail(
            "deposit.protocol",
            "rain does not yet place its grains clear of the walls: use the lattice, gas or explicit grains".into(),
        ));
    }

    // a segment across a periodic width: its nearest image is the one about its midpoint
    // only while its x extent stays below W − d_max
    let first_table = if spec.domain.sides.as_deref() == Some("walls") {
        2
    } else {
        0
    };
    for (k, w) in spec.walls.iter().enumerate() {
        let Some(to) = w.to else { continue };
        let t = format!("wall[{}]", k.saturating_sub(first_table));
        let span = (to[0] - w.point[0]).abs();
        let limit = spec.domain.width - spec.max_diameter();
        if spec.domain.periodic && span >= limit {
            return Err(c.fail(
                &format!("{t}.to"),
                format!(
                    "a segment across the periodic width spans {span} m in x, at most                      domain.width − d_max = {limit} m: split it in two"
                ),
            ));
        }
        if matches!(
            w.motion,
            super::walls::Motion::Servo {
                target_stress: Some(_),
                ..
            }
        ) {
            return Err(c.fail(
                &format!("{t}.target_stress"),
                "a segment holds a force (target), not a stress across the width".into(),
            ));
        }
    }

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
    if spec.domain.periodic
        && spec.domain.width < 3.0 * spec.grains.diameter.max(spec.max_diameter())
    {
        return Err(c.fail(
            "domain.width",
            format!(
                "expected at least 3 grain diameters, got {}",
                spec.domain.width
            ),
        ));
    }
    if spec.domain.periodic_y {
        cell_across_tables(c, spec)?;
    }
    if spec.domain.periodic_y && spec.deposit.protocol == "gas" && spec.gas().is_none() {
        let d = spec.grains.diameters();
        let area: f64 = d.iter().map(|x| std::f64::consts::PI * x * x / 4.0).sum();
        let phi = area / (spec.domain.width * spec.domain.height.unwrap_or(f64::NAN));
        return Err(c.fail(
            "grains.count",
            format!(
                "random sequential addition found no free place in the cell for some grain: the \
                 grains fill {phi:.3} of it; expected at most about 0.45 (a larger cell, then \
                 [cell] pressure or strain_rate to compress it)"
            ),
        ));
    }
    if spec.deposit.protocol == "gas" && spec.gas().is_none() {
        return Err(c.fail(
            "deposit.gas_fraction",
            "random sequential addition found no free place for some grain: expected a lower fraction".into(),
        ));
    }
    Ok(())
}

/// What a bi-periodic cell refuses: walls and bodies, rain, and grains outside [0, W) × [0, H); and a lattice must fit in H.
fn cell_across_tables(c: &Check, spec: &RunSpec) -> Result<(), RunError> {
    let h = spec.domain.height.unwrap_or(0.0);
    if !spec.walls.is_empty() {
        return Err(c.fail(
            "wall",
            "a bi-periodic cell (domain.periodic_y) has no walls: remove [[wall]] and [side_walls]"
                .into(),
        ));
    }
    if !spec.bodies.is_empty() {
        return Err(c.fail(
            "body",
            "a bi-periodic cell (domain.periodic_y) does not yet take driven bodies: remove [[body]]"
                .into(),
        ));
    }
    if spec.deposit.protocol == "rain" {
        return Err(c.fail(
            "deposit.protocol",
            "a bi-periodic cell is filled by \"gas\" or \"lattice\" (or explicit grains), not rain"
                .into(),
        ));
    }
    if h < 3.0 * spec.grains.diameter.max(spec.max_diameter()) {
        return Err(c.fail(
            "domain.height",
            format!("expected at least 3 grain diameters, got {h}"),
        ));
    }
    for (n, gr) in spec.explicit.iter().enumerate() {
        if gr.y < 0.0 || gr.y >= h {
            return Err(c.fail(
                &format!("grain[{n}].y"),
                format!("expected y in [0, domain.height = {h}), got {}", gr.y),
            ));
        }
    }
    if spec.grains.source == "lattice" && spec.deposit.protocol == "lattice" {
        let top = spec
            .initial_grains()
            .iter()
            .map(|g| g.y + g.radius)
            .fold(0.0, f64::max);
        if top > h {
            return Err(c.fail(
                "grains.count",
                format!(
                    "the lattice of {} grains reaches y = {top:.4e}, above domain.height = {h}: \
                     fewer grains, a taller cell, or deposit.protocol = \"gas\"",
                    spec.grains.count
                ),
            ));
        }
    }
    Ok(())
}
