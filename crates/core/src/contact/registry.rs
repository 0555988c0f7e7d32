//! The one list of contact sub-models, by slot and name (docs/contact-models.md).
//!
//! A contact model is composed of one sub-model per slot: normal, damping,
//! tangential, rolling and cohesion. Each registered sub-model is one line of the macro below: its
//! configuration name, a one-line summary (the row of docs/contact-models.md, checked
//! by a test), the keyword of LAMMPS `pair granular` that `export-lammps` writes for it
//! (the same law or the nearest), and, for a tangential law, how it is built from [`TangentialParams`].
//! Configuration validation, `run`, `bench`, `export-lammps` and the documentation
//! all read this list, so a name cannot be accepted in one place and unknown in
//! another.
//!
//! The engine is generic over the tangential law (static calls, exact history
//! size), so a law is handed to a [`WithTangential`] visitor rather than returned.

use super::cohesion::Cohesion;
use super::damping::{tsuji_alpha, NormalDamping};
use super::rolling::Rolling;
use super::tangential::{
    LinearCoulomb, LinearStiffness, MindlinDeresiewicz, MindlinDeresiewiczExact, MindlinNoSlip,
    TangentialLaw,
};

/// The slot a sub-model fills in a contact model, and the `[contact]` key that names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// The elastic normal force F_n(δ) (not a key yet: Hertz is the one law).
    Normal,
    /// Normal dissipation, `contact.damping`.
    Damping,
    /// The tangential law with its per-contact history, `contact.tangential`.
    Tangential,
    /// Rolling resistance, a moment with its own history, `contact.rolling`.
    Rolling,
    /// Attraction between surfaces in contact, `contact.cohesion`.
    Cohesion,
}

impl Slot {
    /// The slot's name as in docs/contact-models.md.
    pub const fn name(self) -> &'static str {
        match self {
            Slot::Normal => "normal",
            Slot::Damping => "damping",
            Slot::Tangential => "tangential",
            Slot::Rolling => "rolling",
            Slot::Cohesion => "cohesion",
        }
    }
}

/// One registered sub-model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SubModel {
    /// Its slot.
    pub slot: Slot,
    /// Its name in configuration files.
    pub name: &'static str,
    /// One line: the law and its history (the row of docs/contact-models.md).
    pub summary: &'static str,
    /// The LAMMPS `pair granular` keyword `export-lammps` writes for it: the same law, or
    /// the nearest one LAMMPS has (docs/contact-models.md says which); `None`: not exported.
    pub lammps: Option<&'static str>,
}

/// The keys of `[contact]` a tangential law may be built from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentialParams {
    /// `contact.linear_stiffness`: a fixed k_t (N/m) for `linear-coulomb`.
    pub linear_stiffness: Option<f64>,
    /// `contact.linear_reference_overlap`: α_ref (m), k_t = 8 G* √(R* α_ref) when k_t is not given.
    pub linear_reference_overlap: f64,
}

/// Code generic over the tangential law: `with` receives the law the registry built.
pub trait WithTangential {
    /// What the visit returns.
    type Output;
    /// Runs with `law`.
    fn with<L: TangentialLaw>(self, law: L) -> Self::Output;
}

/// A name that no sub-model of its slot has.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownSubModel {
    /// The slot asked for.
    pub slot: Slot,
    /// The name given.
    pub name: String,
}

impl std::fmt::Display for UnknownSubModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let known: Vec<&str> = registered(self.slot).map(|s| s.name).collect();
        write!(
            f,
            "no {} sub-model is named {:?}: expected one of {known:?}",
            self.slot.name(),
            self.name
        )
    }
}

impl std::error::Error for UnknownSubModel {}

/// The names of a list of sub-models, in order (for `const` name lists).
pub const fn names<const N: usize>(list: &[SubModel; N]) -> [&'static str; N] {
    let mut out = [""; N];
    let mut i = 0;
    while i < N {
        out[i] = list[i].name;
        i += 1;
    }
    out
}

