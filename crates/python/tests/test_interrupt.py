"""Ctrl-C (SIGINT) or an exception in the progress callback: the run finishes the step, writes
the checkpoint and raises; resume=True then ends with the bits of an uninterrupted run."""

import os
import signal
import threading

import pytest

import forcechain
from conftest import OUTPUTS, same_files, tiny_config


def test_keyboard_interrupt_from_the_callback_then_resume(pile, tmp_path):
    cfg, full = pile
    seen = []

    def progress(p):
        seen.append(p)
        if len(seen) == 3:
            raise KeyboardInterrupt

    out = tmp_path / "run"
    with pytest.raises(KeyboardInterrupt, match="checkpoint written"):
        forcechain.run(cfg, out, threads=1, progress=progress)
    assert (out / "checkpoint.bin").exists()
    assert not (out / "grains.csv").exists()  # stopped early, no outputs yet
    assert len(seen) == 3 and seen[-1]["step"] == 3 * cfg["time"]["check_every"]
    assert set(seen[0]) == {
        "step", "max_steps", "sim_time_s", "kinetic_per_grain_mgd", "kinetic_threshold",
        "unbalanced_force_ratio", "unbalanced_threshold", "steps_per_s",
    }
    resumed = forcechain.run(cfg, out, threads=2, resume=True)
    same_files(full.dir, out, OUTPUTS)
    assert resumed.record["steps"] == full.record["steps"]


def test_sigint_while_the_engine_runs_then_resume(tmp_path):
    """A real SIGINT from another thread while the engine holds no GIL and no callback is given."""
    cfg = tiny_config()
    cfg["time"]["stop"] = "max_time"
    del cfg["settle"]  # a run to max_time has no damped phase (it would end at static)
    cfg["time"]["max_time"] = 2.0  # ~280 000 steps: seconds, well past the SIGINT 0.3 s in
    # A process started in the background by a non-interactive shell (`.ci/run &`) inherits
    # SIGINT ignored, and Python then installs no handler: give it Python's own, as an
    # interactive session or Jupyter has.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    out = tmp_path / "run"
    try:
        with pytest.raises(KeyboardInterrupt, match="resume=True"):
            forcechain.run(cfg, out, threads=1)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert (out / "checkpoint.bin").exists() and not (out / "grains.csv").exists()
    forcechain.run(cfg, out, threads=1, resume=True)
    forcechain.run(cfg, tmp_path / "whole", threads=1)
    same_files(tmp_path / "whole", out, OUTPUTS)


def test_a_callback_error_stops_the_run_and_is_raised(tmp_path):
    def progress(p):
        raise ZeroDivisionError("from the callback")

    out = tmp_path / "run"
    with pytest.raises(ZeroDivisionError, match="from the callback"):
        forcechain.run(tiny_config(), out, threads=1, progress=progress)
    assert (out / "checkpoint.bin").exists() and not (out / "grains.csv").exists()
