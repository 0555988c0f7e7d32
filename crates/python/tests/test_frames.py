"""The frames store from Python: load_frames reads every frame with numpy alone, the last
frame is the run's final state bit for bit, and a store torn by a kill (a partial index
line, a temporary frame file) is read up to its last whole frame."""

import shutil

import numpy as np

import forcechain
from conftest import tiny_config


def frames_run(tmp_path):
    """A 60-grain pile settling for 50 ms, a frame every 5 ms."""
    cfg = tiny_config(count=60)
    cfg["time"]["stop"] = "max_time"
    cfg["time"]["max_time"] = 0.05
    cfg["output"] = {"frames_every": 0.005}
    cfg.pop("settle", None)
    return forcechain.run(cfg, tmp_path / "run", threads=1)


def test_frames_read_back_and_survive_a_torn_store(tmp_path):
    run = frames_run(tmp_path)
    frames = forcechain.load_frames(run.dir)
    n = len(frames)
    assert n == 11, frames  # t = 0, every 5 ms (the tenth at the end of the run)
    assert frames.index["step"][0] == 0 and frames.index["t"][0] == 0.0
    assert np.all(np.diff(frames.index["step"]) > 0)
    last = frames[-1]
    assert last["step"] == run.record["steps"]
    for k in ["x", "y", "vx", "vy", "omega", "radius"]:
        assert np.array_equal(last[k].view(np.int64), run.grains[k].view(np.int64)), k
    assert np.array_equal(last["i"], run.contacts["i"]) and np.array_equal(last["j"], run.contacts["j"])
    assert np.array_equal(last["fn"], run.contacts["fn"])
    assert [len(f["x"]) for f in frames] == [60] * n
    # a kill while writing the next frame: a temporary file and a torn index line
    torn = tmp_path / "torn"
    shutil.copytree(run.dir, torn)
    (torn / "frames" / "step_000000999999.npz.tmp").write_bytes(b"PK\x03\x04 partial")
    with open(torn / "frames" / "index.csv", "a") as f:
        f.write("12,999999,0.07,60,")
    again = forcechain.load_frames(torn)
    assert len(again) == n and np.array_equal(again[-1]["x"], last["x"])


def test_evolve_returns_the_series_as_arrays(tmp_path):
    run = frames_run(tmp_path)
    e = forcechain.evolve(run, out=tmp_path / "ev")
    assert e["n_frames"] == 11
    iv = e["intervals"]
    assert isinstance(iv["made"], np.ndarray) and len(iv["made"]) == 10
    fr = e["frames"]
    assert int(iv["made"].sum() - iv["lost"].sum()) == int(fr["contacts"][-1] - fr["contacts"][0])
    assert (tmp_path / "ev" / "evolve.json").exists()
    assert (tmp_path / "ev" / "evolve_frames.png").exists()
    again = forcechain.evolve(run.dir)
    assert np.array_equal(again["intervals"]["lost"], iv["lost"])
    # without figures, and a bad drop share refused with the key named
    forcechain.evolve(run, out=tmp_path / "ev2", figures=False, min_drop=0.5)
    assert (tmp_path / "ev2" / "evolve.json").exists()
    assert not (tmp_path / "ev2" / "evolve_frames.png").exists()
    try:
        forcechain.evolve(run, min_drop=-1.0)
        raise AssertionError("a negative min_drop was accepted")
    except ValueError as e:
        assert "min_drop" in str(e)
