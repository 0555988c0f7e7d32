//! LAMMPS interoperability: export a pile as a LAMMPS data file with an
//! equivalent input script, and read LAMMPS dumps (`dump custom` of atoms,
//! `dump local` of pair forces) into a frame for `forcechain analyze`.
//!
//! # Equivalence and its limits (LAMMPS 29 Sep 2021, Debian's `lammps` 20220106)
//!
//! * Normal: `hertz/material E e ν` gives E* = E/(2(1−ν²)) and F = (4/3)E*√R*α^{3/2},
//!   exactly ours for equal grains.
//! * Damping: LAMMPS 2022 `damping tsuji` uses η = α_T(e_L)√(m* k_n) with Tsuji's
//!   polynomial α_T and no √2; ours is η = α_e √(2 m* k_n) with α_e solved for an
//!   exact restitution under the no-attraction clamp. The exporter solves
//!   α_T(e_L) = √2 α_e for the e_L it writes, and adds `limit_damping` (the clamp),
//!   so the damping coefficients are the same. (Newer LAMMPS multiplies by √2
//!   itself: there, e_L must solve α_T(e_L) = α_e; the script prints both.)
//!   `contact.damping = "tsuji-lammps2022"` is LAMMPS 2022's own form: e_L = e.
//! * Tangential: the keyword is the registry's (`contact::registry`, `mindlin` for every
//!   law today). LAMMPS `mindlin` is the no-slip stiffness 8G*a with a Coulomb cap
//!   on the total displacement: our `mindlin-no-slip` without the unloading
//!   rescale. It is **not** the Mindlin–Deresiewicz scheme (micro-slip, memory):
//!   only `forcechain run` with `mindlin-deresiewicz` has that. Tangential
//!   damping is written as `xgt` = our `tangential_damping`.
//! * Floor: `fix wall/gran granular` in that version computes E*_wall = E_in/(2(1−ν))
//!   and, with an explicit k, k_t = k·a; the exporter passes E_in = 2(1−ν)E*_wall
//!   and k = 8G*_wall of our floor, which reproduces our floor contact (the
//!   LAMMPS peer's README measured these formulas).
//! * Mass: `set density ρ` after `read_data` gives the sphere mass ρπd³/6 in this
//!   2d build (verified by the peer); inertia 0.4 m r² with `fix nve/sphere`.
//! * A rough floor's fixed grains become type 2, excluded from integration and
//!   from interacting with each other.
//! * A bi-periodic cell is a triclinic box (`boundary p p p`) of its final size tilted by
//!   its Lees–Edwards shift (xy = δ, or δ − W beyond half the width, with `box tilt
//!   large`), sheared by `fix deform 1 xy erate γ̇ remap v`: in the lab frame, with the
//!   velocity of a grain through the y boundary and of a ghost across it changed by the
//!   box's γ̇ H, as our image's Δv. Its size is held: a servo or an imposed strain is not
//!   exported. At step 0 every contact's Hertz force agrees to 1e-9, across the seam too
//!   (tests/lammps_interop.rs).

use crate::config::walls::{Motion, WallSpec};
use crate::error::RunError;
use crate::run::RunRecord;
use forcechain_analysis::io::read_grains;
use forcechain_analysis::number::Shortest;
use forcechain_analysis::table::{self, Columns, Separator, Table};
use forcechain_analysis::{Contact, Frame, Grain};
use forcechain_core::contact::damping::{tsuji_alpha, NormalDamping};
use forcechain_core::contact::registry::{self, Slot};
use forcechain_core::{Body, Material, PairParams};
use std::fmt::Write as _;
use std::path::Path;

