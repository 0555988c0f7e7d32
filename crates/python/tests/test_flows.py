"""A clogged silo's arch through Python: `forcechain.analyze` of a run whose floor is two
segments with an outlet returns analysis.json's `arches`, the same as `forcechain analyze`,
and its grains are consecutive contacts from one edge's segment to the other's."""

import json

import forcechain
from conftest import cli

SILO = """
[grains]
count = 400
seed = 1

[domain]
width = 0.05
floor = "none"
sides = "walls"

[[wall]]
from = [0.0, 0.0]
to = [0.021875, 0.0]

[[wall]]
from = [0.028125, 0.0]
to = [0.05, 0.0]

[outflow]
below = -0.0075
clog_time = 0.05

[time]
stop = "clog"
max_time = 1.0
"""


def test_a_clogged_silos_arch_is_returned(tmp_path):
    cfg = tmp_path / "silo.toml"
    cfg.write_text(SILO)
    run = tmp_path / "run"
    cli("run", cfg, "-o", run, "--quiet")
    assert json.loads((run / "run.json").read_text())["stop_reason"] == "clog"
    a = forcechain.analyze(run)
    arches = a["arches"]
    assert abs(arches["outlet"]["width_d"] - 2.5) < 1e-6
    arch = arches["arches"][0]
    grains = list(arch["grains"])
    assert len(grains) >= 3
    cli("analyze", run, "-o", tmp_path / "an", "--quiet", "--no-figures")
    want = json.loads((tmp_path / "an" / "analysis.json").read_text())["arches"]
    assert list(want["arches"][0]["grains"]) == grains
    # consecutive grains in contact; the ends on the two edges' segments
    c = forcechain.load(run).contacts
    pairs = {(int(i), int(j)) for i, j in zip(c["i"], c["j"])}
    for p, q in zip(grains, grains[1:]):
        assert (p, q) in pairs or (q, p) in pairs
    left, right = arches["outlet"]["left_wall"], arches["outlet"]["right_wall"]
    assert (grains[0], -2 - left) in pairs and (grains[-1], -2 - right) in pairs
