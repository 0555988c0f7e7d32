//! CSV frames. Numbers are written by [`Shortest`] (the shortest round-trip form, with an
//! exponent when that is shorter), so a value read back is bit-identical to the one written;
//! the columns are those the analysis reads ([`forcechain_analysis::io::GRAIN_COLUMNS`],
//! [`forcechain_analysis::io::CONTACT_COLUMNS`]).
//!
//! * grains.csv: `id,x,y,vx,vy,omega,radius,mass` (SI)
//! * contacts.csv: `i,j,fn,ft,nx,ny,cx,cy,overlap,sliding`; n from i to j,
//!   t = (−n_y, n_x), force on j from i = fn·n + ft·t, j = −1 for the floor; with a
//!   rolling law a last column `mr`, the rolling moment on j from i (N m).

use forcechain_analysis::number::Shortest;
use forcechain_core::snapshot::{ContactRow, GrainRow};
use std::io::Write;

/// Header of grains.csv.
pub const GRAINS_HEADER: &str = "id,x,y,vx,vy,omega,radius,mass";
/// Header of contacts.csv.
pub const CONTACTS_HEADER: &str = "i,j,fn,ft,nx,ny,cx,cy,overlap,sliding";

/// Writes grains.csv rows.
pub fn write_grains(w: &mut impl Write, rows: &[GrainRow]) -> std::io::Result<()> {
    writeln!(w, "{GRAINS_HEADER}")?;
    for g in rows {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{}",
            g.id,
            Shortest(g.x),
            Shortest(g.y),
            Shortest(g.vx),
            Shortest(g.vy),
            Shortest(g.omega),
            Shortest(g.radius),
            Shortest(g.mass)
        )?;
    }
    Ok(())
}

/// Writes contacts.csv rows; with `rolling`, the `mr` column after the others.
pub fn write_contacts(
    w: &mut impl Write,
    rows: &[ContactRow],
    rolling: bool,
) -> std::io::Result<()> {
    let mr = if rolling { ",mr" } else { "" };
    writeln!(w, "{CONTACTS_HEADER}{mr}")?;
    for c in rows {
        write!(
            w,
            "{},{},{},{},{},{},{},{},{},{}",
            c.i,
            c.j,
            Shortest(c.fn_),
            Shortest(c.ft),
            Shortest(c.nx),
            Shortest(c.ny),
            Shortest(c.cx),
            Shortest(c.cy),
            Shortest(c.overlap),
            c.sliding as u8
        )?;
        if rolling {
            write!(w, ",{}", Shortest(c.mr))?;
        }
        writeln!(w)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use forcechain_analysis::io::{CONTACT_COLUMNS, GRAIN_COLUMNS};

    #[test]
    fn headers_are_the_columns_the_analysis_reads() {
        assert_eq!(GRAINS_HEADER, GRAIN_COLUMNS.required.join(","));
        assert_eq!(CONTACTS_HEADER, CONTACT_COLUMNS.required.join(","));
    }
}
