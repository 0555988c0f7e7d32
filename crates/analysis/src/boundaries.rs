//! What the boundaries carry: the force balance of a static pile against its floor,
//! walls and bodies, and how far each boundary's contacts are from sliding.
//!
//! For each boundary b (the floor j = −1, driver k at j = −2 − k) the force of the
//! grains on it is F_b = Σ (f_n n + f_t t) over its contacts (n from the grain to the
//! boundary, t = (−n_y, n_x)), and what it carries is C_b = −F_b,y. The grains obey
//! Σ_b (−F_b) − M g ŷ = Σ m a, so in a static pile Σ_b C_b = M g to the residual Σ m a_y
//! (a free body's own load passes through the grains to the floor and cancels against
//! the grains' push on the body). The mobilisation of a contact is |f_t| / (μ N),
//! 1 at the Coulomb limit; with a rolling law (contacts.csv's `mr`) its rolling
//! mobilisation is |M_r| / (μ_r R_r N), 1 at the rolling limit, with R_r = R_i R_j /
//! (R_i + R_j) between grains and R_i on a boundary (on a body: with its radius). N is the
//! limits' load: f_n, or f_n + 2 F_c with DMT cohesion (F_c = 2π w R_r, run.json's
//! `contact.cohesion` and `material.surface_energy`).

use crate::table::{Columns, Table};
use crate::AnalysisError;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// One boundary's share.
#[derive(Clone, Debug, Serialize)]
pub struct BoundaryForce {
    /// Its j in contacts.csv.
    pub j: i64,
    /// "floor", "wall" or "body".
    pub kind: String,
    /// Its contacts in force.
    pub contacts: usize,
    /// (F_x, F_y): the force of the grains on it (N).
    #[serde(rename = "force_N")]
    pub force_n: [f64; 2],
    /// C_b / (M g): the share of the grains' weight it carries.
    pub weight_share: f64,
    /// μ of its contacts, from run.json.
    pub friction: Option<f64>,
    /// Mean of |f_t| / (μ f_n) over its contacts.
    pub mobilisation_mean: Option<f64>,
    /// The share of its contacts with |f_t| ≥ 0.99 μ f_n (at the Coulomb limit).
    pub at_coulomb_share: Option<f64>,
    /// μ_r of its contacts, from run.json (with a rolling law).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rolling_friction: Option<f64>,
    /// Mean of |M_r| / (μ_r R_r f_n) over its contacts (with a rolling law).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rolling_mobilisation_mean: Option<f64>,
    /// The share of its contacts with |M_r| ≥ 0.99 μ_r R_r f_n (with a rolling law).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at_rolling_limit_share: Option<f64>,
}

/// The force balance of the pile and what each boundary carries.
#[derive(Clone, Debug, Serialize)]
pub struct ForceBalance {
    /// The grains' weight M g (N).
    #[serde(rename = "weight_N")]
    pub weight_n: f64,
    /// Σ_b C_b / (M g): 1 in a static state.
    pub carried_share: f64,
    /// (Σ_b C_b − M g) / (M g): the grains' residual Σ m a_y over their weight.
    pub residual_share: f64,
    /// The floor's, the walls' and the bodies' shares of the weight.
    pub floor_share: f64,
    /// See `floor_share`.
    pub walls_share: f64,
    /// See `floor_share`.
    pub bodies_share: f64,
    /// Each boundary with contacts, in j order (−1, −2, …).
    pub boundaries: Vec<BoundaryForce>,
    /// Mean |f_t| / (μ f_n) over the grain–grain contacts (μ the grains').
    pub interior_mobilisation_mean: Option<f64>,
    /// The share of grain–grain contacts at the Coulomb limit.
    pub interior_at_coulomb_share: Option<f64>,
    /// Mean |M_r| / (μ_r R_r f_n) over the grain–grain contacts (with a rolling law).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interior_rolling_mobilisation_mean: Option<f64>,
    /// The share of grain–grain contacts at the rolling limit (with a rolling law).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub interior_at_rolling_limit_share: Option<f64>,
}

const COLUMNS: Columns = Columns {
    required: &["i", "j", "fn", "ft", "nx", "ny", "sliding"],
    optional: &["mr"],
    unused: &[],
    others_allowed: true,
};

const MASS: Columns = Columns {
    required: &["mass", "radius"],
    optional: &[],
    unused: &[],
    others_allowed: true,
};

/// What run.json says of one boundary: its kind, μ, μ_r (with a rolling law; the grains'
/// where the table does not say) and a body's radius.
#[derive(Clone, Copy)]
struct Known {
    kind: &'static str,
    mu: Option<f64>,
    mu_r: Option<f64>,
    radius: Option<f64>,
}