/// e_L with α_T(e_L) = `target` (Tsuji's polynomial is decreasing on [0, 1]).
pub fn tsuji_inverse(target: f64) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if tsuji_alpha(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn read(path: &Path) -> Result<String, RunError> {
    std::fs::read_to_string(path).map_err(|source| RunError::Read {
        path: path.to_path_buf(),
        source,
    })
}

fn bad(path: &Path, line: usize, message: String) -> RunError {
    RunError::Data {
        path: path.to_path_buf(),
        line,
        message,
    }
}

/// Writes DIR/pile.data and DIR/in.forcechain for the run in `run_dir`.
pub fn export(run_dir: &Path, out: &Path) -> Result<(), RunError> {
    let pile = read_pile(&run_dir.join("run.json"))?;
    let rows = read_grains(&run_dir.join("grains.csv")).map_err(RunError::from_table)?;
    let d_mean = if rows.is_empty() {
        2.5e-3
    } else {
        2.0 * rows.iter().map(|r| r.radius).sum::<f64>() / rows.len() as f64
    };
    let n_fixed = if pile.floor == "rough" {
        ((pile.width / d_mean).floor() as usize).max(1)
    } else {
        0
    };
    std::fs::create_dir_all(out).map_err(|e| RunError::write(out, e))?;
    let p = out.join("pile.data");
    let data = data_file(run_dir, &rows, n_fixed, &pile);
    std::fs::write(&p, data).map_err(|e| RunError::write(&p, e))?;
    let p = out.join("in.forcechain");
    let script = input_script(run_dir, &pile, d_mean, n_fixed);
    std::fs::write(&p, script).map_err(|e| RunError::write(&p, e))
}

/// What the export takes from run.json: the resolved configuration's numbers.
struct Pile {
    rho: f64,
    e_mod: f64,
    nu: f64,
    mu: f64,
    e: f64,
    width: f64,
    g: f64,
    dt: f64,
    xgt: f64,
    floor: String,
    law: String,
    /// The registry's LAMMPS keyword of `law`.
    tangential: &'static str,
    /// Our normal damping (`contact.damping` at restitution `e`).
    damping: NormalDamping,
    grain_material: Material,
    floor_material: Material,
    walls: Vec<LammpsWall>,
    /// With `contact.rolling = "epsd"`: η_r and the reference overlap α_ref at which
    /// LAMMPS's constant k_roll is ours (`contact.linear_reference_overlap`).
    rolling: Option<(f64, f64)>,
    /// With `contact.cohesion = "dmt"`: w, the work of adhesion (J/m²).
    cohesion: Option<f64>,
    /// A bi-periodic cell (`domain.periodic_y`): its size and shift at the end, and γ̇.
    cell: Option<CellBox>,
}

/// A bi-periodic cell as LAMMPS's triclinic box: W, H, the tilt xy (the Lees–Edwards
/// shift, taken into [−W/2, W/2) by a period) and the shear rate for `fix deform … xy
/// erate γ̇ remap v`.
#[derive(Clone, Copy, Debug)]
struct CellBox {
    width: f64,
    height: f64,
    tilt: f64,
    shear_rate: f64,
}

/// The normal model's keyword and its cohesion argument: `hertz/material` (E e ν), or
/// `dmt` (E e ν γ) with LAMMPS's γ = w/2 (its pull-off 4π γ R* is our 2π w R*); and the
/// `limit_damping` flag, left out with cohesion (LAMMPS clamps the total normal force,
/// cohesion included, at 0, which would cancel the tension; we clamp the Hertz part).
fn normal_model(pile: &Pile) -> (&'static str, String, &'static str) {
    match pile.cohesion {
        Some(w) => ("dmt", format!(" {}", Shortest(0.5 * w)), ""),
        None => ("hertz/material", String::new(), " limit_damping"),
    }
}

/// ` rolling sds k_roll γ_roll μ_r` for `pair_coeff` or `wall/gran`: our `epsd` law at
/// the contact radius a = √(R_r α_ref) (LAMMPS's stiffness is constant, ours follows a):
/// k_roll = k_r / R_r² = 2.25 μ_r² · 2 E* a and γ_roll = C_r / R_r² = η_r 2 √(I_r k_r) / R_r²,
/// with I_r of two equal grains of mass m and radius R (0.7 m R²) or of a grain on a wall
/// (1.4 m R²). Empty without a rolling law.
fn rolling_sds(pile: &Pile, p: &PairParams, mu_r: f64, on_wall: bool, r: f64, m: f64) -> String {
    let Some((eta, alpha_ref)) = pile.rolling else {
        return String::new();
    };
    let a = (p.r_star * alpha_ref).sqrt();
    let k_roll = 2.25 * mu_r * mu_r * 2.0 * p.e_star * a;
    let k_r = k_roll * p.r_star * p.r_star;
    let i_r = if on_wall { 1.4 } else { 0.7 } * m * r * r;
    let gamma = eta * 2.0 * (i_r * k_r).sqrt() / (p.r_star * p.r_star);
    format!(
        " rolling sds {} {} {}",
        Shortest(k_roll),
        Shortest(gamma),
        Shortest(mu_r)
    )
}

/// A wall beside the floor as `fix wall/gran` writes it: an x or y plane, its material
/// and, for an oscillation along its normal, `wiggle`.
struct LammpsWall {
    /// `xplane` or `yplane`.
    style: &'static str,
    /// `lo hi` with the other NULL: a wall whose normal points to +axis bounds the
    /// grains from below (lo).
    bounds: String,
    material: Material,
    /// ` wiggle dim A period` or empty.
    wiggle: String,
}

/// Config.walls[k] as a [`LammpsWall`]; a wall LAMMPS's `wall/gran` cannot express
/// (a tilted plane, a velocity or servo motion, an oscillation off its normal) is refused,
/// naming it.
fn lammps_wall(
    run_json: &Path,
    k: usize,
    w: &WallSpec,
    grain: Material,
) -> Result<LammpsWall, RunError> {
    let refuse = |message: String| RunError::Invalid {
        path: run_json.to_path_buf(),
        key: format!("config.walls[{k}]"),
        message,
    };
    if let Some(to) = w.to {
        return Err(refuse(format!(
            "a segment (from {:?} to {to:?}, with rounded ends): LAMMPS's fix wall/gran \
             planes are infinite; a segment would need a region wall (fix wall/gran/region)",
            w.point
        )));
    }
    let (point, n) = (w.point, w.normal);
    let (style, axis, at) = match n {
        [a, b] if b == 0.0 && a.abs() == 1.0 => ("xplane", 0, point[0]),
        [a, b] if a == 0.0 && b.abs() == 1.0 => ("yplane", 1, point[1]),
        _ => {
            return Err(refuse(format!(
                "normal {n:?}: LAMMPS's fix wall/gran planes are x or y planes only"
            )))
        }
    };
    let bounds = if n[axis] > 0.0 {
        format!("{} NULL", Shortest(at))
    } else {
        format!("NULL {}", Shortest(at))
    };
    let wiggle = match w.motion {
        Motion::Fixed => String::new(),
        Motion::Oscillate {
            amplitude: a,
            frequency: f,
            direction: d,
        } if d[axis] == 1.0 && f > 0.0 => format!(
            " wiggle {} {} {}",
            ["x", "y"][axis],
            Shortest(a),
            Shortest(1.0 / f)
        ),
        Motion::Oscillate { .. } => {
            return Err(refuse(
                "an oscillation is written as `wiggle` only along the wall's axis, \
                 in the +x or +y direction"
                    .into(),
            ))
        }
        ref m => {
            return Err(refuse(format!(
                "motion \"{}\": LAMMPS's fix wall/gran moves a plane only by wiggle or shear",
                m.name()
            )))
        }
    };
    Ok(LammpsWall {
        style,
        bounds,
        material: w.wall(grain.density).material,
        wiggle,
    })
}

/// Reads the numbers of [`Pile`] from `run_json`, through the run's own record
/// ([`RunRecord::read`]: a missing or malformed key is exit code 2 naming it).
fn read_pile(run_json: &Path) -> Result<Pile, RunError> {
    let run_json = run_json.to_path_buf();
    let rec = RunRecord::read(&run_json)?;
    let c = &rec.config;
    let invalid = |key: &str, message: String| RunError::Invalid {
        path: run_json.clone(),
        key: key.into(),
        message,
    };
    if !c.bodies.is_empty() {
        return Err(invalid(
            "config.bodies",
            "export-lammps does not yet write bodies (LAMMPS has no driven disc in \
             wall/gran; a region wall would be one)"
                .into(),
        ));
    }
    let cell = match (c.domain.periodic_y, &rec.cell) {
        (false, _) => None,
        (true, None) => {
            return Err(invalid(
                "cell",
                "a bi-periodic cell's run.json has no final cell size: finish the run first".into(),
            ))
        }
        (true, Some(r)) => {
            if let Some(t) = c.cell.as_ref().and_then(|k| k.shear_ramp) {
                if rec.sim_time_s < t {
                    return Err(invalid(
                        "config.cell.shear_ramp",
                        format!(
                            "the run ended at t = {} s, before its shear rate reached \
                             cell.shear_rate at t = {t} s: export a run past its ramp",
                            rec.sim_time_s
                        ),
                    ));
                }
            }
            let tilt = if r.shift >= 0.5 * r.width {
                r.shift - r.width
            } else {
                r.shift
            };
            Some(CellBox {
                width: r.width,
                height: r.height,
                tilt,
                shear_rate: c.cell.as_ref().and_then(|k| k.shear_rate).unwrap_or(0.0),
            })
        }
    };
    let m = &c.material;
    let law = c.contact.tangential.as_str();
    let tangential = registry::find(Slot::Tangential, law)
        .map_err(|e| invalid("config.contact.tangential", e.to_string()))?
        .lammps
        .ok_or_else(|| {
            invalid(
                "config.contact.tangential",
                format!("LAMMPS has no tangential law near `{law}`"),
            )
        })?;
    let damping = registry::damping(&c.contact.damping, m.restitution)
        .map_err(|e| invalid("config.contact.damping", e.to_string()))?;
    let grain = Material {
        density: m.density,
        youngs_modulus: m.youngs_modulus,
        poisson_ratio: m.poisson_ratio,
        friction: m.friction,
        rolling_friction: m.rolling_friction,
    };
    // the flat floor's material, resolved in the configuration
    let floor_mat = Material {
        density: m.density,
        youngs_modulus: if c.floor.rigid {
            f64::INFINITY
        } else {
            c.floor.youngs_modulus
        },
        poisson_ratio: c.floor.poisson_ratio,
        friction: c.floor.friction,
        rolling_friction: c.floor.rolling_friction,
    };
    let walls = c
        .walls
        .iter()
        .enumerate()
        .map(|(k, w)| lammps_wall(&run_json, k, w, grain))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Pile {
        cell,
        walls,
        rho: m.density,
        e_mod: m.youngs_modulus,
        nu: m.poisson_ratio,
        mu: m.friction,
        e: m.restitution,
        width: c.domain.width,
        g: c.domain.gravity,
        dt: rec.dt_s,
        xgt: c.contact.tangential_damping,
        floor: c.domain.floor.clone(),
        law: law.into(),
        tangential,
        damping,
        grain_material: grain,
        floor_material: floor_mat,
        cohesion: c
            .contact
            .cohesion
            .as_ref()
            .map(|_| c.material.surface_energy),
        rolling: c.contact.rolling.as_ref().map(|_| {
            (
                c.contact.rolling_damping.unwrap_or(0.0),
                c.contact.linear_reference_overlap,
            )
        }),
    })
}

