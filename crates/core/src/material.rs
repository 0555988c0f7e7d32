//! Materials and the effective ("starred") parameters of a contacting pair.
//!
//! For bodies i and j (docs/model.md §2; a flat wall is a body with R → ∞ and
//! m → ∞, a rigid one also has E → ∞):
//!
//! * 1/R* = 1/R_i + 1/R_j
//! * 1/E* = (1 − ν_i²)/E_i + (1 − ν_j²)/E_j
//! * 1/G* = (2 − ν_i)/G_i + (2 − ν_j)/G_j, with G = E / (2(1 + ν))
//! * m* = m_i m_j / (m_i + m_j)

/// Elastic and frictional properties of one material.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Material {
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Young's modulus E (Pa). `f64::INFINITY` makes the body rigid.
    pub youngs_modulus: f64,
    /// Poisson's ratio ν (dimensionless, −1 < ν < 0.5).
    pub poisson_ratio: f64,
    /// Coulomb friction coefficient μ of this material's surface.
    pub friction: f64,
    /// Rolling-resistance coefficient μ_r of this material's surface (dimensionless):
    /// a contact carries a rolling moment of at most μ_r R_r F_n
    /// ([`crate::contact::rolling`]); used only when a rolling law is on.
    #[serde(default)]
    pub rolling_friction: f64,
}

impl Material {
    /// The sand of Sun & Wang (2008): ρ = 2650 kg/m³, E = 100 MPa, ν = 0.3, μ = 0.5.
    pub const PAPER_SAND: Material = Material {
        density: 2650.0,
        youngs_modulus: 100.0e6,
        poisson_ratio: 0.3,
        friction: 0.5,
        rolling_friction: 0.0,
    };

    /// Shear modulus G = E / (2(1 + ν)) (Pa).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Compliance term (1 − ν²)/E of the normal contact (1/Pa); zero for a rigid body.
    pub fn normal_compliance(&self) -> f64 {
        (1.0 - self.poisson_ratio * self.poisson_ratio) / self.youngs_modulus
    }

    /// Compliance term (2 − ν)/G of the tangential contact (1/Pa); zero for a rigid body.
    pub fn tangential_compliance(&self) -> f64 {
        (2.0 - self.poisson_ratio) / self.shear_modulus()
    }

    /// Mass of a sphere of radius `r`: m = ρ (4/3) π r³ (kg).
    pub fn sphere_mass(&self, r: f64) -> f64 {
        self.density * 4.0 / 3.0 * std::f64::consts::PI * r * r * r
    }
}

/// One side of a contact: its radius, mass and material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// Radius (m); `f64::INFINITY` for a flat wall.
    pub radius: f64,
    /// Mass (kg); `f64::INFINITY` for a fixed body or wall.
    pub mass: f64,
    /// Material of the body.
    pub material: Material,
}

impl Body {
    /// A solid sphere of radius `r` made of `material`, m = ρ(4/3)πr³.
    pub fn sphere(radius: f64, material: Material) -> Self {
        Body {
            radius,
            mass: material.sphere_mass(radius),
            material,
        }
    }

    /// A fixed flat wall (R → ∞, m → ∞) made of `material`.
    pub fn flat_wall(material: Material) -> Self {
        Body {
            radius: f64::INFINITY,
            mass: f64::INFINITY,
            material,
        }
    }
}

/// Effective parameters of a contacting pair, mixed once from the two bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairParams {
    /// Effective radius R* (m).
    pub r_star: f64,
    /// Effective Young's modulus E* (Pa).
    pub e_star: f64,
    /// Effective shear modulus G* (Pa).
    pub g_star: f64,
    /// Effective mass m* (kg).
    pub m_star: f64,
    /// Friction coefficient μ of the pair.
    pub friction: f64,
}