/// Registers the tangential laws: `Type, "summary", lammps, |params| constructor;` per
/// law, which makes [`TANGENTIAL`] and [`with_tangential`] from the same lines.
macro_rules! tangential_laws {
    ($($law:ty, $summary:literal, $lammps:expr, |$p:ident| $build:expr;)+) => {
        /// The tangential laws, the default first.
        pub const TANGENTIAL: [SubModel; [$(stringify!($law)),+].len()] = [$(SubModel {
            slot: Slot::Tangential,
            name: <$law as TangentialLaw>::NAME,
            summary: $summary,
            lammps: $lammps,
        }),+];

        /// Builds the tangential law `name` from `params` and hands it to `v`.
        pub fn with_tangential<V: WithTangential>(
            name: &str,
            params: &TangentialParams,
            v: V,
        ) -> Result<V::Output, UnknownSubModel> {
            $(if name == <$law as TangentialLaw>::NAME {
                let $p = params;
                return Ok(v.with::<$law>($build));
            })+
            Err(UnknownSubModel { slot: Slot::Tangential, name: name.to_string() })
        }
    };
}

tangential_laws! {
    MindlinDeresiewicz,
        "Thornton's incremental Mindlin–Deresiewicz scheme: micro-slip and load-history memory, 40 bytes",
        Some("mindlin"), |_p| MindlinDeresiewicz;
    MindlinNoSlip,
        "k_t = 8 G* a, Coulomb cap, T scaled by a/a_prev on unloading, 16 bytes",
        Some("mindlin"), |_p| MindlinNoSlip;
    LinearCoulomb,
        "constant k_t (contact.linear_stiffness, or 8 G* √(R* α_ref)), Coulomb cap, 8 bytes",
        Some("mindlin"), |p| LinearCoulomb {
            stiffness: match p.linear_stiffness {
                Some(k) => LinearStiffness::Fixed(k),
                None => LinearStiffness::HertzAtOverlap(p.linear_reference_overlap),
            },
        };
    MindlinDeresiewiczExact,
        "Mindlin–Deresiewicz by the method of dimensionality reduction, exact for any history, 280 bytes",
        Some("mindlin"), |_p| MindlinDeresiewiczExact;
}

/// The normal force laws.
pub const NORMAL: [SubModel; 1] = [SubModel {
    slot: Slot::Normal,
    name: "hertz",
    summary: "Hertz: F_n = (4/3) E* √R* δ^{3/2}, from the overlap, never integrated",
    lammps: Some("hertz/material"),
}];

/// The normal damping laws, the default first.
pub const DAMPING: [SubModel; 2] = [
    SubModel {
        slot: Slot::Damping,
        name: "tsuji",
        summary: "η_n = α √(2 m* (4/3) E* a), α solved for the restitution e with the no-attraction clamp",
        lammps: Some("tsuji"),
    },
    SubModel {
        slot: Slot::Damping,
        name: "tsuji-lammps2022",
        summary: "η_n = α_T(e) √(m* (4/3) E* a) with Tsuji's polynomial, as LAMMPS 2022's `damping tsuji`",
        lammps: Some("tsuji"),
    },
];

/// The rolling-resistance laws, "none" (the default) first.
pub const ROLLING: [SubModel; 2] = [
    SubModel {
        slot: Slot::Rolling,
        name: "none",
        summary: "no rolling moment: grains roll freely",
        lammps: None,
    },
    SubModel {
        slot: Slot::Rolling,
        name: "epsd",
        summary: "Ai et al.'s type C: spring k_r = 2.25 μ_r² R_r² k_n, dashpot η_r, moment at most μ_r R_r F_n, 16 bytes",
        lammps: Some("sds"),
    },
];

/// The cohesion laws, "none" (the default) first.
pub const COHESION: [SubModel; 2] = [
    SubModel {
        slot: Slot::Cohesion,
        name: "none",
        summary: "no attraction: contacts only push",
        lammps: None,
    },
    SubModel {
        slot: Slot::Cohesion,
        name: "dmt",
        summary: "DMT: F_n = F_Hertz − 2π w R* for α > 0, limits on F_n + 2 F_c, no history",
        lammps: Some("dmt"),
    },
];

/// Every registered sub-model, slot by slot.
pub fn all() -> impl Iterator<Item = &'static SubModel> {
    NORMAL
        .iter()
        .chain(DAMPING.iter())
        .chain(TANGENTIAL.iter())
        .chain(ROLLING.iter())
        .chain(COHESION.iter())
}

/// The sub-models of `slot`.
pub fn registered(slot: Slot) -> impl Iterator<Item = &'static SubModel> {
    all().filter(move |s| s.slot == slot)
}