/// pile.data: the grains (type 2: the rough floor's fixed grains) with their velocities.
fn data_file(run_dir: &Path, rows: &[Grain], n_fixed: usize, pile: &Pile) -> String {
    let (width, rho) = (pile.width, pile.rho);
    let r_max = rows.iter().map(|r| r.radius).fold(0.0, f64::max);
    let y_top = rows.iter().map(|r| r.y + r.radius).fold(0.0, f64::max);
    let mut data = String::new();
    let _ = writeln!(
        data,
        "LAMMPS data file written by forcechain {} from {}\n",
        env!("CARGO_PKG_VERSION"),
        run_dir.display()
    );
    let _ = writeln!(
        data,
        "{} atoms\n{} atom types\n",
        rows.len(),
        if n_fixed > 0 { 2 } else { 1 }
    );
    match pile.cell {
        // the cell's box, tilted by the shift: the image above at x + δ is the triclinic
        // box's periodic image in y (atoms outside the tilted box are remapped into it by
        // a period in x on reading)
        Some(c) => {
            let _ = writeln!(
                data,
                "0 {} xlo xhi\n0 {} ylo yhi\n{} {} zlo zhi\n{} 0 0 xy xz yz\n",
                Shortest(c.width),
                Shortest(c.height),
                Shortest(-r_max),
                Shortest(r_max),
                Shortest(c.tilt)
            );
        }
        None => {
            let _ = writeln!(
                data,
                "0 {} xlo xhi\n0 {} ylo yhi\n{} {} zlo zhi\n",
                Shortest(width),
                Shortest(2.0 * y_top + 10.0 * r_max),
                Shortest(-r_max),
                Shortest(r_max)
            );
        }
    }
    data.push_str("Atoms # sphere\n\n");
    for (k, r) in rows.iter().enumerate() {
        let ty = if k < n_fixed { 2 } else { 1 };
        let _ = writeln!(
            data,
            "{} {ty} {} {} {} {} 0",
            k + 1,
            Shortest(2.0 * r.radius),
            Shortest(rho),
            Shortest(r.x),
            Shortest(r.y)
        );
    }
    data.push_str("\nVelocities\n\n");
    for (k, r) in rows.iter().enumerate() {
        let _ = writeln!(
            data,
            "{} {} {} 0 0 0 {}",
            k + 1,
            Shortest(r.vx),
            Shortest(r.vy),
            Shortest(r.omega)
        );
    }
    data
}

