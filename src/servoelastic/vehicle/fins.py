"""The structure of a flexible fin: its plate (frozen SI data, no validation, no I/O).

A fin set with a :class:`FinPlate` is flexible: its panels are thin Kirchhoff plates over the
trapezoidal planform (docs/theory.md, "Flexible fins: plate modes"). The case file's
``plate = {...}`` inside ``[[aerodynamics.fin_set]]`` (``case/fin_plate.py``) produces it.
"""

from __future__ import annotations

from dataclasses import dataclass

#: How the fin's root is held: bonded to the body, or turning on a hinge (all-moving fin).
ROOT_KINDS: tuple[str, ...] = ("clamped", "hinged")


@dataclass(frozen=True)
class FinPlate:
    """The plate of one fin panel (every panel of the set is identical).

    Axes 1 and 2 of the orthotropic material are along the span (1) and across it, along the
    chord (2). An isotropic plate has ``e1 = e2 = E``, ``g12 = E / (2 (1 + nu))``,
    ``nu12 = nu`` (see :meth:`isotropic`).

    Attributes
    ----------
    root_thickness, tip_thickness : float
        Plate thickness at the root and the tip chord, m; linear in between (along the span).
    e1, e2 : float
        Young's moduli along and across the span, Pa.
    g12 : float
        In-plane shear modulus, Pa.
    nu12 : float
        Major Poisson's ratio (strain across the span per strain along it), -.
    density : float
        Density of the plate material, kg/m^3.
    damping_ratio : float
        Viscous modal damping ratio of every fin mode, -.
    modes : int
        Number of in-vacuo fin modes kept in the analyses.
    root : str
        ``"clamped"`` (bonded to the body) or ``"hinged"`` (all-moving: it turns about a
        spanwise hinge line on its actuator's spring).
    hinge_station : float
        Hinge line's position, fraction of the root chord aft of its leading edge (hinged).
    actuator_stiffness : float
        Rotational stiffness of the actuator about the hinge line, N m/rad (hinged).
    hinge_inertia : float
        Rotor inertia of the actuator and shaft about the hinge line, kg m^2 (hinged).
    coupled : bool
        Join the fin's modes to the pitch, yaw and roll channel models (the default; docs/
        fins.md "Coupled with the body": the structure tables are the whole vehicle, the
        plates' mass and inertia included). ``False``: the channel models keep rigid fins and
        the fin set is judged by the isolated fin analysis only (as it is in any case).
    coupled_modes : int or None
        How many of the ``modes`` (the lowest) are states of the coupled channel models
        (docs/fins.md, "Reduced coupled basis"); the others move rigidly with the root in the
        dynamic model and stay in its restrained (zero-frequency) problem. ``None``: all.
        The isolated fin analysis always keeps all ``modes``.
    """

    root_thickness: float
    tip_thickness: float
    e1: float
    e2: float
    g12: float
    nu12: float
    density: float
    damping_ratio: float = 0.02
    modes: int = 8
    root: str = "clamped"
    hinge_station: float = 0.5
    actuator_stiffness: float = 0.0
    hinge_inertia: float = 0.0
    coupled: bool = True
    coupled_modes: int | None = None

    @classmethod
    def isotropic(
        cls,
        thickness: float,
        youngs_modulus: float,
        poisson_ratio: float,
        density: float,
        *,
        tip_thickness: float | None = None,
        **options: float | int | str | bool,
    ) -> FinPlate:
        """An isotropic plate: E (Pa), nu (-), density (kg/m^3), thickness (m).

        ``tip_thickness`` (m) tapers it linearly (default: uniform); ``options`` are the
        remaining fields (``damping_ratio``, ``modes``, ``root``, ...).
        """
        return cls(
            root_thickness=thickness,
            tip_thickness=thickness if tip_thickness is None else tip_thickness,
            e1=youngs_modulus,
            e2=youngs_modulus,
            g12=youngs_modulus / (2.0 * (1.0 + poisson_ratio)),
            nu12=poisson_ratio,
            density=density,
            **options,  # type: ignore[arg-type]
        )

    @property
    def nu21(self) -> float:
        """Minor Poisson's ratio ``nu12 E2 / E1``, -."""
        return self.nu12 * self.e2 / self.e1

    @property
    def coupled_count(self) -> int:
        """The number of fin modes coupled as states, ``min(coupled_modes, modes)``."""
        return self.modes if self.coupled_modes is None else min(self.coupled_modes, self.modes)

    @property
    def hinged(self) -> bool:
        """Whether the fin turns on a hinge (all-moving) rather than being bonded."""
        return self.root == "hinged"
