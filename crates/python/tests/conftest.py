"""Shared fixtures: tiny piles (150 grains, 15 d wide: about 2 s each), the CLI binary."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

import forcechain

REPO = Path(__file__).resolve().parents[3]


def cli_binary() -> Path:
    """The `forcechain` binary: $FORCECHAIN_BIN, else target/release/forcechain of the checkout."""
    p = Path(os.environ.get("FORCECHAIN_BIN", REPO / "target" / "release" / "forcechain"))
    if not p.exists():
        raise RuntimeError(
            f"{p}: the forcechain binary is missing; build it with cargo build --release -p forcechain "
            "or set FORCECHAIN_BIN"
        )
    return p


def cli(*args, check=True) -> subprocess.CompletedProcess:
    """Runs the CLI with `args`; returns the completed process (text output)."""
    r = subprocess.run([str(cli_binary()), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"forcechain {' '.join(map(str, args))} exited {r.returncode}: {r.stderr}")
    return r


def tiny_config(friction: float = 0.5, count: int = 150, seed: int = 1) -> dict:
    """The default configuration shrunk to a pile of `count` grains, 15 diameters wide."""
    cfg = forcechain.default_config()
    cfg["grains"]["count"] = count
    cfg["grains"]["seed"] = seed
    cfg["domain"]["width"] = 15 * cfg["grains"]["diameter"]
    cfg["material"]["friction"] = friction
    return cfg


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)  # Python's shortest round-trip form, valid TOML
    if isinstance(v, str):
        return json.dumps(v)
    raise TypeError(f"no TOML form for {v!r}")


def to_toml(cfg: dict) -> str:
    """A dict of tables of scalars as TOML text, written independently of the Rust side."""
    lines = []
    for table, keys in cfg.items():
        lines.append(f"[{table}]")
        lines.extend(f"{k} = {_toml_value(v)}" for k, v in keys.items())
        lines.append("")
    return "\n".join(lines)


@pytest.fixture(scope="session")
def pile(tmp_path_factory):
    """A 150-grain pile at μ = 0.5 settled from Python (1 thread), with its config."""
    cfg = tiny_config()
    out = tmp_path_factory.mktemp("pile") / "run"
    run = forcechain.run(cfg, out, threads=1)
    return cfg, run


def same_files(a: Path, b: Path, names) -> None:
    """Asserts that the files `names` are byte-identical in the directories a and b."""
    for n in names:
        assert (a / n).read_bytes() == (b / n).read_bytes(), f"{n} differs between {a} and {b}"


OUTPUTS = ["grains.csv", "contacts.csv", "grains.vtp", "contacts.vtp"]


@pytest.fixture(scope="session")
def workdir(tmp_path_factory):
    d = tmp_path_factory.mktemp("work")
    yield d
    shutil.rmtree(d, ignore_errors=True)