/// in.forcechain: the LAMMPS input script of the same pile and contact laws.
fn input_script(run_dir: &Path, pile: &Pile, d_mean: f64, n_fixed: usize) -> String {
    let Pile {
        rho,
        e_mod,
        nu,
        mu,
        e,
        g,
        dt,
        xgt,
        ..
    } = *pile;
    let (floor, law) = (pile.floor.as_str(), pile.law.as_str());
    // with walls, each wall fix stores its per-grain force (`contacts`) so that the
    // script can print the force on each
    let contacts = if pile.walls.is_empty() {
        ""
    } else {
        " contacts"
    };
    let (e_2022, e_new, alpha_2022) = lammps_restitutions(&pile.damping);
    let tangential = pile.tangential;
    let grain = pile.grain_material;
    let floor_mat = pile.floor_material;
    // Floor: E_in = 2(1 − ν)E*_wall, k = 8G*_wall.
    let wp = PairParams::mix(
        &Body::sphere(d_mean / 2.0, grain),
        &Body::flat_wall(floor_mat),
        floor_mat.friction,
    );
    let e_in = 2.0 * (1.0 - nu) * wp.e_star;
    let k_in = 8.0 * wp.g_star;
    // rolling resistance (empty without it): grain–grain, the floor, each wall
    let (r_mean, m_mean) = (
        0.5 * d_mean,
        pile.rho * 4.0 / 3.0 * std::f64::consts::PI * (0.5 * d_mean).powi(3),
    );
    let gp = PairParams::mix(
        &Body::sphere(r_mean, grain),
        &Body::sphere(r_mean, grain),
        grain.friction,
    );
    let (normal, gamma, limit) = normal_model(pile);
    let roll_pair = rolling_sds(pile, &gp, grain.rolling_friction, false, r_mean, m_mean);
    let roll_floor = rolling_sds(pile, &wp, floor_mat.rolling_friction, true, r_mean, m_mean);

    // every number of the script in the one form of all writers (shortest round trip)
    let [rho, e_mod, nu, mu, xgt, g, dt, e, e_2022, e_new, e_in, k_in, floor_mu, skin] = [
        rho,
        e_mod,
        nu,
        mu,
        xgt,
        g,
        dt,
        e,
        e_2022,
        e_new,
        e_in,
        k_in,
        floor_mat.friction,
        0.1 * d_mean,
    ]
    .map(Shortest);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# LAMMPS input equivalent to the forcechain run in {}",
        run_dir.display()
    );
    let _ = writeln!(
        s,
        "# written by forcechain {} export-lammps; see the notes at the end.",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        s,
        "# forcechain law: {law}; LAMMPS `mindlin` = no-slip 8G*a + Coulomb (not M-D)."
    );
    s.push_str("variable nsteps index 0\nvariable zero_velocities index 0\n");
    let sides = pile.walls.iter().any(|w| w.style == "xplane");
    let _ = writeln!(
        s,
        "units si\ndimension 2\natom_style sphere\natom_modify map array\nboundary {} {} p\nnewton off\ncomm_modify vel yes",
        if sides { "f" } else { "p" },
        if pile.cell.is_some() { "p" } else { "f" }
    );
    if pile.cell.is_some() {
        // a tilt beyond half the width is the same Lees–Edwards image shifted by a period
        s.push_str("box tilt large\n");
    } else {
        s.push_str("processors * 1 1   # MPI ranks split the periodic x only: the pile fills the bottom of the box\n");
    }
    s.push_str("read_data pile.data\n");
    let _ = writeln!(
        s,
        "set group all density {rho}   # sphere mass rho*pi*d^3/6 in this 2d build"
    );
    s.push_str("group mobile type 1\n");
    if n_fixed > 0 {
        s.push_str("group fixed type 2\nneigh_modify exclude group fixed fixed\n");
    }
    s.push_str("if \"${zero_velocities} == 1\" then \"velocity all set 0 0 0\" \"set group all omega 0 0 0\"\n");
    let _ = writeln!(s, "pair_style granular");
    let _ = writeln!(
        s,
        "pair_coeff * * {normal} {e_mod} {e_2022} {nu}{gamma} tangential {tangential} NULL {xgt} {mu} damping tsuji{roll_pair}{limit}"
    );
    if floor == "flat" {
        let _ = writeln!(
            s,
            "fix floor mobile wall/gran granular {normal} {e_in} {e_2022} {nu}{gamma} tangential {tangential} {k_in} {xgt} {floor_mu} damping tsuji{roll_floor}{limit} yplane 0.0 NULL{contacts}"
        );
    }
    // the walls beside the floor, wall k as fix wall{k}, with the same conversion
    for (k, w) in pile.walls.iter().enumerate() {
        let wp = PairParams::mix(
            &Body::sphere(d_mean / 2.0, grain),
            &Body::flat_wall(w.material),
            w.material.friction,
        );
        let roll = rolling_sds(pile, &wp, w.material.rolling_friction, true, r_mean, m_mean);
        let _ = writeln!(
            s,
            "fix wall{k} mobile wall/gran granular {normal} {} {e_2022} {nu}{gamma} tangential {tangential} {} {xgt} {} damping tsuji{roll}{limit} {} {}{}{contacts}",
            Shortest(2.0 * (1.0 - pile.nu) * wp.e_star),
            Shortest(8.0 * wp.g_star),
            Shortest(w.material.friction),
            w.style,
            w.bounds,
            w.wiggle
        );
    }
    let _ = writeln!(s, "fix grav mobile gravity {g} vector 0 -1 0\nfix integrate mobile nve/sphere\nfix flat all enforce2d");
    if let Some(c) = pile.cell {
        // Lees–Edwards shear in the lab frame: the box tilts at γ̇ H, and a grain through
        // the y boundary (and a ghost across it) takes the box's velocity γ̇ H, as ours
        // take the image's Δv (docs/cells.md); the cell's size is held as it ended
        if c.shear_rate != 0.0 {
            let _ = writeln!(
                s,
                "fix shear all deform 1 xy erate {} remap v flip yes",
                Shortest(c.shear_rate)
            );
        }
        s.push_str("# a bi-periodic cell: its size is held as the run ended (a pressure servo or an\n# imposed strain of the run is not exported)\n");
    }
    let _ = writeln!(
        s,
        "timestep {dt}\nneighbor {skin} bin\nneigh_modify delay 0 every 1 check yes"
    );
    s.push_str(
        "compute ids all property/local patom1 patom2\ncompute pf all pair/local dist fx fy fz\n",
    );
    if !pile.walls.is_empty() {
        // the force of the grains on each boundary: minus the sum of its per-grain forces
        let mut names: Vec<String> = pile
            .walls
            .iter()
            .enumerate()
            .map(|(k, _)| format!("wall{k}"))
            .collect();
        if floor == "flat" {
            names.insert(0, "floor".into());
        }
        for n in &names {
            let _ = writeln!(
                s,
                "compute f_{n} mobile reduce sum f_{n}[2] f_{n}[3]\nvariable {n}_fx equal -c_f_{n}[1]\nvariable {n}_fy equal -c_f_{n}[2]"
            );
        }
        let cols: Vec<String> = names.iter().map(|n| format!("v_{n}_fx v_{n}_fy")).collect();
        let _ = writeln!(s, "thermo_style custom step time ke {}", cols.join(" "));
        s.push_str(
            "# settle until the kinetic energy per grain is below ketol m g d (0: run nsteps)\n",
        );
        let m = pile.rho * std::f64::consts::PI * d_mean.powi(3) / 6.0;
        let _ = writeln!(
            s,
            "variable ketol index 0\nvariable kepp equal ke/atoms/{}",
            Shortest(m * pile.g * d_mean)
        );
        s.push_str("if \"${ketol} > 0\" then \"fix settled all halt 1000 v_kepp < ${ketol} error continue\"\n");
        s.push_str("thermo 1000\nrun ${nsteps}\n");
        for n in &names {
            let _ = writeln!(s, "print \"force on {n}: ${{{n}_fx}} ${{{n}_fy}}\"");
        }
    } else {
        s.push_str("thermo 1000\nrun ${nsteps}\n");
    }
    s.push_str("# the final state: atoms and pair forces (fx fy fz = force on the first atom)\n");
    s.push_str("dump atoms all custom 1 atoms.dump id type x y radius vx vy omegaz\ndump_modify atoms format float %.17g\n");
    s.push_str("dump pairs all local 1 pairs.dump c_ids[1] c_ids[2] c_pf[1] c_pf[2] c_pf[3] c_pf[4]\ndump_modify pairs format float %.17g\n");
    s.push_str("run 0\nundump atoms\nundump pairs\n");
    let _ = writeln!(
        s,
        "# Notes: damping e_L = {e_2022} solves alpha_T(e_L) = {alpha_2022} for LAMMPS 2022 (no sqrt 2 in its tsuji);\n\
         # for a LAMMPS that multiplies by sqrt(2) itself use e_L = {e_new}. Floor: E_in = 2(1-nu)E*_wall = {e_in},\n\
         # k = 8G*_wall = {k_in} (this version's wall/gran formulas). forcechain's requested e = {e}."
    );
    s
}