/// The boundaries named by run.json's configuration: the floor (j = −1), then the walls
/// and the bodies (j = −2 − k).
fn boundaries(config: &serde_json::Value) -> BTreeMap<i64, Known> {
    let mut out = BTreeMap::new();
    let rolls = config["contact"]
        .get("rolling")
        .is_some_and(|r| r.is_string());
    let get = |v: &serde_json::Value, k: &str| v.get(k).and_then(|f| f.as_f64());
    let known = |kind, v: &serde_json::Value| Known {
        kind,
        mu: get(v, "friction"),
        mu_r: rolls.then(|| get(v, "rolling_friction").unwrap_or(0.0)),
        radius: get(v, "radius"),
    };
    out.insert(-1, known("floor", &config["floor"]));
    let mut k = 0;
    for (name, kind) in [("walls", "wall"), ("bodies", "body")] {
        for d in config
            .get(name)
            .and_then(|w| w.as_array())
            .into_iter()
            .flatten()
        {
            out.insert(-2 - k, known(kind, d));
            k += 1;
        }
    }
    out
}

/// Sums of |f_t| / (μ f_n): (count, Σ ratio, count at the limit).
#[derive(Default, Clone, Copy)]
struct Mobilised(usize, f64, usize);

impl Mobilised {
    fn add(&mut self, fn_: f64, ft: f64, mu: Option<f64>, sliding: bool) {
        if let Some(mu) = mu.filter(|&m| m > 0.0) {
            if fn_ > 0.0 {
                let r = ft.abs() / (mu * fn_);
                self.0 += 1;
                self.1 += r;
                self.2 += (sliding || r >= 0.99) as usize;
            }
        }
    }
    fn mean(&self) -> Option<f64> {
        (self.0 > 0).then(|| self.1 / self.0 as f64)
    }
    fn at_limit(&self) -> Option<f64> {
        (self.0 > 0).then(|| self.2 as f64 / self.0 as f64)
    }
}

/// The force balance of the run in `dir` (grains.csv, contacts.csv, run.json); `None`
/// for a rough floor, whose fixed grains grains.csv does not mark, or without gravity.
pub fn force_balance(dir: &Path) -> Result<Option<ForceBalance>, AnalysisError> {
    let run_json = dir.join("run.json");
    let v: serde_json::Value = std::fs::read_to_string(&run_json)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
    let config = &v["config"];
    let g = config["domain"]["gravity"].as_f64().unwrap_or(9.8);
    if config["domain"]["floor"].as_str() == Some("rough") || g <= 0.0 {
        return Ok(None);
    }
    let known = boundaries(config);
    let grain_mu = config["material"]["friction"].as_f64();
    let grain_mu_r = known[&-1].mu_r.map(|_| {
        config["material"]["rolling_friction"]
            .as_f64()
            .unwrap_or(0.0)
    });
    let mut mass = 0.0;
    // with DMT cohesion the limits' load is f_n + 2 F_c, F_c = κ R_r with κ = 2π w
    let kappa = match config["contact"]["cohesion"].as_str() {
        Some("dmt") => {
            2.0 * std::f64::consts::PI
                * config["material"]["surface_energy"].as_f64().unwrap_or(0.0)
        }
        _ => 0.0,
    };
    let mut radius = Vec::new();
    Table::open(&dir.join("grains.csv"), MASS)?.for_each(|r| {
        mass += r.f64("mass")?;
        radius.push(r.f64("radius")?);
        Ok(())
    })?;
    let weight = mass * g;
    let mut per: BTreeMap<i64, ([f64; 2], usize, Mobilised, Mobilised)> = BTreeMap::new();
    let (mut interior, mut interior_rolling) = (Mobilised::default(), Mobilised::default());
    let r_of = |k: i64| -> f64 { radius.get(k as usize).copied().unwrap_or(f64::NAN) };
    Table::open(&dir.join("contacts.csv"), COLUMNS)?.for_each(|r| {
        let j = r.int("j")?;
        let (fn_, ft, nx, ny) = (r.f64("fn")?, r.f64("ft")?, r.f64("nx")?, r.f64("ny")?);
        let sliding = r.bool("sliding")?;
        let mr = r.parse_or("mr", None, |s| crate::table::finite(s).map(Some))?;
        let ri = r_of(r.int("i")?);
        if j >= 0 {
            let rj = r_of(j);
            let r_r = ri * rj / (ri + rj);
            let load = fn_ + 2.0 * kappa * r_r;
            interior.add(load, ft, grain_mu, sliding);
            if let Some(mr) = mr {
                interior_rolling.add(load, mr / r_r, grain_mu_r, false);
            }
            return Ok(());
        }
        let b = known.get(&j).copied();
        let r_r = match b.and_then(|k| k.radius) {
            Some(rb) => ri * rb / (ri + rb),
            None => ri,
        };
        let load = fn_ + 2.0 * kappa * r_r;
        let e = per.entry(j).or_default();
        e.0[0] += fn_ * nx - ft * ny;
        e.0[1] += fn_ * ny + ft * nx;
        e.1 += 1;
        e.2.add(load, ft, b.and_then(|k| k.mu), sliding);
        if let Some(mr) = mr {
            e.3.add(load, mr / r_r, b.and_then(|k| k.mu_r), false);
        }
        Ok(())
    })?;
    let mut shares = [0.0; 3];
    let boundaries: Vec<BoundaryForce> = per
        .into_iter()
        .rev()
        .map(|(j, (f, n, m, mr))| {
            let b = known.get(&j).copied().unwrap_or(Known {
                kind: "wall",
                mu: None,
                mu_r: None,
                radius: None,
            });
            let (kind, friction) = (b.kind, b.mu);
            let share = -f[1] / weight;
            shares[match kind {
                "floor" => 0,
                "wall" => 1,
                _ => 2,
            }] += share;
            BoundaryForce {
                j,
                kind: kind.to_string(),
                contacts: n,
                force_n: f,
                weight_share: share,
                friction,
                mobilisation_mean: m.mean(),
                at_coulomb_share: m.at_limit(),
                rolling_friction: b.mu_r,
                rolling_mobilisation_mean: mr.mean(),
                at_rolling_limit_share: mr.at_limit(),
            }
        })
        .collect();
    let carried: f64 = shares.iter().sum();
    Ok(Some(ForceBalance {
        weight_n: weight,
        carried_share: carried,
        residual_share: carried - 1.0,
        floor_share: shares[0],
        walls_share: shares[1],
        bodies_share: shares[2],
        boundaries,
        interior_mobilisation_mean: interior.mean(),
        interior_at_coulomb_share: interior.at_limit(),
        interior_rolling_mobilisation_mean: interior_rolling.mean(),
        interior_at_rolling_limit_share: interior_rolling.at_limit(),
    }))
}