impl PairParams {
    /// Mixes the effective parameters of bodies `a` and `b`, with pair friction `friction`.
    ///
    /// Infinite radius, mass or modulus are allowed on one side (a wall, a fixed
    /// grain, a rigid body); both sides may not be rigid at once.
    pub fn mix(a: &Body, b: &Body, friction: f64) -> Self {
        let r_star = 1.0 / (1.0 / a.radius + 1.0 / b.radius);
        let e_star = 1.0 / (a.material.normal_compliance() + b.material.normal_compliance());
        let g_star =
            1.0 / (a.material.tangential_compliance() + b.material.tangential_compliance());
        let m_star = if a.mass.is_infinite() {
            b.mass
        } else if b.mass.is_infinite() {
            a.mass
        } else {
            a.mass * b.mass / (a.mass + b.mass)
        };
        PairParams {
            r_star,
            e_star,
            g_star,
            m_star,
            friction,
        }
    }

    /// Hertz prefactor K = (4/3) E* √R*, so that F_n = K α^{3/2} (N/m^{3/2}).
    pub fn hertz_k(&self) -> f64 {
        4.0 / 3.0 * self.e_star * self.r_star.sqrt()
    }

    /// Two identical spheres of radius `r` made of `m`, with the material's friction.
    pub fn identical_spheres(r: f64, m: Material) -> Self {
        let s = Body::sphere(r, m);
        Self::mix(&s, &s, m.friction)
    }

    /// Contact radius a = √(R* α) at overlap α (m); zero for α ≤ 0.
    #[inline]
    pub fn contact_radius(&self, overlap: f64) -> f64 {
        (self.r_star * overlap.max(0.0)).sqrt()
    }

    /// No-slip (Mindlin) tangential stiffness 8 G* a at contact radius `a` (N/m).
    #[inline]
    pub fn mindlin_stiffness(&self, a: f64) -> f64 {
        8.0 * self.g_star * a
    }
}

/// Elastic constants of a kind of pair, mixed once.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct Mixed {
    pub(crate) e_star: f64,
    pub(crate) g_star: f64,
    pub(crate) friction: f64,
    /// μ_r of the pair: the second material's (as μ is the caller's choice, the wall's
    /// for a wall).
    pub(crate) rolling_friction: f64,
}

impl Mixed {
    /// The constants of a pair of materials `a` and `b` with friction `friction`.
    pub(crate) fn of(a: &Material, b: &Material, friction: f64) -> Self {
        let p = PairParams::mix(&Body::sphere(1.0, *a), &Body::sphere(1.0, *b), friction);
        Mixed {
            e_star: p.e_star,
            g_star: p.g_star,
            friction,
            rolling_friction: b.rolling_friction,
        }
    }

    #[inline]
    pub(crate) fn pair(&self, r_star: f64, m_star: f64) -> PairParams {
        PairParams {
            r_star,
            e_star: self.e_star,
            g_star: self.g_star,
            m_star,
            friction: self.friction,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_grains_stiffness_ratio() {
        // docs/model.md §2: 8G*a / (2E*a) = 2(1−ν)/(2−ν) = 0.8235 at ν = 0.3.
        let p = PairParams::identical_spheres(1.25e-3, Material::PAPER_SAND);
        let ratio = (8.0 * p.g_star) / (2.0 * p.e_star);
        assert!((ratio - 2.0 * 0.7 / 1.7).abs() < 1e-12, "ratio {ratio}");
        assert!((p.r_star - 0.625e-3).abs() < 1e-15);
        // LAMMPS peer measured E* = 5.4945e7 and 8G* = 9.049e7 for this sand.
        assert!((p.e_star - 5.4945e7).abs() / 5.4945e7 < 1e-4);
        assert!((8.0 * p.g_star - 9.049e7).abs() / 9.049e7 < 1e-3);
    }

    #[test]
    fn rigid_wall_keeps_grain_side_only() {
        let m = Material::PAPER_SAND;
        let rigid = Material {
            youngs_modulus: f64::INFINITY,
            ..m
        };
        let g = Body::sphere(1e-3, m);
        let p = PairParams::mix(&g, &Body::flat_wall(rigid), 0.3);
        assert!((p.r_star - 1e-3).abs() < 1e-18);
        assert!((p.m_star - g.mass).abs() < 1e-18);
        assert!((p.e_star - m.youngs_modulus / (1.0 - 0.09)).abs() < 1e-3);
        assert_eq!(p.friction, 0.3);
    }
}