/// The restitutions `e_L` that make LAMMPS's `damping tsuji` give our damping coefficient,
/// for LAMMPS 2022 (η = α_T(e_L) √(m* k_n)) and for newer builds (η = α_T(e_L) √(2 m* k_n)),
/// and α_T(e_L) for LAMMPS 2022 as the script's note writes it: `tsuji` (η = α √(2 m* k_n))
/// needs α_T(e_L) = √2 α there and α_T(e_L) = α in newer builds; `tsuji-lammps2022`
/// (η = α √(m* k_n)) needs α and α/√2.
fn lammps_restitutions(damping: &NormalDamping) -> (f64, f64, String) {
    use std::f64::consts::SQRT_2;
    match *damping {
        NormalDamping::None => (1.0, 1.0, "0".into()),
        NormalDamping::Tsuji { alpha } => (
            tsuji_inverse(SQRT_2 * alpha),
            tsuji_inverse(alpha),
            format!("sqrt(2)*{}", Shortest(alpha)),
        ),
        NormalDamping::TsujiReducedMass { alpha } => (
            tsuji_inverse(alpha),
            tsuji_inverse(alpha / SQRT_2),
            format!("{} (contact.damping = tsuji-lammps2022)", Shortest(alpha)),
        ),
    }
}

/// The columns read from a `dump custom` of atoms; any others (`type`, ...) are ignored.
const ATOM_COLUMNS: Columns = Columns {
    required: &["id", "x", "y", "radius"],
    optional: &["vx", "vy", "omegaz"],
    unused: &[],
    others_allowed: true,
};

