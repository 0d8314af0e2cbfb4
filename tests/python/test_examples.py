"""The Python examples run (short, coarse versions): the Archimedes sweep writes its plot and
table, the dam-break analysis prints the front beside the experiment."""
import os
import subprocess
import sys

from conftest import SOURCE

EXAMPLES = SOURCE / "examples" / "python"


def run(script, *args):
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], check=True,
                          capture_output=True, text=True, env=dict(os.environ), timeout=300).stdout


def test_archimedes_sweep_writes_its_plot(tmp_path):
    out = run("archimedes_sweep.py", "--ratios", "0.5", "--duration", "0.3", "--spacing",
              "0.025", "--out", str(tmp_path / "sweep.png"))
    assert "Archimedes d/R" in out and "0.50" in out
    assert (tmp_path / "sweep.png").stat().st_size > 10000


def test_dam_break_front_follows_the_run():
    out = run("dam_break_front.py", "--duration", "0.03")
    lines = [l for l in out.splitlines() if l.strip() and l.split()[0].replace(".", "").isdigit()]
    assert len(lines) == 3  # 100 frames a second
    fronts = [float(l.split()[2]) for l in lines]
    assert fronts == sorted(fronts) and fronts[0] >= 1.0  # the front advances from the column
    assert "Martin & Moyce" in out
