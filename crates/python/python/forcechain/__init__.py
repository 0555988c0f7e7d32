"""forcechain from Python: settle static granular piles by DEM and analyse their force chains.

The engine and the analysis are those of the ``forcechain`` command line (Rust, through the
extension module ``forcechain._native``): a run from Python gives the same bits as
``forcechain run`` with the same configuration, on any thread count.

    >>> import forcechain
    >>> cfg = forcechain.default_config()
    >>> cfg["grains"]["count"] = 200; cfg["domain"]["width"] = 0.05
    >>> run = forcechain.run(cfg, "pile")            # doctest: +SKIP
    >>> run.grains["x"], run.contacts["fn"]          # numpy arrays   # doctest: +SKIP
    >>> a = forcechain.analyze(run)                  # analysis.json as a dict   # doctest: +SKIP

Errors: a bad configuration or bad input file raises ValueError (FileNotFoundError for a
missing file) with the command line's message, naming the file and the key or line; a
numerically unstable run raises UnstableError; Ctrl-C finishes the step, writes the
checkpoint and raises KeyboardInterrupt, after which ``run(..., resume=True)`` continues.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Callable, Dict, Optional, Union

import numpy as np

from . import _native
from ._native import UnstableError

__all__ = [
    "Frames",
    "Run",
    "UnstableError",
    "analyze",
    "check_config",
    "default_config",
    "default_toml",
    "load",
    "load_frames",
    "evolve",
    "read_csv",
    "run",
]

__version__ = _native.version()

PathLike = Union[str, "os.PathLike[str]"]
Config = Union[Dict[str, Any], str, "os.PathLike[str]"]


def default_config() -> Dict[str, Any]:
    """The default configuration (the paper's pile: 12000 grains, μ = 0.5) as a dict of the
    TOML file's tables, ``{"grains": {"count": 12000, ...}, "material": {...}, ...}``.

    Change entries and pass it to :func:`run`; the keys and their meaning are those of
    ``forcechain config default`` (see :func:`default_toml` for the commented text).
    """
    return json.loads(_native.default_json())


def default_toml() -> str:
    """The commented default configuration as TOML text (``forcechain config default``)."""
    return _native.default_toml()


def _config_source(config: Config) -> tuple[str, str]:
    """(text, kind) of a configuration given as a dict, a TOML string or a path."""
    if isinstance(config, dict):
        return json.dumps(config, allow_nan=False), "json"
    if isinstance(config, os.PathLike):
        return os.fspath(config), "path"
    if isinstance(config, str):
        # TOML text has a '=' or a table header; a file name has neither (nor a newline).
        if "\n" in config or "=" in config or config.lstrip().startswith("["):
            return config, "toml"
        return config, "path"
    raise TypeError(
        f"config: expected a dict, a TOML string or a path, got {type(config).__name__}"
    )


def check_config(config: Config) -> Dict[str, Any]:
    """Validates a configuration (dict, TOML string or path) and returns it fully resolved,
    every default filled in, as ``forcechain config check`` prints it. Raises ValueError with
    the command line's message for a bad one."""
    text, kind = _config_source(config)
    return json.loads(_native.check_config(text, kind))


def read_csv(path: PathLike) -> Dict[str, np.ndarray]:
    """A CSV file of a run or analysis directory as a dict of numpy arrays, one per column in
    the file's order: ``id``, ``i``, ``j``, ``contact`` int64, ``sliding``/``fixed`` bool, the
    rest float64. Numbers read back bit-identical to those the engine wrote. The arrays own
    the memory the Rust parser filled (no copy)."""
    return _native.read_csv(os.fspath(path))


class Run:
    """A saved pile: a run directory of ``forcechain run`` (or of :func:`run`).

    Attributes:
        dir: the run directory (``pathlib.Path``).
        grains: dict of numpy arrays, the columns of grains.csv:
            ``id, x, y, vx, vy, omega, radius, mass`` (SI).
        contacts: dict of numpy arrays, the columns of contacts.csv:
            ``i, j, fn, ft, nx, ny, cx, cy, overlap, sliding``; n points from i to j,
            t = (−n_y, n_x), the force on j from i is fn·n + ft·t, j = −1 for the floor.
        record: run.json as a dict (steps, stop_reason, dt_s, the resolved config, ...).
        drivers: for a run with walls beside the floor or bodies, the columns of
            drivers.csv (``t, wall, j, x, y, vx, vy, fx, fy, torque, target, kind``: one row
            per driver per record; ``kind`` a str array, ``"wall"`` or ``"body"``, ``target``
            NaN but for a servo); ``None`` otherwise.
    """

    def __init__(self, dir: PathLike):
        self.dir = Path(dir)
        self.grains: Dict[str, np.ndarray] = _native.read_run_csv(
            os.fspath(self.dir / "grains.csv"), "grains"
        )
        self.contacts: Dict[str, np.ndarray] = _native.read_run_csv(
            os.fspath(self.dir / "contacts.csv"), "contacts"
        )
        with open(self.dir / "run.json", encoding="utf-8") as f:
            self.record: Dict[str, Any] = json.load(f)
        self.drivers: Optional[Dict[str, np.ndarray]] = None
        if (self.dir / "drivers.csv").exists():
            d = read_csv(self.dir / "drivers.csv")
            if "kind" in d:
                d["kind"] = np.array(d["kind"], dtype=str)
            self.drivers = d

    def __repr__(self) -> str:
        r = self.record
        return (
            f"Run({str(self.dir)!r}: {r.get('grains')} grains, {r.get('contacts')} contacts, "
            f"{r.get('stop_reason')} after {r.get('steps')} steps)"
        )

    def to_pandas(self):
        """``(grains, contacts)`` as two pandas DataFrames (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Run.to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame(self.grains), pd.DataFrame(self.contacts)

    def analyze(self, out: Optional[PathLike] = None, **options) -> Dict[str, Any]:
        """:func:`analyze` of this run."""
        return analyze(self, out, **options)


def load(dir: PathLike) -> Run:
    """The run directory ``dir`` (grains.csv, contacts.csv, run.json) as a :class:`Run`.
    A missing file raises FileNotFoundError; a bad line, or a missing column of grains.csv /
    contacts.csv (column order is free; other columns are carried), ValueError naming file,
    line and column."""
    return Run(dir)


class Frames:
    """The frames store of a run (``[output] frames_every``): DIR/frames/index.csv and one
    NumPy ``.npz`` file per frame, read with numpy alone.

    Attributes:
        dir: the frames directory (``pathlib.Path``).
        index: dict of numpy arrays, one entry per frame in time order: ``frame``, ``step``
            (int64), ``t`` (s), ``grains``, ``contacts`` (int64), and ``file`` (str).

    ``len(frames)`` is the number of frames; ``frames[k]`` (or iterating) gives frame k as a
    dict of numpy arrays: ``t``, ``step``, the grains' ``x, y, vx, vy, omega, radius``, the
    contacts' ``i, j`` (int32; j = −1 the floor, −2 − k driver k), ``fn, ft, sliding``, the
    drivers' ``driver_x, driver_y, driver_fx, driver_fy``. Only the frames a run finished
    are listed: a run killed while writing one leaves a torn last index line or a temporary
    file, both skipped here.
    """

    def __init__(self, dir: PathLike):
        d = Path(dir)
        self.dir = d if (d / "index.csv").exists() else d / "frames"
        path = self.dir / "index.csv"
        with open(path, encoding="utf-8", newline="") as f:
            text = f.read()
        lines = text.split("\n")
        header = lines[0].split(",")
        # the last element is "" after a final newline, or a torn line without one
        rows = [l.split(",") for l in lines[1:-1] if l]
        rows = [r for r in rows if len(r) == len(header) and (self.dir / r[-1]).exists()]
        cols = {h: [r[k] for r in rows] for k, h in enumerate(header)}
        self.index: Dict[str, np.ndarray] = {
            h: (np.array(v, dtype=str) if h == "file"
                else np.array(v, dtype=np.float64) if h == "t"
                else np.array(v, dtype=np.int64))
            for h, v in cols.items()
        }

    def __len__(self) -> int:
        return len(self.index["step"])

    def __getitem__(self, k: int) -> Dict[str, np.ndarray]:
        if not -len(self) <= k < len(self):
            raise IndexError(f"frame {k} of {len(self)}")
        with np.load(self.dir / str(self.index["file"][k])) as z:
            return {name: z[name] for name in z.files}

    def __iter__(self):
        return (self[k] for k in range(len(self)))

    def __repr__(self) -> str:
        n = len(self)
        span = f", t = {self.index['t'][0]:g} to {self.index['t'][-1]:g} s" if n else ""
        return f"Frames({str(self.dir)!r}: {n} frames{span})"


def load_frames(dir: PathLike) -> Frames:
    """The frames store of the run directory ``dir`` (or of ``dir/frames`` given directly)
    as a :class:`Frames`; FileNotFoundError when it has none."""
    return Frames(dir)


def evolve(
    run: Union[Run, PathLike],
    out: Optional[PathLike] = None,
    *,
    min_drop: float = 0.0,
    figures: bool = True,
) -> Dict[str, Any]:
    """How the force network of ``run`` (a :class:`Run` or a run directory with a frames
    store, ``[output] frames_every``) changes in time, as ``forcechain evolve DIR -o OUT``
    (writing OUT's files, and with ``figures`` its figures, when ``out`` is given).
    ``min_drop`` keeps only the drops of a driver's |F| of at least that share of its mean
    |F| (``--min-drop``). Returns evolve.json as a dict whose
    ``frames`` and ``intervals`` are dicts of numpy arrays (one per column; ``None`` →
    NaN), and ``contact_lifetimes``, ``strong_lifetimes``, ``drops`` as in the file."""
    d = run.dir if isinstance(run, Run) else run
    o = None if out is None else os.fspath(out)
    return _columns(json.loads(_native.evolve(os.fspath(d), o, float(min_drop), bool(figures))))


def run(
    config: Config,
    out: PathLike,
    *,
    threads: Optional[int] = None,
    resume: bool = False,
    progress: Optional[Callable[[Dict[str, Any]], Any]] = None,
    from_pile: Optional[PathLike] = None,
) -> Run:
    """Settles a pile, as ``forcechain run CONFIG -o OUT [--resume] [--threads N]
    [--from PILE]``, and returns it loaded.

    Args:
        config: a dict of the TOML tables (see :func:`default_config`), TOML text, or the
            path of a TOML file (relative ``grains.file`` names are taken relative to that
            file, or to the working directory for a dict or a string).
        out: the run directory; it receives run.json, grains.csv, contacts.csv, the VTP
            files and checkpoint.bin, exactly as from the command line.
        threads: threads of the force computation (default: all cores); the result does
            not depend on it.
        resume: continue from ``out/checkpoint.bin`` (after an interruption); ends with the
            bits of an uninterrupted run.
        progress: called as ``progress(p)`` at every check of the stop rule
            (``time.check_every`` steps) with the progress bar's quantities: ``step``,
            ``max_steps``, ``sim_time_s``, ``kinetic_per_grain_mgd``, ``kinetic_threshold``,
            ``unbalanced_force_ratio``, ``unbalanced_threshold``, ``steps_per_s``.
        from_pile: a loading run: start from the finished pile in this run directory (its
            grains and contact histories, time 0) with the configuration's walls and
            bodies, as ``--from``; the result's ``drivers`` holds drivers.csv.

    The engine runs without the GIL. Ctrl-C (SIGINT) or an exception raised by ``progress``
    finishes the step, writes the checkpoint and then raises (KeyboardInterrupt, or the
    callback's exception); ``resume=True`` continues from there. Only one run per process
    should be interrupted at a time: the stop request is process-wide, as for the CLI.

    Raises:
        ValueError: a bad configuration (the command line's message: file, key, expected).
        FileNotFoundError: a configuration file or ``grains.file`` that does not exist.
        UnstableError: the run blew up numerically (the grain, the step, the likely cause).
        KeyboardInterrupt: interrupted; the checkpoint is written.
    """
    text, kind = _config_source(config)
    pile = None if from_pile is None else os.fspath(from_pile)
    _native.run(text, kind, os.fspath(out), threads, resume, progress, pile)
    return Run(out)


def _columns(value: Any) -> Any:
    """Lists of bin records (dicts of numbers) → dicts of numpy arrays, recursively."""
    if isinstance(value, dict):
        return {k: _columns(v) for k, v in value.items()}
    if (
        isinstance(value, list)
        and value
        and all(isinstance(r, dict) for r in value)
        and all(r.keys() == value[0].keys() for r in value)
        and all(
            v is None or isinstance(v, (int, float)) for r in value for v in r.values()
        )
    ):
        out = {}
        for k in value[0]:
            col = [r[k] for r in value]
            if all(isinstance(v, bool) for v in col):
                out[k] = np.array(col, dtype=bool)
            elif all(isinstance(v, int) and not isinstance(v, bool) for v in col):
                out[k] = np.array(col, dtype=np.int64)
            else:
                out[k] = np.array([np.nan if v is None else v for v in col], dtype=float)
        return out
    if isinstance(value, list):
        return [_columns(v) for v in value]
    return value


def analyze(
    run_or_dir: Union[Run, PathLike, None],
    out: Optional[PathLike] = None,
    *,
    normal_only: bool = False,
    bins: int = 40,
    f_max: Optional[float] = None,
    cell_size: float = 10.0,
    pf_layer: float = 10.0,
    pf_bins: str = "linear",
    friction: Optional[float] = None,
    no_figures: bool = False,
    lammps_atoms: Optional[PathLike] = None,
    lammps_pairs: Optional[PathLike] = None,
) -> Dict[str, Any]:
    """Statistics, fits, stress and force chains of a saved pile, as
    ``forcechain analyze DIR [-o OUT] [--normal-only] [--bins N] [--f-max F]
    [--cell-size D] [--pf-layer D] [--pf-bins linear|log] [--friction MU] [--no-figures]`` (or of LAMMPS dumps with
    ``run_or_dir=None, lammps_atoms=..., lammps_pairs=...``).

    With ``out`` the command's files are written there (analysis.json, the CSVs and, unless
    ``no_figures``, the PNG and SVG figures); without, nothing is written.

    Returns analysis.json as a dict, with every list of bin records (the P(f) histograms, the
    L(f), θ(f) and coordination bins, ...) turned into a dict of numpy arrays, one per field
    (``None`` → NaN), plus ``"contacts_f"``: per contact, in contacts.csv order, the force
    magnitude ``magnitude_N``, ``f`` = |F|/⟨|F|⟩ and the bool ``grain_grain``.
    """
    run_dir = None
    if isinstance(run_or_dir, Run):
        run_dir = os.fspath(run_or_dir.dir)
    elif run_or_dir is not None:
        run_dir = os.fspath(run_or_dir)
    text, forces = _native.analyze(
        run_dir,
        None if out is None else os.fspath(out),
        normal_only,
        int(bins),
        None if f_max is None else float(f_max),
        float(cell_size),
        float(pf_layer),
        str(pf_bins),
        None if friction is None else float(friction),
        not no_figures,
        None if lammps_atoms is None else os.fspath(lammps_atoms),
        None if lammps_pairs is None else os.fspath(lammps_pairs),
    )
    result = _columns(json.loads(text))
    result["contacts_f"] = forces
    return result
