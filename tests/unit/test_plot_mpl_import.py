"""matplotlib imported for drawing only (servoelastic.plot.mpl_import): the same figures,
the same keywords accepted by the artists' ``set``, no property tables in the docstrings
or the ``set`` signatures, and the real ``kwdoc`` and signature builder back afterwards.
Each check runs in a fresh interpreter (the import happens once per process). Independent
model: the same figure saved by a process importing matplotlib the ordinary way; the PNG
files must be byte for byte the same.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

SRC = str(Path(__file__).resolve().parents[2] / "src")

DRAW = """
import json, sys
from pathlib import Path
if sys.argv[2] == "lean":
    from servoelastic.plot.mpl_import import import_for_drawing
    first, again = import_for_drawing(), import_for_drawing()
else:
    first = again = None
import inspect
import matplotlib.artist
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from servoelastic.plot.render import save

class Later(Line2D):  # an artist class made after the import: matplotlib's own set
    pass

probe = Later([0.0], [0.0])
probe.set(color="C2", lw=2.0)  # keywords and aliases accepted whatever the signature

figure = Figure(figsize=(3.0, 2.0))
axes = figure.add_subplot()
axes.plot([0.0, 1.0, 2.0], [0.0, 1.0, 0.5], label="a line", color="C1")
axes.legend()
axes.set_xlabel("qbar (kPa)")
save(figure, Path(sys.argv[1]))
print(json.dumps({
    "first": first,
    "again": again,
    "kwdoc_is_real": matplotlib.artist.kwdoc.__module__ == "matplotlib.artist",
    "table": "antialiased" in (Line2D.set.__doc__ or ""),
    "signature": sorted(inspect.signature(Line2D.set).parameters),
    "real_table": "antialiased" in matplotlib.artist.kwdoc(Line2D),
    "later_signature": sorted(inspect.signature(Later.set).parameters),
    "later_own_set": Later.set is not Line2D.set,
    "probe": [probe.get_color(), probe.get_linewidth()],
}))
"""


def _run(tmp_path: Path, mode: str) -> tuple[dict[str, object], bytes]:
    png = tmp_path / f"{mode}.png"
    env = dict(os.environ, PYTHONPATH=SRC + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = subprocess.run(
        [sys.executable, "-c", DRAW, str(png), mode],
        capture_output=True,
        text=True,
        check=True,
        env=env,
    )
    return json.loads(out.stdout.strip().splitlines()[-1]), png.read_bytes()


def test_drawing_is_the_same_and_only_the_docstring_tables_go(tmp_path: Path) -> None:
    lean, lean_png = _run(tmp_path, "lean")
    usual, usual_png = _run(tmp_path, "usual")
    assert lean_png == usual_png
    assert lean["first"] is True and lean["again"] is False  # once per process
    assert lean["table"] is False and usual["table"] is True
    assert "color" in usual["signature"] and "color" not in lean["signature"]
    assert lean["signature"] == ["kwargs", "self"]
    assert lean["kwdoc_is_real"] is True and lean["real_table"] is True
    # restored: a class made afterwards gets its full signature and a set of its own
    assert lean["later_signature"] == usual["later_signature"] == usual["signature"]
    assert lean["later_own_set"] is True and usual["later_own_set"] is True
    assert lean["probe"] == usual["probe"] == ["C2", 2.0]
