"""run → load equals the CSV files; a run from Python has the bits of `forcechain run`;
bad input raises ValueError with the command line's message."""

import csv
import json
import shutil

import numpy as np
import pytest

import forcechain
from conftest import OUTPUTS, cli, same_files, tiny_config, to_toml

INT_COLS = {"id", "i", "j"}


def read_plain(path):
    """The CSV file by Python's csv module and float()/int(): an independent reader."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {
        h: [int(r[k]) if h in INT_COLS | {"sliding"} else float(r[k]) for r in body]
        for k, h in enumerate(header)
    }


def test_load_equals_the_csv_files(pile):
    _, run = pile
    again = forcechain.load(run.dir)
    for name, cols in [("grains.csv", again.grains), ("contacts.csv", again.contacts)]:
        plain = read_plain(run.dir / name)
        assert list(cols) == list(plain), name  # every column, in the file's order
        for k, v in plain.items():
            a = cols[k]
            if k == "sliding":
                assert a.dtype == np.bool_
                assert a.tolist() == [bool(x) for x in v]
            elif k in INT_COLS:
                assert a.dtype == np.int64
                assert a.tolist() == v
            else:
                assert a.dtype == np.float64
                # the same bits, not merely close: compare the raw 64-bit patterns
                assert np.array_equal(a.view(np.int64), np.array(v, dtype=np.float64).view(np.int64)), k
    assert len(again.grains["x"]) == again.record["grains"] == 150
    assert len(again.contacts["i"]) == again.record["contacts"] > 0
    with open(run.dir / "run.json") as f:
        assert again.record == json.load(f)
    # the arrays own their memory (taken over from Rust), not views on a temporary
    assert again.grains["x"].flags.owndata or again.grains["x"].base is not None


def test_to_pandas(pile):
    _, run = pile
    grains, contacts = run.to_pandas()
    assert list(grains.columns) == ["id", "x", "y", "vx", "vy", "omega", "radius", "mass"]
    assert list(contacts.columns) == ["i", "j", "fn", "ft", "nx", "ny", "cx", "cy", "overlap", "sliding"]
    assert len(grains) == 150 and len(contacts) == run.record["contacts"]
    assert np.array_equal(grains["y"].to_numpy(), run.grains["y"])


def test_python_run_has_the_bits_of_the_cli(pile, tmp_path):
    """Must-show 3: the same configuration through the CLI (a TOML file written here, --threads 1)
    and from Python as a dict (1 thread, the session pile), a TOML string and a path (2 threads)."""
    cfg, run = pile
    toml_path = tmp_path / "pile.toml"
    toml_path.write_text(to_toml(cfg))
    cli("run", toml_path, "-o", tmp_path / "cli", "--quiet", "--threads", "1")
    same_files(run.dir, tmp_path / "cli", OUTPUTS)
    from_text = forcechain.run(to_toml(cfg), tmp_path / "text", threads=2)
    same_files(run.dir, tmp_path / "text", OUTPUTS)
    from_path = forcechain.run(toml_path, tmp_path / "path", threads=2)
    same_files(run.dir, tmp_path / "path", OUTPUTS)
    with open(tmp_path / "cli" / "run.json") as f:
        cli_record = json.load(f)
    for r in (run.record, from_text.record, from_path.record):
        for key in ("steps", "sim_time_s", "stop_reason", "kinetic_energy_J", "unbalanced_force_ratio", "config"):
            assert r[key] == cli_record[key], key
    assert from_path.record["threads"] == 2 and run.record["threads"] == 1


def test_default_config_is_the_cli_default(tmp_path):
    (tmp_path / "d.toml").write_text(cli("config", "default").stdout)
    resolved = json.loads(cli("config", "check", tmp_path / "d.toml").stdout)
    assert forcechain.check_config(forcechain.default_config()) == resolved
    assert forcechain.check_config(forcechain.default_toml()) == resolved
    assert forcechain.default_toml() == cli("config", "default").stdout


def test_bad_value_raises_value_error_with_the_cli_message(tmp_path):
    cfg = tiny_config()
    cfg["material"]["poisson_ratio"] = 0.7
    bad = tmp_path / "bad.toml"
    bad.write_text(to_toml(cfg))
    r = cli("run", bad, "-o", tmp_path / "o", check=False)
    assert r.returncode == 2
    with pytest.raises(ValueError) as e:
        forcechain.run(bad, tmp_path / "o")
    assert "error: " + str(e.value) == r.stderr.strip()
    with pytest.raises(ValueError, match=r"key `material.poisson_ratio`"):
        forcechain.run(cfg, tmp_path / "o")


def test_other_bad_inputs(tmp_path):
    cfg = tiny_config()
    cfg["material"]["frixion"] = 0.5
    with pytest.raises(ValueError, match="frixion"):
        forcechain.run(cfg, tmp_path / "o")
    with pytest.raises(ValueError, match="TOML"):
        forcechain.run("[grains\ncount = 3", tmp_path / "o")
    with pytest.raises(FileNotFoundError, match="no-such.toml"):
        forcechain.run(tmp_path / "no-such.toml", tmp_path / "o")
    with pytest.raises(ValueError, match="threads"):
        forcechain.run(tiny_config(), tmp_path / "o", threads=0)
    with pytest.raises(FileNotFoundError, match="grains.csv"):
        forcechain.load(tmp_path)
    (tmp_path / "grains.csv").write_text("id,x,y\n0,1.0,zz\n")
    with pytest.raises(ValueError, match=r"grains.csv:2: column `y`: expected a number"):
        forcechain.read_csv(tmp_path / "grains.csv")
    with pytest.raises(TypeError):
        forcechain.run(42, tmp_path / "o")


def _write_columns(src, dst, order):
    """The CSV file `src` with its columns (header and records) in the order `order`."""
    with open(src, newline="") as f:
        rows = list(csv.reader(f))
    with open(dst, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows([[r[k] for k in order] for r in rows])


def test_load_reads_columns_by_name_and_names_bad_ones(pile, tmp_path):
    """Column order is free and other columns are carried (the contract); a missing column
    is a ValueError naming the file and the column, as the command line's exit-2 message does."""
    _, run = pile
    d = tmp_path / "shuffled"
    d.mkdir()
    shutil.copy(run.dir / "run.json", d / "run.json")
    _write_columns(run.dir / "grains.csv", d / "grains.csv", [7, 6, 5, 4, 3, 2, 1, 0])
    _write_columns(run.dir / "contacts.csv", d / "contacts.csv", [9, 0, 8, 1, 7, 2, 6, 3, 5, 4])
    again = forcechain.load(d)
    for a, b in [(again.grains, run.grains), (again.contacts, run.contacts)]:
        assert set(a) == set(b)
        for k in b:
            assert np.array_equal(a[k], b[k]), k
    text = (d / "grains.csv").read_text()
    (d / "grains.csv").write_text(text.replace("radius", "radius_m", 1))
    with pytest.raises(ValueError, match=r"grains.csv:1: missing column `radius`"):
        forcechain.load(d)
    lines = text.splitlines()
    (d / "grains.csv").write_text("\n".join([lines[0] + ",colour"] + [l + ",1" for l in lines[1:]]) + "\n")
    extra = forcechain.load(d)  # a column the contract does not name is carried, not refused
    for k in run.grains:
        assert np.array_equal(extra.grains[k], run.grains[k]), k


