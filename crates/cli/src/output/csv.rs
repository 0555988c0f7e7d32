//! CSV frames. Numbers are written in Rust's shortest round-trip form, so a
//! value read back is bit-identical to the one written.
//!
//! * grains.csv: `id,x,y,vx,vy,omega,radius,mass` (SI)
//! * contacts.csv: `i,j,fn,ft,nx,ny,cx,cy,overlap,sliding`; n from i to j,
//!   t = (−n_y, n_x), force on j from i = fn·n + ft·t, j = −1 for the floor.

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
            g.id, g.x, g.y, g.vx, g.vy, g.omega, g.radius, g.mass
        )?;
    }
    Ok(())
}

/// Writes contacts.csv rows.
pub fn write_contacts(w: &mut impl Write, rows: &[ContactRow]) -> std::io::Result<()> {
    writeln!(w, "{CONTACTS_HEADER}")?;
    for c in rows {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{}",
            c.i, c.j, c.fn_, c.ft, c.nx, c.ny, c.cx, c.cy, c.overlap, c.sliding as u8
        )?;
    }
    Ok(())
}
