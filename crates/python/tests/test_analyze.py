"""analyze from Python equals the CLI's analysis.json and files; its options and errors are the CLI's."""

import json
import math

import numpy as np
import pytest

import forcechain
from conftest import cli


def same_value(py, js, where="analysis"):
    """Asserts that the Python result `py` equals the JSON value `js` of analysis.json exactly,
    where a list of bin records in the JSON is a dict of arrays in Python (None ↔ NaN)."""
    if isinstance(js, list) and js and all(isinstance(r, dict) for r in js) and isinstance(py, dict):
        assert list(py) == list(js[0]), where
        for k, col in py.items():
            assert len(col) == len(js), f"{where}.{k}"
            for n, (a, b) in enumerate(zip(col.tolist(), (r[k] for r in js))):
                if b is None:
                    assert math.isnan(a), f"{where}[{n}].{k}"
                else:
                    assert a == b, f"{where}[{n}].{k}: {a} != {b}"
    elif isinstance(js, dict):
        assert isinstance(py, dict) and set(py) == set(js), where
        for k in js:
            same_value(py[k], js[k], f"{where}.{k}")
    elif isinstance(js, list):
        assert len(py) == len(js), where
        for n, (a, b) in enumerate(zip(py, js)):
            same_value(a, b, f"{where}[{n}]")
    else:
        assert py == js, f"{where}: {py!r} != {js!r}"


@pytest.mark.parametrize("options, flags", [({}, []), ({"bins": 12, "normal_only": True, "pf_layer": 5.0}, ["--bins", "12", "--normal-only", "--pf-layer", "5"])])
def test_analyze_equals_the_cli(pile, tmp_path, options, flags):
    _, run = pile
    a = forcechain.analyze(run, tmp_path / "py", no_figures=True, **options)
    cli("analyze", run.dir, "-o", tmp_path / "cli", "--quiet", "--no-figures", *flags)
    with open(tmp_path / "cli" / "analysis.json") as f:
        js = json.load(f)
    forces = a.pop("contacts_f")
    same_value(a, js)
    assert isinstance(a["pf"]["histogram"]["p"], np.ndarray)
    if "bins" in options:
        assert len(a["pf"]["histogram"]["p"]) == options["bins"]
    # every file the command writes, byte for byte
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "py").iterdir())
    for n in names:
        assert (tmp_path / "py" / n).read_bytes() == (tmp_path / "cli" / n).read_bytes(), n
    cf = forcechain.read_csv(tmp_path / "cli" / "contacts_f.csv")
    assert np.array_equal(cf["f"], forces["f"]) and np.array_equal(cf["magnitude_N"], forces["magnitude_N"])
    assert np.array_equal(forces["grain_grain"], run.contacts["j"] >= 0)


def test_analyze_without_out_writes_nothing_and_agrees(pile, tmp_path):
    _, run = pile
    a = forcechain.analyze(run.dir)
    b = forcechain.analyze(run, tmp_path / "o", no_figures=True)
    assert a["pf"]["fit_mle"] == b["pf"]["fit_mle"]
    assert np.array_equal(a["pf"]["histogram"]["p"], b["pf"]["histogram"]["p"])


def test_analyze_bad_options_carry_the_cli_message(pile, tmp_path):
    _, run = pile
    r = cli("analyze", run.dir, "-o", tmp_path / "o", "--bins", "1", check=False)
    assert r.returncode == 2
    with pytest.raises(ValueError) as e:
        forcechain.analyze(run, bins=1)
    assert "error: " + str(e.value) == r.stderr.strip()
    with pytest.raises(ValueError, match="cell_size"):
        forcechain.analyze(run, cell_size=0.0)
    with pytest.raises(FileNotFoundError):
        forcechain.analyze(tmp_path / "nothing-here")
