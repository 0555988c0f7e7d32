//! Numbers as text: the one form in which every writer of forcechain puts an f64 in a file
//! (grains.csv, contacts.csv, the trace CSVs, grains.vtp, contacts.vtp, the LAMMPS export,
//! the analysis' CSVs, summary.csv).
//!
//! Rust gives two shortest round-trip forms of an f64: `{}` (the fewest significant digits
//! that parse back to the same f64, never an exponent: `0.00000000000000000001`) and `{:e}`
//! (the same digits with an exponent: `1e-20`). [`Shortest`] writes whichever of the two is
//! shorter, the plain one on a tie (`0.00125` rather than `1.25e-3`, `12000` rather than
//! `1.2e4`, but `1e-20`, `1.5e-7`, `1e3`). Both strings hold the same digits, so the value
//! read back by any correctly rounded parser (Rust's `str::parse`, Python's `float`, C's
//! `strtod`, LAMMPS) is bit for bit the one written. NaN and ±∞ are written `NaN`, `inf`,
//! `-inf` (Rust's spelling, which both `str::parse` and Python read).

use std::fmt;

/// An f64 displayed in its shortest round-trip form, with an exponent when that is shorter.
///
/// `format!("{}", Shortest(1e-20)) == "1e-20"`, `Shortest(0.5)` is `0.5`, `Shortest(-0.0)` is
/// `-0`. Width, precision and other flags of the format string are ignored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shortest(pub f64);

impl fmt::Display for Shortest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use fmt::Write as _;
        let mut exp = Buf::new();
        let mut plain = Buf::new();
        // Writing into a buffer of `Buf::CAP` bytes cannot fail: the longest `{}` of an f64
        // (a negative subnormal) is 327 bytes, the longest `{:e}` 24.
        if write!(exp, "{:e}", self.0).is_err() {
            return write!(f, "{:e}", self.0);
        }
        if write!(plain, "{}", self.0).is_err() {
            return f.write_str(exp.as_str());
        }
        if plain.len <= exp.len {
            f.write_str(plain.as_str())
        } else {
            f.write_str(exp.as_str())
        }
    }
}

/// [`Shortest`] as a `String`.
pub fn shortest(v: f64) -> String {
    Shortest(v).to_string()
}

/// A fixed buffer on the stack for one formatted number (no allocation per number).
struct Buf {
    bytes: [u8; Buf::CAP],
    len: usize,
}

impl Buf {
    const CAP: usize = 384;

    fn new() -> Self {
        Buf {
            bytes: [0; Buf::CAP],
            len: 0,
        }
    }

    fn as_str(&self) -> &str {
        // Only whole `&str`s are copied in, so the bytes are UTF-8.
        std::str::from_utf8(&self.bytes[..self.len]).unwrap_or("NaN")
    }
}

impl fmt::Write for Buf {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.len + s.len();
        if end > Buf::CAP {
            return Err(fmt::Error);
        }
        self.bytes[self.len..end].copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shorter_form_wins_and_the_plain_one_on_a_tie() {
        for (v, s) in [
            (1e-20, "1e-20"),
            (1.5e-7, "1.5e-7"),
            (0.00015, "1.5e-4"),
            (0.001, "1e-3"),
            (0.00125, "0.00125"),
            (0.5, "0.5"),
            (1.0, "1"),
            (100.0, "100"),
            (1000.0, "1e3"),
            (12000.0, "12000"),
            (123456.0, "123456"),
            (1e21, "1e21"),
            (-2.5e-3, "-0.0025"),
            (-2.5e-4, "-2.5e-4"),
            (0.0, "0"),
            (-0.0, "-0"),
            (5e-324, "5e-324"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "NaN"),
        ] {
            assert_eq!(shortest(v), s, "{v:e}");
        }
    }
}
