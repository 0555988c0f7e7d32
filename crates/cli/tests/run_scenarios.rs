//! Two-grain and grain–wall scenarios driven from `[[grain]]` configs through
//! the whole engine reproduce the contact-law tests (issue 3, test 3).

use crate::common;

use common::{read_csv, run_ok, write_config};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Hertz head-on impact of two glass spheres at ±10 m/s: docs/model.md §7, 0.5 %.
#[test]
fn glass_head_on_impact_through_the_engine() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "impact.toml",
        r#"
[material]
density = 2800.0
youngs_modulus = 48e9
poisson_ratio = 0.2
friction = 0.0
restitution = 1.0

[domain]
periodic = false
floor = "none"
gravity = 0.0

[time]
step_fraction = 0.002
max_time = 60e-6
stop = "max_time"

[output]
trace = true

[[grain]]
x = 0.10
y = 0.10
vx = 10.0
radius = 0.01

[[grain]]
x = 0.12
y = 0.10
vx = -10.0
radius = 0.01
"#,
    );
    let out = dir.path().join("out");
    run_ok(&cfg, &out, &[]);
    let (h, rows) = read_csv(&out.join("trace_contacts.csv"));
    assert_eq!(h, ["t", "i", "j", "overlap", "fn", "ft"]);
    let alpha_max = rows.iter().map(|r| r[3]).fold(0.0, f64::max);
    let f_max = rows.iter().map(|r| r[4]).fold(0.0, f64::max);
    let run = common::run_json(&out);
    let dt = run["dt_s"].as_f64().unwrap();
    // contact from t = 0 (touching) to the last traced step in contact, ± one step
    let t_c = rows.last().unwrap()[0] + 0.5 * dt;
    assert!(rel(alpha_max, 274.11e-6) < 0.005, "alpha_max {alpha_max:e}");
    assert!(rel(f_max, 10.697e3) < 0.005, "F_max {f_max}");
    assert!(rel(t_c, 40.34e-6) < 0.005, "t_c {t_c:e}");
    // elastic: velocities reversed at the end
    let (_, g) = read_csv(&out.join("grains.csv"));
    assert!(
        rel(g[0][3], -10.0) < 1e-3 && rel(g[1][3], 10.0) < 1e-3,
        "{:?}",
        g
    );
}

/// The paper's sand, no gravity, a 1 ms run; `floor` is the `[domain] floor`
/// value, `extra` goes into `[material]` and may open further tables.
fn sand_config(floor: &str, e: f64, extra: &str, grains: &str) -> String {
    format!(
        r#"
[domain]
periodic = false
gravity = 0.0
floor = "{floor}"

[time]
step_fraction = 0.01
max_time = 1e-3
stop = "max_time"

[material]
friction = 0.5
restitution = {e}
{extra}

{grains}
"#
    )
}

/// Restitution measured through the engine, grain–grain and grain–rigid-floor, within 3 %.
#[test]
fn restitution_through_the_engine() {
    for e in [0.3, 0.5, 0.7, 0.9] {
        let dir = tempfile::tempdir().unwrap();
        // grain–grain head-on at 1 m/s
        let grains =
            "[[grain]]\nx = 0.01\ny = 0.01\nvx = 0.5\n[[grain]]\nx = 0.0125\ny = 0.01\nvx = -0.5\n";
        let cfg = write_config(dir.path(), "pair.toml", &sand_config("none", e, "", grains));
        let out = dir.path().join("pair");
        run_ok(&cfg, &out, &[]);
        let (_, g) = read_csv(&out.join("grains.csv"));
        let measured = (g[1][3] - g[0][3]) / 1.0;
        assert!(
            rel(measured, e) < 0.03,
            "grain–grain: requested {e}, measured {measured}"
        );

        // grain onto a rigid flat floor at 1 m/s
        let grains = "[[grain]]\nx = 0.01\ny = 0.00125\nvy = -1.0\n";
        let cfg = write_config(
            dir.path(),
            "wall.toml",
            &sand_config("flat", e, "[floor]\nrigid = true", grains),
        );
        let out = dir.path().join("wall");
        run_ok(&cfg, &out, &[]);
        let (_, g) = read_csv(&out.join("grains.csv"));
        assert!(
            rel(g[0][4], e) < 0.03,
            "grain–wall: requested {e}, measured {}",
            g[0][4]
        );
    }
}

/// Oblique impact on a rigid wall in the gross-sliding regime (docs/model.md §7):
/// ω' = −(5/2)μ(1+e)v_n/R and v_t'/v_t = 1 − μ(1+e)/tan θ_i, within 2 %.
#[test]
fn oblique_impact_on_rigid_wall_gross_sliding() {
    let (mu, e, vn, vt, r) = (0.1, 0.5, 1.0, 2.0, 1.25e-3);
    assert!(
        vt / vn > 3.5 * mu * (1.0 + e),
        "must be in the gross-sliding regime"
    );
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "oblique.toml",
        &format!(
            r#"
[material]
friction = {mu}
restitution = {e}

[floor]
rigid = true

[domain]
periodic = false
gravity = 0.0

[time]
step_fraction = 0.01
max_time = 3e-4
stop = "max_time"

[[grain]]
x = 0.01
y = {r}
vx = {vt}
vy = {}
"#,
            -vn
        ),
    );
    let out = dir.path().join("out");
    run_ok(&cfg, &out, &[]);
    let (_, g) = read_csv(&out.join("grains.csv"));
    let (vx, vy, w) = (g[0][3], g[0][4], g[0][5]);
    assert!(rel(vy, e * vn) < 0.03, "rebound {vy}");
    let w_exp = -2.5 * mu * (1.0 + e) * vn / r;
    assert!(rel(w, w_exp) < 0.02, "ω' {w} vs {w_exp}");
    let vt_exp = vt * (1.0 - mu * (1.0 + e) / (vt / vn));
    assert!(rel(vx, vt_exp) < 0.02, "v_t' {vx} vs {vt_exp}");
}