/// The section of a dump whose header line starts with `item` (`ITEM: ATOMS`, `ITEM:
/// ENTRIES`) as a table of blank-separated columns named by the rest of that line, read by
/// the one table reader ([`Table`]); its line numbers are those of the file. Also returns
/// the header's line.
fn section(
    path: &Path,
    lines: &[&str],
    item: &str,
    columns: Columns,
) -> Result<(Table, usize), RunError> {
    let at = lines
        .iter()
        .position(|l| l.starts_with(item))
        .ok_or_else(|| bad(path, 1, format!("no {item}")))?;
    let names = lines[at][item.len()..].trim();
    let end = lines[at + 1..]
        .iter()
        .position(|l| l.starts_with("ITEM:"))
        .map_or(lines.len(), |k| at + 1 + k);
    let mut text = String::from(names);
    for l in &lines[at + 1..end] {
        text.push('\n');
        text.push_str(l);
    }
    let table = Table::from_text(path, &text, Separator::Whitespace, at as u64 + 1, columns)
        .map_err(RunError::from_table)?;
    Ok((table, at + 1))
}

/// The box's x bounds (lo, width) from `ITEM: BOX BOUNDS`.
fn x_bounds(path: &Path, lines: &[&str]) -> Result<(f64, f64), RunError> {
    let find = |p: &str| lines.iter().position(|l| l.starts_with(p));
    let bounds =
        find("ITEM: BOX BOUNDS").ok_or_else(|| bad(path, 1, "no ITEM: BOX BOUNDS".into()))?;
    let xline = lines
        .get(bounds + 1)
        .ok_or_else(|| bad(path, bounds + 2, "missing x bounds".into()))?;
    let xb: Vec<f64> = xline
        .split_whitespace()
        .filter_map(|v| v.parse().ok())
        .collect();
    if !(xb.len() >= 2 && xb[1] > xb[0] && (xb[1] - xb[0]).is_finite()) {
        return Err(bad(
            path,
            bounds + 2,
            format!("bad x bounds \"{xline}\": expected two numbers xlo < xhi"),
        ));
    }
    Ok((xb[0], xb[1] - xb[0]))
}