/// The sub-model `name` of `slot`.
pub fn find(slot: Slot, name: &str) -> Result<&'static SubModel, UnknownSubModel> {
    registered(slot)
        .find(|s| s.name == name)
        .ok_or_else(|| UnknownSubModel {
            slot,
            name: name.to_string(),
        })
}

/// The damping `name` for coefficient of restitution `e` ∈ (0, 1]; e ≥ 1 is no damping.
pub fn damping(name: &str, e: f64) -> Result<NormalDamping, UnknownSubModel> {
    find(Slot::Damping, name)?;
    Ok(if name == "tsuji-lammps2022" && e < 1.0 {
        NormalDamping::TsujiReducedMass {
            alpha: tsuji_alpha(e),
        }
    } else {
        NormalDamping::from_restitution(e)
    })
}

/// The rolling law `name` with dashpot ratio `damping_ratio` (η_r); `None` for "none".
pub fn rolling(name: &str, damping_ratio: f64) -> Result<Option<Rolling>, UnknownSubModel> {
    find(Slot::Rolling, name)?;
    Ok((name == "epsd").then_some(Rolling::Epsd { damping_ratio }))
}

/// The cohesion law `name` with work of adhesion `work` (w, J/m²); `None` for "none".
pub fn cohesion(name: &str, work: f64) -> Result<Option<Cohesion>, UnknownSubModel> {
    find(Slot::Cohesion, name)?;
    Ok((name == "dmt").then_some(Cohesion::Dmt { work }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::damping::clamped_restitution_alpha;

    /// Records which law a visit received.
    struct Name;
    impl WithTangential for Name {
        type Output = (&'static str, String);
        fn with<L: TangentialLaw>(self, law: L) -> Self::Output {
            (L::NAME, format!("{law:?}"))
        }
    }

    const P: TangentialParams = TangentialParams {
        linear_stiffness: None,
        linear_reference_overlap: 1e-6,
    };

    #[test]
    fn each_tangential_name_builds_its_own_law() {
        for s in TANGENTIAL {
            assert_eq!(with_tangential(s.name, &P, Name).unwrap().0, s.name);
        }
        let e = with_tangential("coulomb", &P, Name).unwrap_err();
        assert_eq!(
            e.to_string(),
            "no tangential sub-model is named \"coulomb\": expected one of [\"mindlin-deresiewicz\", \
             \"mindlin-no-slip\", \"linear-coulomb\", \"mindlin-deresiewicz-exact\"]"
        );
    }

    #[test]
    fn the_linear_law_reads_its_stiffness_keys() {
        let hertz = with_tangential("linear-coulomb", &P, Name).unwrap().1;
        assert!(hertz.contains("HertzAtOverlap(1e-6)"), "{hertz}");
        let fixed = TangentialParams {
            linear_stiffness: Some(2.5e5),
            ..P
        };
        let fixed = with_tangential("linear-coulomb", &fixed, Name).unwrap().1;
        assert!(fixed.contains("Fixed(250000.0)"), "{fixed}");
    }

    #[test]
    fn names_are_unique_in_each_slot_and_damping_is_built_by_name() {
        for s in all() {
            assert_eq!(registered(s.slot).filter(|t| t.name == s.name).count(), 1);
        }
        assert_eq!(names(&TANGENTIAL)[0], "mindlin-deresiewicz");
        assert_eq!(damping("tsuji", 1.0).unwrap(), NormalDamping::None);
        assert_eq!(
            damping("tsuji", 0.5).unwrap(),
            NormalDamping::Tsuji {
                alpha: clamped_restitution_alpha(0.5)
            }
        );
        assert_eq!(
            damping("tsuji-lammps2022", 0.5).unwrap(),
            NormalDamping::TsujiReducedMass {
                alpha: tsuji_alpha(0.5)
            }
        );
        assert!(damping("hertzian", 0.5).is_err());
        assert_eq!(rolling("none", 0.3).unwrap(), None);
        assert_eq!(
            rolling("epsd", 0.3).unwrap(),
            Some(Rolling::Epsd { damping_ratio: 0.3 })
        );
        assert!(rolling("sds", 0.3).is_err());
        assert_eq!(cohesion("none", 0.1).unwrap(), None);
        assert_eq!(
            cohesion("dmt", 0.1).unwrap(),
            Some(Cohesion::Dmt { work: 0.1 })
        );
        assert!(cohesion("jkr ", 0.1).is_err());
    }
}