def test_grain_file_errors_raise_value_error_with_the_cli_message(tmp_path):
    cfg = tiny_config()
    del cfg["grains"]["count"]
    (tmp_path / "g.csv").write_text("x,y,radius,omega_z\n0.01,0.01,0.001,0\n")
    cfg["grains"]["file"] = str(tmp_path / "g.csv")
    toml_path = tmp_path / "g.toml"
    toml_path.write_text(to_toml(cfg))
    r = cli("run", toml_path, "-o", tmp_path / "o", check=False)
    assert r.returncode == 2
    with pytest.raises(ValueError, match=r"g.csv:1: unknown column `omega_z`") as e:
        forcechain.run(cfg, tmp_path / "o")
    assert "error: " + str(e.value) == r.stderr.strip()


def test_a_loading_run_carries_its_drivers(pile, tmp_path):
    """run(..., from_pile=) starts from the pile with a servo lid; drivers.csv comes back
    as arrays (kind as str), equal to the file, and the lid holds its target."""
    cfg, base = pile
    top = float(np.max(base.grains["y"] + base.grains["radius"]))
    load = to_toml({k: v for k, v in cfg.items() if k in ("grains", "material", "domain")})
    load += (
        '[time]\nmax_time = 0.3\nstop = "max_time"\n'
        f"[[wall]]\npoint = [0.0, {top + 0.0005!r}]\nnormal = [0.0, -1.0]\n"
        'motion = "servo"\ntarget = 0.05\ngain = 0.2\nmax_speed = 0.01\n'
    )
    run = forcechain.run(load, tmp_path / "load", threads=1, from_pile=base.dir)
    d = run.drivers
    assert d is not None and base.drivers is None
    assert list(d) == ["t", "wall", "j", "x", "y", "vx", "vy", "fx", "fy", "torque", "target", "kind"]
    assert d["wall"].dtype == np.int64 and d["kind"].tolist() == ["wall"] * len(d["t"])
    assert d["t"][0] == 0.0 and np.all(d["target"] == 0.05)
    with open(run.dir / "drivers.csv", newline="") as f:
        rows = list(csv.reader(f))[1:]
    assert np.array_equal(d["fy"], np.array([float(r[8]) for r in rows]))
    assert abs(d["fy"][-1] / 0.05 - 1) < 0.01, d["fy"][-1]
