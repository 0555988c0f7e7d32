//! Writing OUT/analysis.json, the CSV of every binned curve and the figures.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::forces::{mueth, power_exp, radjai, FitReport, PfAnalysis};
use crate::number::{shortest, Shortest};
use crate::{figures, Analysis, AnalysisError, Frame, Written};

fn opt(x: Option<f64>) -> String {
    x.filter(|v| v.is_finite()).map_or(String::new(), shortest)
}

fn curve(fit: &Option<FitReport>, f: f64, which: u8) -> Option<f64> {
    let fit = fit.as_ref()?;
    Some(match which {
        0 => power_exp(f, fit.get("k"), fit.get("alpha"), fit.get("beta")),
        1 => radjai(f, fit.get("k"), fit.get("alpha"), fit.get("beta")),
        _ => mueth(f, fit.get("a"), fit.get("b"), fit.get("beta")),
    })
}

/// Writes into `out_dir` (created if needed):
/// - analysis.json: the serialised [`Analysis`];
/// - pf.csv (P(f) and the fitted curves per bin), pf_layer.csv (the same for the
///   depth-normalised f), pf_weighted.csv (the force-weighted density and its fits), chain_length.csv, angle.csv, coordination.csv,
///   chain_lengths.csv, chains.csv, stress_grid.csv, stress_cg.csv, contacts_f.csv;
/// - the figures of `analysis.figures` as PNG and SVG (unless options.figures is false).
pub fn write_outputs(
    analysis: &Analysis,
    frame: &Frame,
    out_dir: &Path,
) -> Result<Written, AnalysisError> {
    std::fs::create_dir_all(out_dir).map_err(|source| AnalysisError::Write {
        file: out_dir.to_path_buf(),
        source,
    })?;
    let mut files = Vec::new();
    let mut put = |name: &str, text: String| -> Result<(), AnalysisError> {
        let p: PathBuf = out_dir.join(name);
        std::fs::write(&p, text).map_err(|source| AnalysisError::Write {
            file: p.clone(),
            source,
        })?;
        files.push(p);
        Ok(())
    };
    let json = serde_json::to_string_pretty(analysis).map_err(|e| AnalysisError::Json {
        file: out_dir.join("analysis.json"),
        message: e.to_string(),
    })?;
    put("analysis.json", json)?;

    put("pf.csv", pf_csv(&analysis.pf))?;
    put("pf_layer.csv", pf_csv(&analysis.pf_layer.pf))?;
    put("pf_weighted.csv", pf_weighted_csv(analysis))?;
    put("chain_length.csv", chain_length_csv(analysis))?;
    put("angle.csv", angle_csv(analysis))?;
    put("coordination.csv", coordination_csv(analysis))?;
    put("chain_lengths.csv", chain_lengths_csv(analysis))?;
    put("chains.csv", chains_csv(analysis))?;
    put("stress_grid.csv", stress_grid_csv(analysis))?;
    put("stress_cg.csv", stress_cg_csv(analysis))?;
    put("contacts_f.csv", contacts_f_csv(analysis, frame))?;

    if analysis.options.figures {
        files.extend(figures::render_all(analysis, frame, out_dir)?);
    }
    Ok(Written { files })
}

/// pf.csv and pf_layer.csv: the P(f) histogram and each fitted curve at the bin centres.
fn pf_csv(pf: &PfAnalysis) -> String {
    let mut s = String::from("f_lo,f_hi,f_center,count,p,p_least_squares,p_mle,p_radjai,p_mueth\n");
    for b in &pf.histogram {
        let f = b.f_center;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{}",
            Shortest(b.f_lo),
            Shortest(b.f_hi),
            Shortest(f),
            b.count,
            Shortest(b.p),
            opt(curve(&pf.fit_least_squares, f, 0)),
            opt(curve(&pf.fit_mle, f, 0)),
            opt(curve(&pf.fit_radjai, f, 1)),
            opt(curve(&pf.fit_mueth, f, 2))
        );
    }
    s
}

/// pf_weighted.csv: the force-weighted density and its fits.
fn pf_weighted_csv(analysis: &Analysis) -> String {
    let pw = &analysis.pf_weighted;
    let mut s = String::from("f_lo,f_hi,f_center,count,sum_f,p,p_least_squares,p_mle\n");
    for b in &pw.histogram {
        let f = b.f_center;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{}",
            Shortest(b.f_lo),
            Shortest(b.f_hi),
            Shortest(f),
            b.count,
            Shortest(b.sum_f),
            Shortest(b.p),
            opt(curve(&pw.fit_least_squares, f, 0)),
            opt(curve(&pw.fit_mle, f, 0))
        );
    }
    s
}

/// chain_length.csv: the chain length per f-bin and its exponential fit.
fn chain_length_csv(analysis: &Analysis) -> String {
    let cl = &analysis.chain_length;
    let mut s = String::from("f_lo,f_hi,f_center,count,sum_length_m,fit_m\n");
    for b in &cl.bins {
        let fit = cl
            .fit
            .as_ref()
            .map(|fit| fit.get("A") * (-fit.get("lambda") * b.f_center).exp());
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            Shortest(b.f_lo),
            Shortest(b.f_hi),
            Shortest(b.f_center),
            b.count,
            Shortest(b.sum_length_m),
            opt(fit)
        );
    }
    s
}

