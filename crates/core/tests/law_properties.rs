//! Property tests over random histories of δ and N for every tangential law
//! (issue 2, test 5).

use crate::common;

use common::{drive, work};
use forcechain_core::contact::tangential::LinearStiffness;
use forcechain_core::{
    hertz, LinearCoulomb, Material, MindlinDeresiewicz, MindlinDeresiewiczExact, MindlinNoSlip,
    PairParams, TangentialInput, TangentialLaw,
};
use proptest::prelude::*;

/// Rounding allowance on the Coulomb bound, relative to μN.
const TOL_COULOMB: f64 = 1e-12;

fn pair(mu: f64) -> PairParams {
    PairParams::identical_spheres(
        1.25e-3,
        Material {
            friction: mu,
            ..Material::PAPER_SAND
        },
    )
}

/// Random path of (α_k, Δδ_k); α in [0, 4 µm] with a share of exact zeros (open contact).
fn path() -> impl Strategy<Value = Vec<(f64, f64)>> {
    prop::collection::vec(
        (
            prop_oneof![3 => 0.0f64..4e-6, 1 => Just(0.0)],
            -2e-7f64..2e-7,
        ),
        1..300,
    )
}

fn check_bounds<L: TangentialLaw>(
    law: L,
    mu: f64,
    steps: &[(f64, f64)],
) -> Result<(), TestCaseError> {
    let p = pair(mu);
    let mut h = L::History::default();
    for &(alpha, dd) in steps {
        let nf = hertz(&p, alpha);
        let out = law.update(&mut h, &TangentialInput::new(&p, &nf, dd));
        prop_assert!(
            out.force.is_finite(),
            "{}: NaN/inf at α = {alpha:e}",
            L::NAME
        );
        prop_assert!(
            out.force.abs() <= mu * nf.elastic * (1.0 + TOL_COULOMB),
            "{}: |T| = {} > μN = {}",
            L::NAME,
            out.force.abs(),
            mu * nf.elastic
        );
        prop_assert_eq!(L::force(&h), out.force);
        if mu == 0.0 || alpha == 0.0 {
            prop_assert_eq!(out.force, 0.0);
        }
    }
    Ok(())
}

/// Substeps per random step, so that the path is resolved finely compared with δ_s.
const SUBSTEPS: usize = 32;
/// Allowance relative to the largest possible dissipation Σ|Δδ|μN.
///
/// Not only integration error: Thornton's scheme remembers one pair of turning
/// points (T*, T**), not the whole stack a nested loop would need, so a path of
/// nested reversals can end at δ = 0 with a residual T and return slightly more
/// work than it took. Proptest found such paths (kept in
/// `law_properties.proptest-regressions`): one returns 1.3e-6 of Σ|Δδ|μN at 32
/// substeps and 3.9e-5 refined to 2048 substeps (so it is the scheme, not the
/// step size), a second 1.2e-4 at 32 substeps; 20 000 uniformly random paths
/// returned none. 1e-3 bounds that defect while still failing a law that
/// creates energy at the scale of μN.
const TOL_WORK: f64 = 1e-3;

/// At constant N, a path that starts virgin and returns to δ = 0 absorbs work ≥ 0.
fn check_dissipation<L: TangentialLaw>(law: L, steps: &[f64]) -> Result<(), TestCaseError> {
    let p = pair(0.5);
    let alpha = 2e-6;
    let mut h = L::History::default();
    drive(&law, &p, &mut h, 0.0, &[(alpha, 0.0)]);
    let total: f64 = steps.iter().sum();
    let mut path: Vec<(f64, f64)> = steps
        .iter()
        .chain(std::iter::once(&-total)) // close the cycle in δ
        .flat_map(|&d| std::iter::repeat_n((alpha, d / SUBSTEPS as f64), SUBSTEPS))
        .collect();
    path.shrink_to_fit();
    let s = drive(&law, &p, &mut h, 0.0, &path);
    let w = work(0.0, 0.0, &s);
    let scale: f64 =
        path.iter().map(|x| x.1.abs()).sum::<f64>() * p.friction * hertz(&p, alpha).elastic;
    prop_assert!(
        w >= -TOL_WORK * scale,
        "{}: work {w:e} < 0 over a closed cycle (scale {scale:e})",
        L::NAME
    );
    Ok(())
}

const LINEAR: LinearCoulomb = LinearCoulomb {
    stiffness: LinearStiffness::HertzAtOverlap(1e-6),
};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn coulomb_bound_and_finiteness(steps in path(), mu in prop_oneof![Just(0.0), 0.0f64..1.0]) {
        check_bounds(MindlinDeresiewicz, mu, &steps)?;
        check_bounds(MindlinNoSlip, mu, &steps)?;
        check_bounds(MindlinDeresiewiczExact, mu, &steps)?;
        check_bounds(LINEAR, mu, &steps)?;
        check_bounds(LinearCoulomb { stiffness: LinearStiffness::Fixed(1e5) }, mu, &steps)?;
    }

    #[test]
    fn no_energy_created_over_closed_cycle(
        steps in prop::collection::vec(-3e-8f64..3e-8, 1..400)
    ) {
        check_dissipation(MindlinDeresiewicz, &steps)?;
        check_dissipation(MindlinNoSlip, &steps)?;
        check_dissipation(MindlinDeresiewiczExact, &steps)?;
        check_dissipation(LINEAR, &steps)?;
    }
}

/// The largest random step used above against δ_s = 3μN/(16G*a), so that the
/// paths do reach micro-slip and gross sliding rather than stay elastic.
#[test]
fn random_paths_reach_the_nonlinear_range() {
    let p = pair(0.5);
    let nf = hertz(&p, 2e-6);
    let delta_s = 3.0 * 0.5 * nf.elastic / (16.0 * p.g_star * nf.contact_radius);
    assert!(
        3e-8 < delta_s && 400.0 * 3e-8 > 5.0 * delta_s,
        "δ_s = {delta_s:e}"
    );
}
