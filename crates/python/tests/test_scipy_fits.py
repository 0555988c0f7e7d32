"""The analysis' hand-written fits against an independent oracle, scipy, on the same data:
the Gamma maximum-likelihood fit against scipy.stats.gamma.fit(f, floc=0), the least-squares
fit of P(f) = k f^α e^{−βf} against scipy.optimize.curve_fit. Each comparison is also applied
to a deliberately perturbed fit, which it must reject (so the tolerances can fail)."""

import numpy as np
import pytest
from scipy import optimize, stats

import forcechain

# Tolerances (relative). scipy's Gamma MLE with a fixed location solves
# ln a − ψ(a) = ln x̄ − ⟨ln x⟩ by a bracketing root finder to ~1e-12; ours by Newton to 1e-14:
MLE_RTOL = 1e-9
# Two Levenberg–Marquardt implementations stop on different criteria (ours: relative RSS
# change; MINPACK: ftol = xtol = 1.5e-8). Near the minimum RSS is quadratic in the parameters,
# so an RSS agreeing to ~1e-10 leaves the parameters free at ~1e-5 (measured: 1.5e-5 on α):
LS_RTOL = 1e-4
LS_RSS_RTOL = 1e-9
# Standard errors: both √(s² (JᵀJ)⁻¹), s² = RSS/(n − p), with different numerical Jacobians:
LS_STDERR_RTOL = 1e-3
PERTURBATION = 1e-3  # relative, added to α by the negative controls


def f_values(run):
    """f = |F|/⟨|F|⟩ over the grain–grain contacts, computed here from contacts.csv."""
    c = run.contacts
    mag = np.hypot(c["fn"], c["ft"])
    gg = c["j"] >= 0
    return mag[gg] / mag[gg].mean()


def power_exp(f, k, alpha, beta):
    return k * f**alpha * np.exp(-beta * f)


def check_mle(fit, f):
    """Asserts that `fit` (α, β, k, log-likelihood) is scipy's Gamma MLE of the samples f."""
    a, loc, scale = stats.gamma.fit(f[f > 0], floc=0)
    assert loc == 0
    np.testing.assert_allclose(fit["alpha"], a - 1, rtol=MLE_RTOL)
    np.testing.assert_allclose(fit["beta"], 1 / scale, rtol=MLE_RTOL)
    np.testing.assert_allclose(fit["k"], stats.gamma.pdf(1.0, a, scale=scale) / np.exp(-1 / scale), rtol=MLE_RTOL)
    ll = stats.gamma.logpdf(f[f > 0], fit["alpha"] + 1, scale=1 / fit["beta"]).sum()
    np.testing.assert_allclose(fit["extra"]["log_likelihood"], ll, rtol=1e-12)


def check_ls(fit, x, y):
    """Asserts that `fit` is scipy's least-squares fit of power_exp to the histogram (x, y)."""
    p0 = (1.0, 0.5, 1.5)  # a generic start, not ours (which starts from the MLE)
    popt, pcov = optimize.curve_fit(power_exp, x, y, p0=p0, maxfev=20000)
    ours = np.array([fit["k"], fit["alpha"], fit["beta"]])
    np.testing.assert_allclose(ours, popt, rtol=LS_RTOL)
    rss_scipy = ((y - power_exp(x, *popt)) ** 2).sum()
    rss_ours = ((y - power_exp(x, *ours)) ** 2).sum()
    np.testing.assert_allclose(rss_ours, rss_scipy, rtol=LS_RSS_RTOL)
    np.testing.assert_allclose(fit["rss"], rss_ours, rtol=1e-12)
    se = np.sqrt(np.diag(pcov))
    np.testing.assert_allclose([fit["stderr"][k] for k in ("k", "alpha", "beta")], se, rtol=LS_STDERR_RTOL)


def perturbed(fit):
    bad = dict(fit)
    bad["alpha"] = fit["alpha"] * (1 + PERTURBATION)
    return bad


@pytest.fixture(scope="module")
def analysed(pile):
    _, run = pile
    return run, forcechain.analyze(run)


def test_the_histogram_is_that_of_the_f_values(analysed):
    run, a = analysed
    f = f_values(run)
    np.testing.assert_allclose(a["contacts_f"]["f"][a["contacts_f"]["grain_grain"]], f, rtol=1e-13)  # summation order
    h = a["pf"]["histogram"]
    edges = np.append(h["f_lo"], h["f_hi"][-1])
    counts, _ = np.histogram(f, bins=edges)
    assert counts.tolist() == h["count"].tolist()
    np.testing.assert_allclose(h["p"], counts / (len(f) * a["pf"]["bin_width"]), rtol=1e-15)


def test_gamma_mle_agrees_with_scipy(analysed):
    run, a = analysed
    check_mle(a["pf"]["fit_mle"], f_values(run))


def test_gamma_mle_check_rejects_a_perturbed_fit(analysed):
    run, a = analysed
    with pytest.raises(AssertionError):
        check_mle(perturbed(a["pf"]["fit_mle"]), f_values(run))


def test_least_squares_fit_agrees_with_curve_fit(analysed):
    _, a = analysed
    h = a["pf"]["histogram"]
    check_ls(a["pf"]["fit_least_squares"], h["f_center"], h["p"])


def test_least_squares_check_rejects_a_perturbed_fit(analysed):
    _, a = analysed
    h = a["pf"]["histogram"]
    with pytest.raises(AssertionError):
        check_ls(perturbed(a["pf"]["fit_least_squares"]), h["f_center"], h["p"])
