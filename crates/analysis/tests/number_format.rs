//! The one number form of every writer ([`Shortest`]): for any f64 the text parses back to
//! the identical bits, and it is never longer than either of Rust's two shortest round-trip
//! forms (`{}` without an exponent, `{:e}` with one), being one of them.

use forcechain_analysis::number::{shortest, Shortest};
use proptest::prelude::*;

/// Checks one value; NaN must come back as a NaN (its payload is not kept, by design: the
/// writers' NaN means "none").
fn check(v: f64) -> Result<(), TestCaseError> {
    let s = shortest(v);
    let back: f64 = s
        .parse()
        .map_err(|e| TestCaseError::fail(format!("{s:?} does not parse: {e}")))?;
    if v.is_nan() {
        prop_assert!(back.is_nan(), "{s}");
        return Ok(());
    }
    prop_assert_eq!(back.to_bits(), v.to_bits(), "{:?} → {} → {:?}", v, s, back);
    let (plain, exp) = (format!("{v}"), format!("{v:e}"));
    prop_assert!(
        s.len() <= plain.len() && s.len() <= exp.len(),
        "{s} {plain} {exp}"
    );
    prop_assert!(s == plain || s == exp, "{s} is neither {plain} nor {exp}");
    // the Display impl and the String helper agree
    prop_assert_eq!(format!("{}", Shortest(v)), s);
    Ok(())
}

/// Finite and non-finite f64 of every kind: any bit pattern, subnormals, tiny and huge
/// magnitudes, integers, short decimals, both signs.
fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<u64>().prop_map(f64::from_bits),
        (0u64..(1 << 52), any::<bool>())
            .prop_map(|(m, neg)| f64::from_bits(m | (u64::from(neg) << 63))),
        (-330i32..-290, 1u32..10_000, any::<bool>()).prop_map(|(e, m, neg)| (if neg {
            -1.0
        } else {
            1.0
        }) * f64::from(m)
            * 10f64.powi(e)),
        (290i32..309, 1u32..1000).prop_map(|(e, m)| f64::from(m) * 10f64.powi(e)),
        any::<i64>().prop_map(|i| i as f64),
        (-100_000i64..100_000).prop_map(|i| i as f64),
        (-100_000i64..100_000, -30i32..30).prop_map(|(m, e)| m as f64 * 10f64.powi(e)),
        any::<f64>(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn shortest_round_trips_and_is_never_longer(v in any_f64()) {
        check(v)?;
    }
}

#[test]
fn edge_values_round_trip() {
    for v in [
        0.0,
        -0.0,
        f64::MIN_POSITIVE,
        -f64::MIN_POSITIVE,
        5e-324,
        -5e-324,
        f64::from_bits(0x000f_ffff_ffff_ffff), // largest subnormal
        f64::MAX,
        f64::MIN,
        f64::EPSILON,
        1e-20,
        1.5e-7,
        0.1 + 0.2,
        9007199254740993.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ] {
        check(v).unwrap();
    }
    // the brief's examples: the exponent form where it is shorter
    assert_eq!(shortest(1e-20), "1e-20");
    assert_eq!(shortest(1.5e-7), "1.5e-7");
    assert_eq!(shortest(0.00125), "0.00125");
}
