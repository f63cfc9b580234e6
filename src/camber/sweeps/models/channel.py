"""The ``channel`` sweep model: the steady self-channelised flow between levées (camber.channel).

Each case is one run of the contract's ``channel`` model (:mod:`camber.models.channel`: a
:class:`camber.channel.problem.ChannelProblem` of a material by name or file, slope, mass flux,
N2, lateral factor). A slope or flux for which no steady channel exists is a failed case with
the channel's own error message; an N2 or material the model cannot use is refused before
anything runs.

Results per case (scalars, SI): the scalars of the channel's Dataset — ``width`` W, ``depth``
(centre line), ``flat_width``, ``flat_depth`` (N2 = 0), ``height_exponent`` λ (Bagnold),
``lateral_viscosity`` ν_z — plus ``max_depth_averaged_velocity``, ``max_surface_velocity``,
``surface_deflection`` (centre depth minus the smallest positive depth of H(z), Eq. 21),
``newton_iterations`` and ``newton_residual``.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from camber.models.channel import MODEL as CONTRACT
from camber.models.channel import ChannelInputs as ChannelCase
from camber.sweeps.registry import SweepModel

__all__ = ["ChannelCase", "results", "MODEL"]

_INPUTS = ("mass_flux", "slope", "second_normal_stress_difference")


def results(run, solution) -> xr.Dataset:
    """The scalar results of one channel."""
    full = solution.to_dataset()
    scalars = [name for name, v in full.data_vars.items() if v.ndim == 0 and name not in _INPUTS]
    ds = full[scalars].reset_coords(drop=True)
    ds.attrs = {}
    H = full["surface_height"].values
    ds["max_depth_averaged_velocity"] = ((), float(full["depth_averaged_velocity"].max()), {
        "units": "m s-1", "long_name": "max depth-averaged velocity"})
    ds["max_surface_velocity"] = ((), float(full["surface_velocity"].max()), {
        "units": "m s-1", "long_name": "max surface velocity U = ubar/F0"})
    ds["surface_deflection"] = ((), float(full["depth"]) - float(np.min(H[H > 0])), {
        "units": "m", "long_name": "centre depth minus smallest positive H(z)",
        "equation": "Eq. 21"})
    ds["newton_iterations"] = ((), float(full.attrs["newton_iterations"]), {
        "units": "1", "long_name": "Newton iterations (final solve)"})
    ds["newton_residual"] = ((), float(full.attrs["newton_residual"]), {
        "units": "1", "long_name": "final max |scaled residual|"})
    return ds


#: an N2, material or flux sign the channel cannot use refuses the spec (in [base] or swept)
MODEL = SweepModel.from_model(CONTRACT, results)