impl ForceBalance {
    /// The line `analyze` prints.
    pub fn line(&self) -> String {
        let mut s = format!(
            "force balance: the boundaries carry {:.5} of the grains' weight {:.4e} N (",
            self.carried_share, self.weight_n
        );
        let mut parts = Vec::new();
        if self.boundaries.iter().any(|b| b.kind == "floor") {
            parts.push(format!("floor {:.4}", self.floor_share));
        }
        for (kind, total) in [("wall", self.walls_share), ("body", self.bodies_share)] {
            let each: Vec<String> = self
                .boundaries
                .iter()
                .filter(|b| b.kind == kind)
                .map(|b| format!("j={} {:.4}", b.j, b.weight_share))
                .collect();
            if !each.is_empty() {
                let name = if kind == "wall" { "walls" } else { "bodies" };
                parts.push(format!("{name} {total:.4}: {}", each.join(", ")));
            }
        }
        s += &parts.join("; ");
        s += &format!("); residual {:.1e} of the weight", self.residual_share);
        let walls: Vec<&BoundaryForce> = self.boundaries.iter().filter(|b| b.j <= -2).collect();
        if let (false, Some(i)) = (walls.is_empty(), self.interior_mobilisation_mean) {
            let m: Vec<String> = walls
                .iter()
                .filter_map(|b| b.mobilisation_mean.map(|m| format!("j={} {m:.2}", b.j)))
                .collect();
            s += &format!(
                "\nmobilisation |ft|/(mu fn): interior {i:.2}; {}",
                m.join(", ")
            );
        }
        if let Some(i) = self.interior_rolling_mobilisation_mean {
            let m: Vec<String> = (self.boundaries.iter())
                .filter_map(|b| {
                    b.rolling_mobilisation_mean
                        .map(|m| format!("{} {m:.2}", b.kind_j()))
                })
                .collect();
            let at = self.interior_at_rolling_limit_share.unwrap_or(0.0);
            let sliding = self.interior_mobilisation_mean.unwrap_or(f64::NAN);
            s += &format!(
                "\nrolling mobilisation |mr|/(mu_r R_r fn): interior {i:.2} ({:.1} % at the limit; \
                 sliding |ft|/(mu fn) {sliding:.2}); {}",
                100.0 * at,
                m.join(", ")
            );
        }
        s
    }
}

impl BoundaryForce {
    /// "floor", or "j=K" for a wall or body.
    fn kind_j(&self) -> String {
        match self.kind.as_str() {
            "floor" => "floor".into(),
            _ => format!("j={}", self.j),
        }
    }
}
