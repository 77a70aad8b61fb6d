"""The ``mismatch:`` section: the controller's copy of the aircraft differs from the plant.

The plant always flies the aircraft's own coefficient file; with this section the
controller is built from scaled parameters (mass, inertia, any Table 1 aerodynamic
coefficient), the scale factors given here. Off (absent) by default.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, field_validator

from ptetc_fdm.aircraft.params import AERO_COEFFICIENTS, AircraftParams, scaled


def _factor(value):
    """A number; a quoted one ('1.1') too, as everywhere in a scenario; a boolean is none."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            pass
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"expected a number, got {value!r}")
    return value


Factor = Annotated[float, BeforeValidator(_factor), Field(gt=0.0, le=1e3)]


class Mismatch(BaseModel):
    """Scale factors of the controller's model against the true aircraft (1: exact)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    mass: Factor = Field(default=1.0, description="controller's mass / the aircraft's, 1", examples=[1.1])
    inertia: Factor = Field(default=1.0, description="controller's Jx, Jy, Jz, Jxz / the aircraft's, 1",
                            examples=[0.8])
    coefficients: dict[str, Factor] = Field(
        default={}, description="per aerodynamic coefficient of the table (CD0, Cm_de, ...): controller's "
        "value / the aircraft's, 1", examples=[{"CD0": 1.2, "Cm_de": 0.7}])

    @field_validator("coefficients")
    @classmethod
    def _known(cls, factors: dict) -> dict:
        unknown = sorted(set(factors) - set(AERO_COEFFICIENTS))
        if unknown:
            raise ValueError(f"unknown coefficient {unknown[0]!r}; one of {', '.join(AERO_COEFFICIENTS)}")
        return factors

    def controller_params(self, params: AircraftParams) -> AircraftParams:
        """The controller's copy of ``params``: every factor applied."""
        return scaled(params, mass=self.mass, inertia=self.inertia, coefficients=self.coefficients)
