"""The laboratory channel problem: validated input (pydantic, units by pint) and the Problem.

Input keys (TOML table or keyword arguments; quantities as strings with units)::

    flux = "218 g/s"            # mass flux Q
    slope = "32 deg"            # θ
    material = "sand"           # a shipped name or a camber-material/1 file
    model = "erodible"          # erodible (flow on the erodible layer) | levee (Rocha et al.)
    n2 = "material"             # "material": N2(I_θ) of the material file; or a number <= 0
    erodible_layer = "h_stop"   # "h_stop": h_stop(θ) of the material's flow rule; or "4.5 mm"
    nodes = 200                 # collocation nodes on the half channel (>= 8)
    margin = 0.25               # width of the static margin shown each side, as a fraction of W

Every bad value raises :class:`camber.errors.InputError` naming the field.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, ValidationError, field_validator

from camber.channel.problem import ChannelProblem, inertial_number_of_slope
from camber.errors import InputError
from camber.materials import Material, load_material
from camber.models.contract import input_error, integer_at_least
from camber.units import parse_quantity

__all__ = ["LaboratoryInput", "LaboratoryProblem", "build_problem", "laboratory_problem"]


class LaboratoryInput(BaseModel):
    """The user's input, validated (extra keys are refused)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    flux: str
    slope: str = "32 deg"
    material: str = "sand"
    model: Literal["erodible", "levee"] = "erodible"
    n2: float | Literal["material"] = "material"
    erodible_layer: str = "h_stop"
    nodes: Annotated[int, integer_at_least(8)] = 200
    margin: float = 0.25

    @field_validator("margin")
    @classmethod
    def _margin(cls, v):
        if not (np.isfinite(v) and 0 <= v <= 5):
            raise ValueError("a number in [0, 5]")
        return v

    @field_validator("n2")
    @classmethod
    def _n2(cls, v):
        if v != "material" and not (np.isfinite(v) and v <= 0):
            raise ValueError("'material' or a number <= 0 (N2 > 0 makes H unbounded "
                             "where the flow stops)")
        return v


@dataclass(frozen=True)
class LaboratoryProblem:
    """A laboratory channel in SI units, ready for :func:`camber.laboratory.solution.solve`.

    Attributes
    ----------
    channel
        The depth-averaged levée-channel problem (:class:`camber.channel.problem.ChannelProblem`:
        material, slope θ (rad), mass flux Q (kg/s), N2).
    model
        ``"erodible"`` or ``"levee"`` (docs/laboratory_channel.md §3).
    erodible_layer
        H_s (m): the static layer under the flow (``"erodible"``; 0 for ``"levee"``).
    nodes
        Collocation nodes on the half channel.
    margin
        Static margin drawn each side, as a fraction of W (output only).
    n2_source
        Where N2 came from (``"material N2(I_theta), I_theta = ..."`` or ``"user"``).
    material_file
        The material as given: a shipped name or a ``camber-material/1`` file.
    """

    channel: ChannelProblem
    model: str
    erodible_layer: float
    nodes: int
    margin: float
    n2_source: str
    material_file: str = ""

    @property
    def material(self) -> Material:
        return self.channel.material


def build_problem(data: dict | LaboratoryInput | None = None, **kwargs) -> LaboratoryProblem:
    """Validate the input and build the :class:`LaboratoryProblem`.

    Raises
    ------
    InputError
        Naming the first bad field.
    """
    if isinstance(data, LaboratoryInput):
        inp = data
    else:
        try:
            inp = LaboratoryInput(**{**(data or {}), **kwargs})
        except ValidationError as exc:
            raise input_error(exc) from None
    material = load_material(inp.material)
    flux = parse_quantity(inp.flux, "flux", "kg/s", "a mass flux, e.g. 218 g/s")
    slope = parse_quantity(inp.slope, "slope", "radian", "an angle, e.g. 32 deg")
    material.require_flow_rule("laboratory channel").check_slope(slope)
    channel = ChannelProblem(material=material, slope=slope, mass_flux=flux,
                             second_normal_stress_difference=None if inp.n2 == "material"
                             else float(inp.n2))
    if inp.model == "levee" or inp.erodible_layer == "h_stop":
        hs = None
    else:
        hs = parse_quantity(inp.erodible_layer, "erodible_layer", "m", "a depth, e.g. 4.5 mm")
        if not hs >= 0:
            raise InputError("erodible_layer", inp.erodible_layer, ">= 0")
    return laboratory_problem(channel, inp.model, hs, inp.nodes, inp.margin,
                              n2_given=inp.n2 != "material", material_file=inp.material)


def laboratory_problem(channel: ChannelProblem, model: str = "erodible",
                       erodible_layer: float | None = None, nodes: int = 200,
                       margin: float = 0.25, n2_given: bool = False,
                       material_file: str = "") -> LaboratoryProblem:
    """The :class:`LaboratoryProblem` of a checked channel problem (``camber channel
    --margins erodible`` builds it so).

    ``erodible_layer`` None: H_s = h_stop(θ) of the material's flow rule for ``"erodible"``,
    0 for ``"levee"``. ``n2_given``: the channel's N2 was the user's (else the material's).
    """
    material, slope = channel.material, channel.slope
    n2 = channel.second_normal_stress_difference
    source = "user" if n2_given else (
        f"material N2(I_theta) = {n2:.4g} at I_theta = "
        f"{inertial_number_of_slope(material, slope):.4g}")
    if model == "levee":
        hs = 0.0
    elif erodible_layer is None:
        hs = float(material.flow_rule.h_stop(slope))
    else:
        hs = float(erodible_layer)
    return LaboratoryProblem(channel=channel, model=model, erodible_layer=hs, nodes=nodes,
                             margin=margin, n2_source=source, material_file=material_file)