/// The grains of a `dump custom` of atoms, in the order of their ids, and the periodic width.
fn read_atoms(atoms: &Path) -> Result<(Vec<Grain>, Vec<i64>, f64), RunError> {
    let text = read(atoms)?;
    let lines: Vec<&str> = text.lines().collect();
    let (x0, width) = x_bounds(atoms, &lines)?;
    let (mut t, _) = section(atoms, &lines, "ITEM: ATOMS", ATOM_COLUMNS)?;
    let mut by_id: Vec<(i64, Grain)> = Vec::new();
    t.for_each(|r| {
        let x = r.f64("x")? - x0;
        by_id.push((
            r.int("id")?,
            Grain {
                id: 0,
                x: x - width * (x / width).floor(),
                y: r.f64("y")?,
                vx: r.parse_or("vx", 0.0, table::finite)?,
                vy: r.parse_or("vy", 0.0, table::finite)?,
                omega: r.parse_or("omegaz", 0.0, table::finite)?,
                radius: r.f64("radius")?,
                mass: 0.0,
            },
        ));
        Ok(())
    })
    .map_err(RunError::from_table)?;
    by_id.sort_by_key(|g| g.0);
    let ids = by_id.iter().map(|g| g.0).collect();
    let grains = by_id
        .into_iter()
        .enumerate()
        .map(|(k, (_, mut g))| {
            g.id = k;
            g
        })
        .collect();
    Ok((grains, ids, width))
}

/// One line of a `dump local` of pairs.
struct PairForce {
    /// The line in the file.
    line: u64,
    /// The two atom ids.
    ids: (i64, i64),
    /// fx, fy: the force on the first atom from the second (N).
    force: (f64, f64),
}

