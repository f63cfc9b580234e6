"""The material file ``camber-material/1``: reader, validator and writer (docs/material_format.md).

One TOML file per material: ``[grains]``, ``[friction]``, ``[volume_fraction]``, optionally
``[first_normal_stress_difference]``, ``[second_normal_stress_difference]`` (absent: 0, the μ(I)
law), ``[flow_rule]``, ``[hysteresis]`` and ``[calibration]``. Each parameter is a table
``{value, provenance, tag, reference, stderr, interval}``. Everything is checked here, once:
unknown keys, missing keys, units of the wrong dimension, and the domain of every parameter; a
refusal is an :class:`camber.errors.InputError` naming the file, the field as written
(``friction.mu_s``), the value as written and what is allowed.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from camber.errors import InputError
from camber.materials.material import Material, Source
from camber.rheology.coefficients import check_second_normal_stress_difference, law_range
from camber.units import parse_quantity

__all__ = ["FORMAT", "read_material", "material_from_mapping"]

FORMAT = "camber-material/1"

_NAME = re.compile(r"^[a-z0-9][a-z0-9-]*$")
_PROVENANCE = ("sourced", "measured", "derived", "assumed")
_TAGS = ("S1", "S2", "R", "D")
_PARAMETER_KEYS = {"value", "provenance", "tag", "reference", "stderr", "interval"}
_TOP = {"format", "name", "summary", "grains", "friction", "volume_fraction",
        "first_normal_stress_difference", "second_normal_stress_difference", "flow_rule",
        "hysteresis", "calibration"}
#: coefficient-law forms of phi(I), N1(I), N2(I): law -> parameter keys (in covariance order)
LAWS = {"constant": ("value",), "linear": ("a", "b"), "saturating": ("c_0", "c_inf", "i_c")}
#: friction-law forms: law -> parameter keys
FRICTION_LAWS = {"jop-forterre-pouliquen": ("mu_s", "mu_2", "i_0"), "constant": ("value",)}
#: source names of the coefficient laws' parameters (the names outputs list)
_SHORT = {"volume_fraction": "phi", "first_normal_stress_difference": "n1",
          "second_normal_stress_difference": "n2"}
#: [flow_rule] and [hysteresis] keys: key -> (source name, SI unit or "" for dimensionless)
_FLOW_RULE = {"static_angle": ("zeta1", "radian"), "limiting_angle": ("zeta2", "radian"),
              "beta": ("beta", ""), "length": ("L", "m"), "gamma": ("Gamma", "")}
_HYSTERESIS = {"start_angle": ("zeta3", "radian"), "intermediate_froude_number": ("beta_star", ""),
               "friction_exponent": ("kappa", "")}


class _Reader:
    """Reads one parsed TOML mapping; ``where`` (the file name) goes into every error."""

    def __init__(self, where: str):
        self.where = where
        self.sources: dict[str, Source] = {}

    def fail(self, field: str, value: Any, allowed: str) -> InputError:
        return InputError(field, value, allowed, self.where)

    def table(self, data: dict, key: str, required: bool = True) -> dict | None:
        if key not in data:
            if required:
                raise self.fail(key, None, "a table (required)")
            return None
        if not isinstance(data[key], dict):
            raise self.fail(key, data[key], "a table")
        return data[key]

    def keys(self, table: dict, prefix: str, allowed: set | tuple, required=()) -> None:
        for key in table:
            if key not in allowed:
                raise self.fail(f"{prefix}{key}", table[key],
                                f"no such key (allowed: {', '.join(sorted(allowed))})")
        for key in required:
            if key not in table:
                raise self.fail(f"{prefix}{key}", None, "a value (required key)")

    def parameter(self, table: dict, key: str, prefix: str, unit: str, source: str,
                  angle_as_tangent: bool = False) -> float:
        """One parameter table -> its SI value; its :class:`Source` is recorded as ``source``."""
        field = f"{prefix}{key}"
        entry = table.get(key)
        if entry is None:
            raise self.fail(field, None, "a value (required key)")
        if not isinstance(entry, dict):
            raise self.fail(field, entry,
                            "a table {value = ..., provenance = ..., reference = ...}")
        self.keys(entry, f"{field}.", _PARAMETER_KEYS, ("value", "provenance", "reference"))
        provenance = entry["provenance"]
        if provenance not in _PROVENANCE:
            raise self.fail(f"{field}.provenance", provenance, "one of " + ", ".join(_PROVENANCE))
        tag = entry.get("tag")
        if provenance == "sourced" and tag is None:
            raise self.fail(f"{field}.tag", None, "a tag (S1, S2, R or D) with provenance = "
                            "'sourced'")
        if tag is not None and tag not in _TAGS:
            raise self.fail(f"{field}.tag", tag, "one of " + ", ".join(_TAGS))
        reference = entry["reference"]
        if not isinstance(reference, str) or not reference.strip():
            raise self.fail(f"{field}.reference", reference, "a non-empty string")
        raw = entry["value"]
        value, shown = self.value(raw, field, unit, angle_as_tangent)
        stderr = entry.get("stderr")
        if stderr is not None:
            stderr, _ = self.value(stderr, f"{field}.stderr", unit, False)
            if not stderr >= 0:
                raise self.fail(f"{field}.stderr", entry["stderr"], ">= 0")
        interval = entry.get("interval")
        if interval is not None:
            if not (isinstance(interval, list) and len(interval) == 2):
                raise self.fail(f"{field}.interval", interval, "[low, high]")
            interval = tuple(self.value(v, f"{field}.interval", unit, angle_as_tangent)[0]
                             for v in interval)
            if not interval[0] <= interval[1]:
                raise self.fail(f"{field}.interval", entry["interval"], "low <= high")
        if provenance == "assumed":
            label = "[assumed]"
        elif provenance == "measured" and tag is None:
            label = "[measured]"
        else:
            label = f"[{tag or 'D'}]"
        self.sources[source] = Source(source, shown, label, reference.strip(), provenance,
                                      stderr, interval)
        return value

    def value(self, raw: Any, field: str, unit: str, angle_as_tangent: bool
              ) -> tuple[float, str]:
        """(SI value, value as written) of a number or a quantity string."""
        if isinstance(raw, bool) or not isinstance(raw, int | float | str):
            raise self.fail(field, raw, "a number or a quantity string with units")
        if angle_as_tangent and isinstance(raw, str) and not _dimensionless(raw):
            angle = parse_quantity(raw, field, "radian",
                                   "a number, or a friction angle with its unit (e.g. '20.9 deg')",
                                   self.where, exact=True)
            return float(np.tan(angle)), f"tan {raw.strip()}"
        if unit:
            if not isinstance(raw, str):
                raise self.fail(field, raw, f"a quantity string with units convertible to "
                                f"{unit} (a bare number is ambiguous)")
            return parse_quantity(raw, field, unit, f"a quantity convertible to {unit}",
                                  self.where, exact=True), raw.strip()
        if isinstance(raw, str):
            return parse_quantity(raw, field, "", "a dimensionless number", self.where,
                                  require_units=False, exact=True), raw.strip()
        if not math.isfinite(raw):
            raise self.fail(field, raw, "a finite number")
        return float(raw), f"{raw:g}"

    def law(self, data: dict, key: str, required: bool):
        """A coefficient law of phi(I), N1(I) or N2(I) (None if absent and not required)."""
        from camber.rheology.coefficients import Constant, LinearInI, Saturating

        table = self.table(data, key, required)
        if table is None:
            return None
        form = table.get("law")
        if not isinstance(form, str) or form not in LAWS:
            raise self.fail(f"{key}.law", form, "one of " + ", ".join(LAWS))
        names = LAWS[form]
        self.keys(table, f"{key}.", {"law", "covariance", *names}, names)
        short = _SHORT[key]
        values = [self.parameter(table, n, f"{key}.", "",
                                 short if form == "constant" else f"{short}.{n}") for n in names]
        self.covariance(table, key, len(names))
        try:
            return {"constant": Constant, "linear": LinearInI, "saturating": Saturating}[form](
                *values)
        except InputError as exc:
            raise self.fail(f"{key}.{exc.field}", exc.value, exc.allowed) from None

    def covariance(self, table: dict, key: str, n: int) -> None:
        cov = table.get("covariance")
        if cov is None:
            return
        try:
            matrix = np.array(cov, dtype=float)
        except (TypeError, ValueError):
            raise self.fail(f"{key}.covariance", cov, f"a {n} x {n} list of lists") from None
        if matrix.shape != (n, n) or not np.all(np.isfinite(matrix)):
            raise self.fail(f"{key}.covariance", cov, f"a {n} x {n} list of finite numbers")
        if not np.allclose(matrix, matrix.T) or np.min(np.linalg.eigvalsh(matrix)) < \
                -1e-12 * max(1.0, float(np.max(np.abs(matrix)))):
            raise self.fail(f"{key}.covariance", cov, "a symmetric positive semi-definite matrix")


def _dimensionless(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def material_from_mapping(data: dict, where: str = "<material>") -> Material:
    """Build and check a :class:`Material` from a parsed ``camber-material/1`` mapping."""
    from camber.flow_rules.flow_rule import FlowRule
    from camber.rheology.coefficients import Constant, MuI

    r = _Reader(where)
    if not isinstance(data, dict):
        raise r.fail("material", data, "a TOML table")
    r.keys(data, "", _TOP, ("format", "name", "grains", "friction", "volume_fraction"))
    if data["format"] != FORMAT:
        raise r.fail("format", data["format"], repr(FORMAT))
    name = data["name"]
    if not (isinstance(name, str) and _NAME.match(name)):
        raise r.fail("name", name, "lower-case letters, digits and '-'")
    summary = data.get("summary", "")
    if not isinstance(summary, str):
        raise r.fail("summary", summary, "a string")

    friction = r.table(data, "friction")
    form = friction.get("law")
    if not isinstance(form, str) or form not in FRICTION_LAWS:
        raise r.fail("friction.law", form, "one of " + ", ".join(FRICTION_LAWS))
    names = FRICTION_LAWS[form]
    r.keys(friction, "friction.", {"law", "covariance", *names}, names)
    if form == "constant":
        mu = r.parameter(friction, "value", "friction.", "", "mu", angle_as_tangent=True)
        if not mu >= 0:
            raise r.fail("friction.value", friction["value"]["value"], "mu >= 0")
        friction_law = Constant(mu)
    else:
        mu_s, mu_2 = (r.parameter(friction, k, "friction.", "", k, angle_as_tangent=True)
                      for k in ("mu_s", "mu_2"))
        i_0 = r.parameter(friction, "i_0", "friction.", "", "i_0")
        if not mu_s >= 0:
            raise r.fail("friction.mu_s", friction["mu_s"]["value"], "mu_s >= 0")
        if not mu_2 > mu_s:
            raise r.fail("friction.mu_2", friction["mu_2"]["value"], f"mu_2 > mu_s = {mu_s:.6g}")
        if not i_0 > 0:
            raise r.fail("friction.i_0", friction["i_0"]["value"], "i_0 > 0")
        friction_law = MuI(mu_s, mu_2, i_0)
    r.covariance(friction, "friction", len(names))

    grains = r.table(data, "grains")
    r.keys(grains, "grains.", {"diameter", "density"}, ("diameter", "density"))
    diameter = r.parameter(grains, "diameter", "grains.", "m", "d")
    if not diameter > 0:
        raise r.fail("grains.diameter", grains["diameter"]["value"], "d > 0")

    phi = r.law(data, "volume_fraction", True)
    low_high = law_range(phi)
    if not (0 < low_high[0] and low_high[1] < 1):
        raise r.fail("volume_fraction", _shown(data["volume_fraction"]),
                     f"0 < phi(I) < 1 on 0 <= I <= 1 (it spans [{low_high[0]:.6g}, "
                     f"{low_high[1]:.6g}])")
    density = r.parameter(grains, "density", "grains.", "kg/m^3", "rho_s")
    if not density > 0:
        raise r.fail("grains.density", grains["density"]["value"], "rho_s > 0")

    rule = None
    table = r.table(data, "flow_rule", required=False)
    if table is not None:
        r.keys(table, "flow_rule.", set(_FLOW_RULE), tuple(_FLOW_RULE))
        values = {k: r.parameter(table, k, "flow_rule.", unit, short)
                  for k, (short, unit) in _FLOW_RULE.items()}
        try:
            rule = FlowRule(**values)
        except InputError as exc:
            raise r.fail(f"flow_rule.{exc.field}", exc.value, exc.allowed) from None

    hysteresis = {"start_angle": None, "intermediate_froude_number": None,
                  "friction_exponent": None}
    table = r.table(data, "hysteresis", required=False)
    if table is not None:
        if rule is None:
            raise r.fail("hysteresis", "...", "a [flow_rule] table too (the hysteretic friction "
                         "extends the flow rule)")
        r.keys(table, "hysteresis.", set(_HYSTERESIS), tuple(_HYSTERESIS))
        hysteresis = {k: r.parameter(table, k, "hysteresis.", unit, short)
                      for k, (short, unit) in _HYSTERESIS.items()}

    n1 = r.law(data, "first_normal_stress_difference", False)
    n2 = r.law(data, "second_normal_stress_difference", False)
    if n2 is not None:
        try:
            check_second_normal_stress_difference(n2, "second_normal_stress_difference")
        except InputError as exc:
            raise r.fail("second_normal_stress_difference",
                         _shown(data["second_normal_stress_difference"]), exc.allowed) from None

    calibration = data.get("calibration", {})
    if not isinstance(calibration, dict) or not all(
            isinstance(v, str | int | float) and not isinstance(v, bool)
            for v in calibration.values()):
        raise r.fail("calibration", calibration, "a table of strings and numbers")

    order = ("mu_s", "mu_2", "i_0", "mu", "d", "phi", "phi.a", "phi.b", "phi.c_0", "phi.c_inf",
             "phi.i_c", "rho_s", "zeta1", "zeta2", "beta", "L", "Gamma", "zeta3", "beta_star",
             "kappa")
    sources = tuple(r.sources[k] for k in order if k in r.sources) + tuple(
        s for k, s in r.sources.items() if k not in order)
    try:
        return Material(
            name=name, friction=friction_law, grain_diameter=diameter,
            volume_fraction=phi.value_ if isinstance(phi, Constant) else phi,
            grain_density=density, flow_rule=rule, sources=sources,
            first_normal_stress_difference=0.0 if n1 is None else n1,
            second_normal_stress_difference=0.0 if n2 is None else n2,
            summary=summary, calibration=tuple((str(k), str(v)) for k, v in calibration.items()),
            **hysteresis)
    except InputError as exc:  # the hysteresis constants (checked by HystereticFriction)
        key = {"exponent": "friction_exponent"}.get(exc.field, exc.field)
        prefix = "hysteresis." if key in _HYSTERESIS else ""
        raise r.fail(f"{prefix}{key}", exc.value, exc.allowed) from None


def _shown(table: dict) -> Any:
    """A law table as written, for error messages: its law and parameter values."""
    return {k: (v.get("value") if isinstance(v, dict) else v) for k, v in table.items()
            if k != "covariance"}


def read_material(path: str | Path) -> Material:
    """Read and check a ``camber-material/1`` file (InputError naming the file and the field)."""
    from camber.io.text import read_toml_file

    data, _ = read_toml_file(path, "material", "camber-material/1 TOML file")
    return material_from_mapping(data, Path(path).name)
