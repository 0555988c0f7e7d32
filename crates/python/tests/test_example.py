"""examples/python/friction_pf.py runs and draws a real PNG."""

import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402

from conftest import REPO  # noqa: E402


def test_friction_pf_example_draws_a_png(tmp_path):
    script = REPO / "examples" / "python" / "friction_pf.py"
    r = subprocess.run([sys.executable, str(script), "-o", str(tmp_path), "--threads", "1"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "μ = 0: static" in r.stdout and "μ = 0.75: static" in r.stdout, r.stdout
    png = tmp_path / "pf.png"
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"  # the PNG signature
    assert len(data) > 20_000, len(data)  # two curves and two point sets, not a blank canvas
    img = matplotlib.image.imread(png)
    assert img.shape[:2] == (540, 720)  # 6 × 4.5 in at 120 dpi
    assert img[..., :3].std() > 0.05  # not one flat colour
    for mu in ("mu0", "mu0.75"):
        assert (tmp_path / mu / "analysis" / "analysis.json").exists()