/// The pairs of a `dump local`.
fn read_pairs(pairs: &Path) -> Result<Vec<PairForce>, RunError> {
    let text = read(pairs)?;
    let lines: Vec<&str> = text.lines().collect();
    let (mut t, header_line) = section(pairs, &lines, "ITEM: ENTRIES", Columns::ANY)?;
    // two atom ids, then fx fy [fz] — or dist fx fy fz, as `export-lammps` writes; the
    // columns are named after computes (c_pf[1], ...), so they are read by position
    let fcol = match t.header().len() {
        4 | 5 => 2,
        6 => 3,
        _ => {
            return Err(bad(
                pairs,
                header_line,
                format!(
                    "expected columns `patom1 patom2 [dist] fx fy [fz]`, got {:?}",
                    t.header()
                ),
            ))
        }
    };
    let mut out = Vec::new();
    t.for_each(|r| {
        out.push(PairForce {
            line: r.line(),
            ids: (
                r.parse_at(0, table::integer)?,
                r.parse_at(1, table::integer)?,
            ),
            force: (
                r.parse_at(fcol, table::finite)?,
                r.parse_at(fcol + 1, table::finite)?,
            ),
        });
        Ok(())
    })
    .map_err(RunError::from_table)?;
    Ok(out)
}

/// Reads a LAMMPS `dump custom` of atoms (`id x y radius`, optionally `vx vy omegaz`)
/// and a `dump local` of pairs — columns `patom1 patom2 fx fy [fz]` or
/// `patom1 patom2 dist fx fy fz` (as `export-lammps` writes), fx fy being the force
/// on the first atom from the second (compute pair/local) — into a frame. The
/// box's x extent is the periodic width. Floor contacts (fix wall/gran) are not
/// in a pair dump. Both sections are read by the one table reader ([`Table`]): atom
/// columns by name in any order, errors naming file, line and column.
pub fn read_frame(atoms: &Path, pairs: &Path) -> Result<Frame, RunError> {
    let (grains, ids, width) = read_atoms(atoms)?;
    let index: std::collections::BTreeMap<i64, usize> =
        ids.iter().enumerate().map(|(k, &id)| (id, k)).collect();
    let mut contacts = Vec::new();
    for p in read_pairs(pairs)? {
        let (a, b) = p.ids;
        let (Some(&i), Some(&j)) = (index.get(&a), index.get(&b)) else {
            return Err(bad(
                pairs,
                p.line as usize,
                format!("atom id {a} or {b} not in {}", atoms.display()),
            ));
        };
        let (gi, gj) = (&grains[i], &grains[j]);
        let mut dx = gj.x - gi.x;
        if dx > 0.5 * width {
            dx -= width;
        } else if dx < -0.5 * width {
            dx += width;
        }
        let dy = gj.y - gi.y;
        let r = dx.hypot(dy);
        if r.is_nan() || r <= 0.0 {
            continue;
        }
        let (nx, ny) = (dx / r, dy / r);
        // pair/local fx, fy: force on the first atom; the force on j from i is its opposite
        let (fx, fy) = (-p.force.0, -p.force.1);
        let overlap = gi.radius + gj.radius - r;
        let li = gi.radius - 0.5 * overlap;
        contacts.push(Contact {
            i,
            j: Some(j),
            fn_: fx * nx + fy * ny,
            ft: -fx * ny + fy * nx,
            nx,
            ny,
            cx: {
                let c = gi.x + li * nx;
                c - width * (c / width).floor()
            },
            cy: gi.y + li * ny,
            overlap,
            sliding: false,
            mr: 0.0,
        });
    }
    Frame::new(grains, contacts, width).map_err(|e| RunError::Analysis(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use forcechain_core::contact::damping::clamped_restitution_alpha;

    /// Each damping's e_L for LAMMPS 2022 gives, through Tsuji's polynomial without √2,
    /// the coefficient η/√(m* k_n) of ours (to the bisection's 1e-12).
    #[test]
    fn each_damping_is_written_as_the_restitution_lammps_needs() {
        use std::f64::consts::SQRT_2;
        let e = 0.5;
        let (e22, e_new, note) = lammps_restitutions(&registry::damping("tsuji", e).unwrap());
        let alpha = clamped_restitution_alpha(e);
        assert!((tsuji_alpha(e22) - SQRT_2 * alpha).abs() < 1e-12, "{e22}");
        assert!((tsuji_alpha(e_new) - alpha).abs() < 1e-12, "{e_new}");
        assert!(note.starts_with("sqrt(2)*"), "{note}");
        // LAMMPS 2022's own form: the requested e itself
        let (e22, e_new, note) =
            lammps_restitutions(&registry::damping("tsuji-lammps2022", e).unwrap());
        assert!((e22 - e).abs() < 1e-12, "{e22}");
        assert!((tsuji_alpha(e_new) - tsuji_alpha(e) / SQRT_2).abs() < 1e-12);
        assert!(note.contains("tsuji-lammps2022"), "{note}");
        assert_eq!(lammps_restitutions(&NormalDamping::None).0, 1.0);
    }
}
