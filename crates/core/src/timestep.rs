//! Time-step rules (docs/model.md §5, paper eq. 7).

/// Rayleigh time T_R = π R √(ρ/G) / (0.1631 ν + 0.8766) of a grain of radius `r` (s).
///
/// ```
/// // docs/model.md §5: the paper's sand (d = 2.5 mm) has T_R ≈ 35.2 µs.
/// let m = forcechain_core::Material::PAPER_SAND;
/// let tr = forcechain_core::timestep::rayleigh_time(1.25e-3, &m);
/// assert!((tr - 35.22e-6).abs() < 0.05e-6);
/// ```
pub fn rayleigh_time(r: f64, m: &crate::Material) -> f64 {
    std::f64::consts::PI * r * (m.density / m.shear_modulus()).sqrt()
        / (0.1631 * m.poisson_ratio + 0.8766)
}

/// Hertz contact time of a pair at relative normal speed `v`:
/// t_c = 2.8683 (m*² / (R* E*² v))^{1/5} (s).
pub fn hertz_contact_time(p: &crate::PairParams, v: f64) -> f64 {
    2.8683 * (p.m_star * p.m_star / (p.r_star * p.e_star * p.e_star * v)).powf(0.2)
}
