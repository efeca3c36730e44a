"""The mode shapes of a body whose stations do not start at 0 (``structure/modes.py``): its
length is last less first station, a station a rounding error beyond an end
(``1e-9`` of the length) is that end, and the iterative solve's starting shapes carry
their own slopes. The bundled and test bodies start at 0, where ``last + first`` and
``last - first`` agree. Last, the torsion arrays keep their shape without torsion modes."""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.structure.modes import _start_vectors, free_free_modes
from servoelastic.vehicle import PointMass, Structure


@pytest.fixture(scope="module")
def shifted():
    """A 2 m body from 1.0 to 3.0 m."""
    structure = Structure(
        station=np.array([1.0, 1.6, 3.0]),
        mass_per_length=np.array([2.0, 5.0, 3.0]),
        bending_stiffness=np.array([1e4, 4e4, 2e4]),
        point_masses=(PointMass(2.1, 2.0, 0.05),),
    )
    return free_free_modes(structure, 2, 0)


def test_the_length_is_last_less_first(shifted) -> None:
    assert shifted.length == 2.0


def test_a_rounding_error_beyond_an_end_is_the_end(shifted) -> None:
    """The slack is ``1e-9`` of the length, 2e-9 m here: 1.5e-9 m beyond either end is the
    end's shape, 3e-9 m beyond is off the body, with the body's extent in the message."""
    for end, outward in ((3.0, 1.0), (1.0, -1.0)):
        np.testing.assert_array_equal(
            shifted.bending_shape(np.array([end + outward * 1.5e-9])),
            shifted.bending_shape(np.array([end])),
        )
        with pytest.raises(ValueError, match=r"lies off the body \(1 \.\. 3 m\)"):
            shifted.bending_shape(np.array([end + outward * 3e-9]))


def test_the_starting_slopes_are_the_starting_shapes_derivatives() -> None:
    """``_start_vectors``: ``cos(k pi x / L)`` at the nodes and, interleaved, its slope per
    metre, checked by central differences on a fine mesh that starts at 1.0 m (wrong
    slopes would only slow the solve: the converged modes would not show them)."""
    nodes = np.linspace(1.0, 3.0, 2001)
    out = _start_vectors(nodes, 2, slopes=True)
    value, slope = out[0::2], out[1::2]
    assert value.shape == (nodes.size, 10)
    np.testing.assert_allclose(value[0], 1.0)  # cos(0) for every k
    h = nodes[1] - nodes[0]
    centred = (value[2:] - value[:-2]) / (2.0 * h)
    # central differences err by h^2 f'''/6: (10 pi / 2)^3 (1e-3)^2 / 6 < 1e-3 per metre
    np.testing.assert_allclose(slope[1:-1], centred, rtol=0.0, atol=1e-3)
    assert np.max(np.abs(slope)) > 10.0  # the slopes are not all small


def test_no_torsion_modes_keep_the_arrays_shapes(shifted) -> None:
    """Without torsion modes the twist arrays are empty, with one column per node and per
    element middle, as with modes (``(k, nodes)`` and ``(k, nodes - 1)``)."""
    nodes = shifted.nodes.size
    assert shifted.torsion_dofs.shape == (0, nodes)
    assert shifted.torsion_midside_dofs is not None
    assert shifted.torsion_midside_dofs.shape == (0, nodes - 1)
