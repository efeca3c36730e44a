"""import-ork writes each fin set's plate from the design's thickness and material (density
from the file, moduli and Poisson's ratio from the table), so imported fins are flexible."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ork_fixtures import design, nose, tube, write
from servoelastic.io.materials import load_table
from servoelastic.io.openrocket.case import import_ork

GLASS = '<material type="bulk" density="1900.0" group="Composites">Fiberglass</material>'
BALSA = '<material type="bulk" density="170.0" group="Woods">Balsa</material>'


def _fins(material: str, thickness: str = "0.003") -> str:
    return f"""<trapezoidfinset><name>Fins</name><fincount>4</fincount>
      <axialoffset method="bottom">0.0</axialoffset>{material}<thickness>{thickness}</thickness>
      <rootchord>0.08</rootchord><tipchord>0.04</tipchord><sweeplength>0.03</sweeplength>
      <height>0.05</height></trapezoidfinset>"""


def _imported(tmp_path: Path, fins: str):
    return import_ork(write(tmp_path / "d.ork", design(nose() + tube(fins))))


def test_fiberglass_fins_get_a_plate(tmp_path: Path) -> None:
    """Thickness and density from the design (1900, not the table's 1850 kg/m^3), E, G and
    nu from the table's fiberglass; the case it writes loads with a flexible fin set."""
    imported = _imported(tmp_path, _fins(GLASS))
    (fin_set,) = imported.document["aerodynamics"]["fin_set"]
    glass = load_table().materials["fiberglass"]
    assert fin_set["plate"] == {
        "thickness": 0.003,
        "e1": glass.young,
        "g12": glass.shear,
        "nu12": 0.12,
        "density": 1900.0,
    }


def test_written_case_text_has_the_plate_and_loads(tmp_path: Path) -> None:
    from servoelastic.case.load import load_case
    from servoelastic.io.openrocket.writer import render

    imported = _imported(tmp_path, _fins(GLASS))
    text = render(imported, "d.ork", None)
    assert "plate = { thickness = 0.003, e1 = " in text
    case = tmp_path / "d.toml"
    case.write_text(text)
    vehicle = load_case(case)
    assert vehicle.aerodynamics is not None
    plate = vehicle.aerodynamics.fin_sets[0].plate
    assert plate is not None and plate.density == 1900.0 and plate.root == "clamped"


def test_wood_without_poisson_ratio_warns_and_thin_fins_stay_rigid(tmp_path: Path) -> None:
    imported = _imported(tmp_path, _fins(BALSA))
    assert imported.document["aerodynamics"]["fin_set"][0]["plate"]["nu12"] == 0.3
    assert any("no Poisson's ratio" in n and "nu = 0.3" in n for n in imported.notes)
    rigid = _imported(tmp_path, _fins(GLASS, thickness="0.0"))
    assert "plate" not in rigid.document["aerodynamics"]["fin_set"][0]
    assert any("no fin thickness" in n for n in rigid.notes)


def test_the_written_tables_hold_the_plates_roll_inertia(tmp_path: Path) -> None:
    """The coupled fins need the structure tables to hold the plates' rigid inertia
    (docs/fins.md, "Coupled with the body"): the roll inertia the import writes at the fins
    (point masses over the root chord) is the four plates' own ``N int rho h (r + y)^2 dA``,
    here integrated independently on the plate's Gauss rule over the planform (exact for this
    quadratic integrand), not from the import's closed form. The centroid's radius alone
    (``m (r + y_c)^2``, what the import wrote before) falls short by ``m var(y)``, 10 % on
    this panel: the relative tolerance 1e-9 catches it (and a dropped ``2 r A y_c``)."""
    from servoelastic.aero.body import body_radius_at
    from servoelastic.case.load import load_case
    from servoelastic.fins.modes import fin_set_modes
    from servoelastic.fins.plate_ritz import thickness
    from servoelastic.io.openrocket.writer import render

    imported = _imported(tmp_path, _fins(GLASS))
    case = tmp_path / "d.toml"
    case.write_text(render(imported, "d.ork", None))
    vehicle = load_case(case)
    aero = vehicle.aerodynamics
    assert aero is not None and aero.body is not None
    (fs,) = aero.fin_sets
    assert fs.plate is not None
    modes = fin_set_modes(fs)
    assert modes is not None
    _x, y, weight = modes.quadrature(12)
    rho_h = fs.plate.density * thickness(fs.plate, y / fs.span) * weight
    radius = body_radius_at(aero.body, fs.root_leading_edge + 0.5 * fs.root_chord)
    plates = fs.panels * float(np.sum(rho_h * (radius + y) ** 2))
    lo, hi = fs.root_leading_edge, fs.root_leading_edge + fs.root_chord
    at_fins = sum(p.roll_inertia for p in vehicle.structure.point_masses if lo <= p.station <= hi)
    assert at_fins == pytest.approx(plates, rel=1e-9)
    # pitch, about a lateral axis through the centroid: chordwise spread + N/2 of the radial
    x_c = np.sum(rho_h * _x) / np.sum(rho_h)
    pitch = fs.panels * float(np.sum(rho_h * (_x - x_c) ** 2)) + 0.5 * plates
    (lump,) = [p for p in vehicle.structure.point_masses if lo <= p.station <= hi]
    assert lump.pitch_inertia == pytest.approx(pitch, rel=1e-9)
    assert lump.station == pytest.approx(lo + x_c, rel=1e-12)
    centroid = radius + np.sum(rho_h * y) / np.sum(rho_h)
    centroid_only = fs.panels * float(np.sum(rho_h)) * centroid**2
    assert plates / centroid_only - 1.0 > 0.05


def test_elliptical_and_freeform_fins_carry_their_spanwise_spread(tmp_path: Path) -> None:
    """The fin lump's roll inertia about the axis, ``N rho t int (r + y)^2 c(y) dy``,
    against scipy's adaptive quadrature of the outline's chord ``c(y)`` (independent of the
    closed forms: ``pi c_r b^3 / 16`` for the ellipse's ``int y^2 dA``, the polygon's
    second-moment sum for a freeform outline); tolerance 1e-9, the quadrature's."""
    from scipy.integrate import quad

    root, span, t, rho, r, n = 0.08, 0.05, 0.003, 1900.0, 0.02, 4
    elliptical = f"""<ellipticalfinset><name>Fins</name><fincount>4</fincount>
      <axialoffset method="bottom">0.0</axialoffset>{GLASS}<thickness>{t}</thickness>
      <rootchord>{root}</rootchord><height>{span}</height></ellipticalfinset>"""
    freeform = f"""<freeformfinset><name>Fins</name><fincount>4</fincount>
      <axialoffset method="bottom">0.0</axialoffset>{GLASS}<thickness>{t}</thickness>
      <finpoints><point x="0.0" y="0.0"/><point x="0.05" y="{span}"/>
      <point x="0.07" y="{span}"/><point x="{root}" y="0.0"/></finpoints></freeformfinset>"""
    # int (r + y)^2 dA: the ellipse in y = b sin(u) (chord c_r cos(u), smooth), the
    # freeform outline's chord 0.08 - 0.06 y/b (edges at 0.05 y/b and 0.08 - 0.01 y/b)
    quarter = np.pi / 2
    ellipse = quad(lambda u: (r + span * np.sin(u)) ** 2 * root * span * np.cos(u) ** 2, 0, quarter)
    polygon = quad(lambda y: (r + y) ** 2 * (root - 0.06 * y / span), 0.0, span)
    # the chordwise spread about the centroid, int [(x_te - x_c)^3 - (x_le - x_c)^3] / 3 dy
    edges = {
        "ellipse": lambda y: (
            root / 2 * (1 - np.sqrt(max(1 - (y / span) ** 2, 0.0))),
            root / 2 * (1 + np.sqrt(max(1 - (y / span) ** 2, 0.0))),
        ),
        "freeform": lambda y: (0.05 * y / span, root - 0.01 * y / span),
    }
    for name, fins, radial in (("ellipse", elliptical, ellipse), ("freeform", freeform, polygon)):
        doc = _imported(tmp_path, fins).document
        (lump,) = [p for p in doc["structure"]["point_mass"] if p["_name"].endswith("Fins")]
        assert lump["roll_inertia"] == pytest.approx(n * rho * t * radial[0], rel=1e-9), name
        edge = edges[name]
        area = quad(lambda y, e=edge: e(y)[1] - e(y)[0], 0.0, span, limit=200)[0]
        moment = quad(lambda y, e=edge: (e(y)[1] ** 2 - e(y)[0] ** 2) / 2, 0.0, span, limit=200)
        x_c = moment[0] / area
        spread = quad(
            lambda y, e=edge, c=x_c: ((e(y)[1] - c) ** 3 - (e(y)[0] - c) ** 3) / 3,
            0.0, span, limit=200,
        )[0]  # fmt: skip
        pitch = n * rho * t * spread + 0.5 * n * rho * t * radial[0]
        assert lump["pitch_inertia"] == pytest.approx(pitch, rel=1e-6), name


def test_an_imported_rocket_has_coupled_flexible_fins_by_default(tmp_path: Path) -> None:
    """The imported case's plate is coupled (the default): every channel model carries the
    fin modes (``fin-Fins-bending-1``), the tables holding the plates pass the mass check,
    and with its loops open at qbar = 0 no root of ``A0`` has a positive real part (a
    passive structure; bound 1e-9 of the spectral radius, round-off)."""
    from servoelastic.analysis.models import build_channel_models
    from servoelastic.case.load import load_case
    from servoelastic.io.openrocket.writer import render

    imported = _imported(tmp_path, _fins(GLASS))
    case = tmp_path / "d.toml"
    case.write_text(render(imported, "d.ork", None))
    vehicle = load_case(case)
    assert vehicle.aerodynamics is not None
    assert vehicle.aerodynamics.fin_sets[0].plate is not None
    assert vehicle.aerodynamics.fin_sets[0].plate.coupled
    assert not vehicle.control
    models = build_channel_models(vehicle, "test")
    assert set(models) >= {"pitch", "roll"}
    for channel, model in models.items():
        assert "fin-Fins-bending-1" in model.state_names, channel
        roots = np.linalg.eigvals(model.A0)
        assert roots.real.max() <= 1e-9 * np.abs(roots).max(), (channel, roots.real.max())
