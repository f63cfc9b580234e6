"""A solved secondary flow as an xarray Dataset with CF-style attributes (units, long names, the
paper's equation each variable comes from). SI units throughout; dimensions ``s`` (depth
coordinate, 0 at the surface), ``z`` (cross-slope, m) and ``eddy``.
"""

from __future__ import annotations

import datetime as _dt
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from camber import __version__, citation

if TYPE_CHECKING:  # pragma: no cover
    from camber.thin_layer.secondary_flow import SecondaryFlowResult

__all__ = ["secondary_flow_dataset"]


def _var(dims, data, units, long_name, equation, **extra) -> tuple:
    attrs = {"units": units, "long_name": long_name, "equation": equation}
    attrs.update(extra)
    return (dims, np.asarray(data, dtype=float), attrs)


def secondary_flow_dataset(result: SecondaryFlowResult, attrs: dict[str, Any]) -> xr.Dataset:
    """Build the Dataset of ``result``; ``attrs`` are added to (and override) the global ones."""
    flow = result.flow
    eddies = result.eddies
    sz = ("s", "z")
    surface_velocity = flow.surface_velocity.describe()
    data_vars = {
        "U": _var(("z",), result.U, "m s-1", "down-slope surface velocity U(z)",
                  "input; " + surface_velocity["differentiation"]),
        "U_z": _var(("z",), result.U_z, "s-1", "cross-slope derivative of U", "dU/dz"),
        "H": _var(("z",), result.H, "m", "flow depth (surface height above the bed) H(z)",
                  "Eq. 21: H = H0 (U/U0)^lambda" if flow.height is None else "input"),
        "H_z": _var(("z",), result.H_z, "1", "cross-slope slope of the surface dH/dz",
                    "Eq. 20: H_z/H = lambda U_z/U" if flow.height is None else "input"),
        "u": _var(sz, result.u, "m s-1", "down-slope velocity u = U(z) f(s)", "Eq. 18"),
        "w": _var(sz, result.w, "m s-1", "cross-slope velocity w",
                  "Eq. 19 (closed form)" if result.method == "closed_form"
                  else "Eq. 15 by quadrature in s"),
        "v": _var(sz, result.v, "m s-1", "bed-normal velocity v",
                  "v = -dpsi/dz (continuity dv/dy = -dw/dz, v = 0 on the bed)"),
        "psi": _var(sz, result.psi, "m2 s-1", "stream function of the secondary flow",
                    "psi = integral_0^y w dy'; w = dpsi/dy, v = -dpsi/dz"),
        "surface_cross_velocity": _var(
            ("z",), result.surface_cross_velocity, "m s-1", "cross-slope velocity at the surface",
            "Eq. 22: mu w|s=0 = -(1 - N2) U H_z - N2 F0 d(UH)/dz"),
        "net_cross_flux": _var(("z",), result.net_cross_flux, "m2 s-1",
                               "net cross-slope volume flux integral_0^H w dy",
                               "Eq. 17 (zero when H follows Eq. 21)",
                               method=result.psi_method),
        "eddy_z": _var(("eddy",), [e.z for e in eddies], "m",
                       "cross-slope position of the eddy centre", "extremum of psi"),
        "eddy_y": _var(("eddy",), [e.y for e in eddies], "m",
                       "height of the eddy centre above the bed", "extremum of psi"),
        "eddy_s": _var(("eddy",), [e.s for e in eddies], "1",
                       "depth coordinate of the eddy centre", "extremum of psi"),
        "eddy_stream_function": _var(("eddy",), [e.stream_function for e in eddies], "m2 s-1",
                                     "stream function at the eddy centre (recirculating flux)",
                                     "psi at the extremum"),
        "eddy_circulation": _var(("eddy",), [e.circulation for e in eddies], "m2 s-1",
                                 "circulation of the eddy about the down-slope axis",
                                 "Gamma = integral of (dw/dy - dv/dz) over the eddy (Stokes)"),
        "eddy_z_start": _var(("eddy",), [e.z_start for e in eddies], "m",
                             "cross-slope start of the eddy", "sign change of psi"),
        "eddy_z_end": _var(("eddy",), [e.z_end for e in eddies], "m",
                           "cross-slope end of the eddy", "sign change of psi"),
    }
    ds = xr.Dataset(
        data_vars,
        coords={
            "s": ("s", result.s, {"units": "1", "long_name": "depth coordinate s = 1 - y/H "
                                  "(0 at the free surface, 1 on the bed)"}),
            "z": ("z", result.z, {"units": "m", "long_name": "cross-slope position",
                                  "axis": "X"}),
            "y": (sz, result.y, {"units": "m", "long_name": "height above the bed y = H (1 - s)",
                                 "positive": "up"}),
        },
    )
    ds["eddy_closed"] = ("eddy", np.array([e.closed for e in eddies], dtype=np.int8),
                         {"long_name": "eddy closed inside the domain (1) or cut by its edge (0)",
                          "units": "1", "flag_values": np.array([0, 1], dtype=np.int8),
                          "flag_meanings": "cut closed"})
    shape = flow.profile
    global_attrs = {
        "Conventions": "CF-1.10",
        "title": "thin-layer secondary flow and lateral eddies (camber predict)",
        "institution": "camber",
        "source": f"camber {__version__}, camber.thin_layer.SecondaryFlow",
        "references": f"{citation.SHORT}, Eq. 15-22",
        "history": f"{_dt.datetime.now(_dt.UTC).strftime('%Y-%m-%dT%H:%M:%SZ')} "
                   f"camber {__version__}",
        "conventions_camber": "x down-slope, y bed-normal (up), z cross-slope; s = 1 - y/H",
        "N2": float(flow.n2),
        "height_exponent_lambda": float(result.height_exponent),
        "friction_mu": float(result.mu),
        "friction_mu_source": ("given" if flow.friction is not None
                               else "leading order mu = (1 - N2) tan(theta)"),
        "slope_rad": float(flow.slope) if flow.slope is not None else None,
        "profile": shape.describe(),
        "profile_alpha": float(shape.alpha) if shape.alpha is not None else None,
        "profile_F0": float(shape.f0),
        "profile_m": float(shape.m),
        "method_w": result.method,
        "grid_n_s": int(result.s.size),
        "grid_n_z": int(result.z.size),
        "grid_declared_order": float(result.grid.declared_order),
        "z_reference_m": float(result.z_reference),
        "H0_m": float(result.H0),
        "U0_m_per_s": float(result.U0),
        "height_source": ("Eq. 21 with H = H0 at z_reference" if flow.height is None
                          else "given H(z)"),
    }
    for key, value in surface_velocity.items():
        global_attrs[f"surface_velocity_{key}"] = value
    global_attrs.update(attrs)
    ds.attrs = {k: v for k, v in global_attrs.items() if v is not None}
    return ds