/// angle.csv: θ(f) of the branch and force vectors and their fixed-intercept lines.
fn angle_csv(analysis: &Analysis) -> String {
    let (br, fo) = (&analysis.angle.branch, &analysis.angle.force);
    let mut s = String::from(
    "f_lo,f_hi,f_center,count,theta_branch_rad,theta_branch_fit_rad,theta_force_rad,theta_force_fit_rad\n",
);
    for (b, f) in br.bins.iter().zip(&fo.bins) {
        let fit = |k: Option<f64>| k.map(|k| std::f64::consts::FRAC_PI_4 + k * b.f_center);
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{}",
            Shortest(b.f_lo),
            Shortest(b.f_hi),
            Shortest(b.f_center),
            b.count,
            opt(b.mean_theta_rad),
            opt(fit(br.fit_k)),
            opt(f.mean_theta_rad),
            opt(fit(fo.fit_k))
        );
    }
    s
}

/// coordination.csv: the coordination histogram, with and without rattlers.
fn coordination_csv(analysis: &Analysis) -> String {
    let c = &analysis.coordination;
    let mut s = String::from("z,count,fraction,count_without_rattlers,fraction_without_rattlers\n");
    for z in 0..c.histogram.len().max(c.histogram_without_rattlers.len()) {
        let a = c
            .histogram
            .get(z)
            .map_or((0, 0.0), |b| (b.count, b.fraction));
        let b = c
            .histogram_without_rattlers
            .get(z)
            .map_or((0, 0.0), |b| (b.count, b.fraction));
        let _ = writeln!(
            s,
            "{},{},{},{},{}",
            z,
            a.0,
            Shortest(a.1),
            b.0,
            Shortest(b.1)
        );
    }
    s
}

/// chain_lengths.csv: the histogram of chain lengths (grains per chain).
fn chain_lengths_csv(analysis: &Analysis) -> String {
    let ch = &analysis.chains;
    let mut s = String::from("length,count\n");
    for b in &ch.length_histogram {
        let _ = writeln!(s, "{},{}", b.length, b.count);
    }
    s
}

/// chains.csv: every chain with its grains.
fn chains_csv(analysis: &Analysis) -> String {
    let ch = &analysis.chains;
    let mut s = String::from("chain,length,angle_to_gravity_deg,grains\n");
    for (k, chain) in ch.chains.iter().enumerate() {
        let ids: Vec<String> = chain.grains.iter().map(|g| g.to_string()).collect();
        let _ = writeln!(
            s,
            "{},{},{},{}",
            k,
            chain.grains.len(),
            Shortest(chain.angle_to_gravity_deg),
            ids.join(" ")
        );
    }
    s
}

/// stress_grid.csv: the cell-averaged stress tensor (N/m) of each grid cell.
fn stress_grid_csv(analysis: &Analysis) -> String {
    let mut s = String::from(
        "ix,iy,x_m,y_m,n_contacts,solid_fraction,sxx,sxy,syx,syy,pressure,deviatoric,interior\n",
    );
    for cell in &analysis.stress.grid.cells {
        let t = &cell.sigma;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            cell.ix,
            cell.iy,
            Shortest(cell.x_m),
            Shortest(cell.y_m),
            cell.n_contacts,
            Shortest(cell.solid_fraction),
            Shortest(t.xx),
            Shortest(t.xy),
            Shortest(t.yx),
            Shortest(t.yy),
            Shortest(cell.pressure),
            Shortest(cell.deviatoric),
            cell.interior as u8
        );
    }
    s
}

/// stress_cg.csv: the coarse-grained stress tensor (N/m) at each grid node.
fn stress_cg_csv(analysis: &Analysis) -> String {
    let cg = &analysis.cg;
    let mut s = String::from("ix,iy,x_m,y_m,sxx,sxy,syx,syy,pressure,deviatoric\n");
    for (k, t) in cg.values.iter().enumerate() {
        let (ix, iy) = (k % cg.spec.nx, k / cg.spec.nx);
        let [x, y] = cg.spec.center(ix, iy);
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{}",
            ix,
            iy,
            Shortest(x),
            Shortest(y),
            Shortest(t.xx),
            Shortest(t.xy),
            Shortest(t.yx),
            Shortest(t.yy),
            Shortest(t.pressure()),
            Shortest(t.deviatoric())
        );
    }
    s
}

/// contacts_f.csv: every contact of the frame with its force, f, branch length and angles.
fn contacts_f_csv(analysis: &Analysis, frame: &Frame) -> String {
    let fc = &analysis.forces;
    let mut s =
        String::from("contact,i,j,magnitude_N,f,length_m,theta_branch_rad,theta_force_rad\n");
    for (k, c) in frame.contacts.iter().enumerate() {
        let r = frame.branch(c);
        let j = c.j.map_or(-1, |j| j as i64);
        let len = r.map(|r| r[0].hypot(r[1]));
        let tb = r.map(crate::forces::angle_to_gravity);
        let tf = crate::forces::angle_to_gravity(c.force());
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{}",
            k,
            c.i,
            j,
            Shortest(fc.magnitude_n.get(k).copied().unwrap_or(f64::NAN)),
            Shortest(fc.f.get(k).copied().unwrap_or(f64::NAN)),
            opt(len),
            opt(tb),
            Shortest(tf)
        );
    }
    s
}
