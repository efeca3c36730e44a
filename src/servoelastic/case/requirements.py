"""Case-file section ``[requirements]``: flight conditions and margin table for clearance."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, model_validator

from servoelastic.case.base import (
    CaseModel,
    LowFrequency,
    PositiveDynamicPressure,
    RequiredGainMargin,
)
from servoelastic.vehicle import MarginRequirement, Requirements


class MarginSection(CaseModel):
    """A required gain margin (dB) and phase margin (deg)."""

    gain_margin_db: RequiredGainMargin  # dB, <= MAX_REQUIRED_GAIN_MARGIN_DB
    phase_margin_deg: Annotated[float, Field(ge=0.0, le=180.0, allow_inf_nan=False)]

    def to_requirement(self) -> MarginRequirement:
        return MarginRequirement(self.gain_margin_db, self.phase_margin_deg)


class RequirementsSection(CaseModel):
    """``[requirements]``; margins default to the MIL-F-9490D table (see margins docs).

    ``operating_dynamic_pressure`` defaults to the flight's own ``rho u^2 / 2`` (Pa) when
    ``[flight]`` gives an altitude.
    """

    operating_dynamic_pressure: PositiveDynamicPressure | None = None
    limit_dynamic_pressure: PositiveDynamicPressure
    operating_rigid: MarginSection | None = None
    operating_aeroelastic: MarginSection | None = None
    limit_rigid: MarginSection | None = None
    limit_aeroelastic: MarginSection | None = None
    low_frequency_hz: LowFrequency = 0.06  # Hz, <= MAX_LOW_FREQUENCY_HZ (case/base.py)
    stability_factor_on_limit_dynamic_pressure: Annotated[
        float, Field(ge=1.0, allow_inf_nan=False)
    ] = 1.3225
    # the ultimate factor on the response's peak bending moments (NASA-STD-5001: 1.4)
    load_factor_of_safety: Annotated[float, Field(ge=1.0, le=10.0, allow_inf_nan=False)] = 1.4
    # 1/s: the largest allowed rate of exceeding [response.turbulence] bending_moment_level
    turbulence_exceedance_rate: Annotated[float, Field(gt=0.0, allow_inf_nan=False)] | None = None

    @model_validator(mode="after")
    def _ordered(self) -> RequirementsSection:
        operating = self.operating_dynamic_pressure
        if operating is not None and self.limit_dynamic_pressure < operating:
            raise ValueError(
                f"requirements.limit_dynamic_pressure = {self.limit_dynamic_pressure!r} Pa is "
                f"below operating_dynamic_pressure = {self.operating_dynamic_pressure!r} Pa"
            )
        return self

    def to_requirements(self, default_operating: float | None = None) -> Requirements:
        """The core's :class:`~servoelastic.vehicle.Requirements` (defaults filled in).

        ``default_operating`` (Pa) is the flight's dynamic pressure, used when the section
        gives no ``operating_dynamic_pressure`` (:func:`check_operating_point` makes sure
        one of the two exists).
        """
        operating = self.operating_dynamic_pressure
        if operating is None:
            assert default_operating is not None  # check_operating_point
            operating = default_operating
        base = Requirements(operating, self.limit_dynamic_pressure)
        overrides = {
            name: getattr(self, name).to_requirement()
            for name in (
                "operating_rigid",
                "operating_aeroelastic",
                "limit_rigid",
                "limit_aeroelastic",
            )
            if getattr(self, name) is not None
        }
        from dataclasses import replace

        return replace(
            base,
            low_frequency_hz=self.low_frequency_hz,
            stability_factor_on_limit_dynamic_pressure=self.stability_factor_on_limit_dynamic_pressure,
            load_factor_of_safety=self.load_factor_of_safety,
            turbulence_exceedance_rate=self.turbulence_exceedance_rate,
            **overrides,
        )
