"""The sweep specification (TOML): a model, its base configuration and the swept parameters.

.. code-block:: toml

    model = "thin-layer"               # a name in camber.sweeps.MODELS, or "package.module:ATTR"
    description = "lambda and the surface deflection over slope and N2"

    [base]                             # one case's configuration; every field the model knows
    alpha = 1.0
    surface_velocity = "0.2 m/s"

    [sweep]                            # each entry is one dimension of the results (outer product)
    slope = {from = "28deg", to = "34deg", steps = 13}   # linspace in the unit of `from`
    n2 = [-0.05, -0.1, -0.2]                             # a list of values
    # flux = {from = "31 g/s", to = "218 g/s", steps = 6, scale = "log"}   # geomspace

    [zip.run]                          # a zipped group: one dimension "run", values taken together
    flux = ["31 g/s", "75 g/s", "218 g/s"]
    depth = ["5 mm", "7 mm", "9 mm"]

Dimensions are the ``[sweep]`` entries in file order, then the ``[zip.NAME]`` groups in file order;
the cases are their outer product. A swept value replaces the base value. Nested configuration
fields are written with dots (``"geometry.width" = [...]`` or ``geometry.width = [...]``).
Every case is validated before anything runs, by the model's configuration class and by the
model's check (which builds the case's problem, e.g. its material and N2, without solving it): a
value outside what the model can use refuses the whole spec, wherever it is written. The error
names the field as it is written in the spec, a swept value with its position in its list
(``sweep.n2[3]``, ``base.alpha``, ``zip.run.flux[1]``), the value as written (``'-75 g/s'``, not
its SI value) and the spec file. Only what solving alone finds (a solver that does not converge, a
slope without a steady channel) is a failed case.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ValidationError

from camber import __version__
from camber.errors import InputError
from camber.models.contract import allowed_text
from camber.sweeps.quantities import QuantityUnit, to_quantity, to_si, units
from camber.sweeps.registry import CaseConfig, SweepModel, get_model

__all__ = ["Axis", "Case", "SweepSpec", "load_spec", "parse_spec", "case_identity"]

#: the most cases one sweep may have: each is validated and held in memory (its configuration,
#: a few kB) before anything runs, and its result is one file in RESULTS/cases
MAX_CASES = 1_000_000
_TOP_LEVEL = ("model", "description", "base", "sweep", "zip")
_RANGE_KEYS = ("from", "to", "steps", "scale")


@dataclass(frozen=True)
class Coordinate:
    """The values one swept parameter takes along its axis, as written (unit of the first value)."""

    parameter: str
    values: np.ndarray
    units: str | None


@dataclass(frozen=True)
class Axis:
    """One dimension of the sweep: a single parameter, or a zipped group varied together."""

    name: str
    coordinates: tuple[Coordinate, ...]
    points: tuple[dict[str, Any], ...]  # per point: parameter path -> value given to the model
    zipped: bool = False

    def __len__(self) -> int:
        return len(self.points)


@dataclass(frozen=True)
class Case:
    """One case: its position in the results, its validated configuration and its identity."""

    index: tuple[int, ...]
    config: CaseConfig
    case_id: str


def case_identity(model_name: str, config: CaseConfig, version: str = __version__) -> str:
    """The case's identity: SHA-256 of the full configuration (SI values), model and version.

    Floats are written by ``json`` with ``repr`` (shortest round-trip form), so two configurations
    have the same identity exactly when every value is bitwise equal. Fields a schema lists in
    ``IDENTITY_OPTIONAL`` (dotted paths of fields added later, default None) are left out while
    they are None, so that the cases of earlier specs keep their identity.
    """
    dump = config.model_dump(mode="json")
    for path in getattr(type(config), "IDENTITY_OPTIONAL", ()):
        *parents, leaf = path.split(".")
        table = dump
        for key in parents:
            table = table.get(key) if isinstance(table, dict) else None
        if isinstance(table, dict) and table.get(leaf, 0) is None:
            del table[leaf]
    payload = json.dumps({"model": model_name, "camber_version": version,
                          "config": dump},
                         sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(payload.encode()).hexdigest()[:24]


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: the model, the base configuration and the axes."""

    model: SweepModel
    model_name: str
    description: str
    base: dict[str, Any]
    axes: tuple[Axis, ...]
    text: str
    source: str | None = None  # the spec file (named in the errors of the case validation)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(a) for a in self.axes)

    @property
    def size(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))

    def cases(self) -> list[Case]:
        """All cases in C order of the axes (validated; cached after the first call)."""
        cached = self.__dict__.get("_cases")
        if cached is None:
            cached = _build_cases(self)
            object.__setattr__(self, "_cases", cached)
        return cached

    @property
    def sweep_id(self) -> str:
        """Identity of the whole sweep: the ordered case identities and the axes."""
        digest = hashlib.sha256()
        digest.update(json.dumps([[a.name, [c.parameter for c in a.coordinates], len(a)]
                                  for a in self.axes]).encode())
        for case in self.cases():
            digest.update(case.case_id.encode())
        return digest.hexdigest()[:24]


def load_spec(path: str | Path) -> SweepSpec:
    """Read and validate a sweep spec from a TOML file."""
    from camber.io.text import read_text_file

    return parse_spec(read_text_file(path, "SPEC", "TOML file"), where=str(path))


def parse_spec(text: str, where: str | None = None) -> SweepSpec:
    """Validate a sweep spec given as TOML text.

    Examples
    --------
    >>> parse_spec('model = "thin-layer"\\n[sweep]\\nn2 = []')
    Traceback (most recent call last):
    ...
    camber.errors.InputError: sweep.n2: got []; allowed: a non-empty list of values
    """
    from camber.io.text import parse_toml

    raw = parse_toml(text, "SPEC", where or "<text>")
    for key in raw:
        if key not in _TOP_LEVEL:
            raise InputError(key, raw[key], f"one of the top-level keys {list(_TOP_LEVEL)}", where)
    if "model" not in raw or not isinstance(raw["model"], str):
        raise InputError("model", raw.get("model"), "the name of a model (a string)", where)
    model = get_model(raw["model"])
    description = raw.get("description", "")
    if not isinstance(description, str):
        raise InputError("description", description, "a string", where)
    base = raw.get("base", {})
    sweep = raw.get("sweep", {})
    zipped = raw.get("zip", {})
    for name, table in (("base", base), ("sweep", sweep), ("zip", zipped)):
        if not isinstance(table, dict):
            raise InputError(name, table, "a table", where)

    axes: list[Axis] = []
    seen: dict[str, str] = {}
    for path, value in _flatten_sweep(sweep):
        field = f"sweep.{path}"
        _claim(seen, path, field, where)
        kind = _lookup_field(model.config, path, field, where)
        values = _axis_values(value, kind, field, where)
        coordinate = _coordinate(path, values, kind)
        axes.append(Axis(path, (coordinate,), tuple({path: v} for v in values)))
    for group, table in zipped.items():
        field = f"zip.{group}"
        if not isinstance(table, dict) or not table:
            raise InputError(field, table, "a table of parameter = [values] entries", where)
        if group in seen or any(group == a.name for a in axes):
            raise InputError(field, group, "a group name that is not also a swept parameter",
                             where)
        columns = []
        for path, value in _flatten_sweep(table):
            member = f"{field}.{path}"
            _claim(seen, path, member, where)
            kind = _lookup_field(model.config, path, member, where)
            columns.append((path, _axis_values(value, kind, member, where), kind))
        lengths = {len(v) for _, v, _ in columns}
        if len(lengths) != 1:
            raise InputError(field, {p: len(v) for p, v, _ in columns},
                             "lists of one common length (zipped values are taken together)",
                             where)
        coords = tuple(_coordinate(p, v, u) for p, v, u in columns)
        points = tuple({p: v[i] for p, v, _ in columns} for i in range(lengths.pop()))
        axes.append(Axis(group, coords, points, zipped=True))

    spec = SweepSpec(model=model, model_name=raw["model"], description=description,
                     base=base, axes=tuple(axes), text=text, source=where)
    if spec.size > MAX_CASES:
        raise InputError("sweep", " x ".join(f"{a.name} ({len(a)})" for a in axes),
                         f"at most {MAX_CASES} cases in all (this spec has {spec.size}); split "
                         "the study into several sweeps", where)
    spec.cases()  # validate every case now, before anything runs
    return spec


def _claim(seen: dict[str, str], path: str, field: str, where: str | None) -> None:
    if path in seen:
        raise InputError(field, path, f"a parameter swept once (also in {seen[path]})", where)
    seen[path] = field


def _flatten_sweep(table: dict[str, Any], prefix: str = ""):
    """Yield (dotted path, value); a table with a ``from`` key is a range, others nest."""
    for key, value in table.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict) and "from" not in value and "to" not in value \
                and "steps" not in value:
            yield from _flatten_sweep(value, prefix=f"{path}.")
        else:
            yield path, value


@dataclass(frozen=True)
class _FieldKind:
    unit: QuantityUnit | None  # a dimensional float field (camber.sweeps.quantities.quantity)
    text: bool  # the field takes strings (e.g. a model that parses "50 mm" itself)


def _lookup_field(config: type[BaseModel], path: str, field: str, where: str | None
                  ) -> _FieldKind:
    """What kind of field ``path`` is; an error naming ``field`` if the model has no such field."""
    cls: type[BaseModel] = config
    parts = path.split(".")
    for i, part in enumerate(parts):
        fields = cls.model_fields
        if part not in fields:
            known = ".".join(parts[:i]) or "the model"
            raise InputError(field, part, f"a field of {known}: one of {sorted(fields)}", where)
        info = fields[part]
        if i < len(parts) - 1:
            sub = info.annotation
            if not (isinstance(sub, type) and issubclass(sub, BaseModel)):
                raise InputError(field, path, f"{'.'.join(parts[:i + 1])} has no sub-fields",
                                 where)
            cls = sub
    unit = next((m for m in info.metadata if isinstance(m, QuantityUnit)), None)
    text = info.annotation is str or str in typing.get_args(info.annotation)
    return _FieldKind(unit, text)


def _axis_values(value: Any, kind: _FieldKind, field: str, where: str | None) -> list:
    """The list of values of one swept parameter (a list, or a range table)."""
    if isinstance(value, list):
        if not value:
            raise InputError(field, value, "a non-empty list of values", where)
        if len({json.dumps(v, sort_keys=True, default=str) for v in value}) != len(value):
            raise InputError(field, value, "distinct values (a repeated value is a repeated case)",
                             where)
        return list(value)
    if isinstance(value, dict):
        return _range_values(value, kind, field, where)
    raise InputError(field, value, "a list of values, or a range {from = ..., to = ..., steps = N}",
                     where)


def _range_values(table: dict[str, Any], kind: _FieldKind, field: str,
                  where: str | None) -> list:
    """linspace (or geomspace) in the unit of ``from``: quantities for a dimensional field,
    strings such as ``"40.0 millimeter"`` for a field that takes strings, else floats."""
    unit = kind.unit
    for key in table:
        if key not in _RANGE_KEYS:
            raise InputError(f"{field}.{key}", table[key], f"one of {list(_RANGE_KEYS)}", where)
    for key in ("from", "to", "steps"):
        if key not in table:
            raise InputError(f"{field}.{key}", None, "required in a range", where)
    steps = table["steps"]
    if not isinstance(steps, int) or isinstance(steps, bool) or steps < 1:
        raise InputError(f"{field}.steps", steps, "an integer >= 1", where)
    if steps > MAX_CASES:
        raise InputError(f"{field}.steps", steps, f"at most {MAX_CASES} (the cases of a sweep "
                         "are validated and kept in memory before anything runs)", where)
    scale = table.get("scale", "linear")
    if scale not in ("linear", "log"):
        raise InputError(f"{field}.scale", scale, "'linear' or 'log'", where)
    try:
        start, stop = to_quantity(table["from"]), to_quantity(table["to"])
    except ValueError as exc:
        raise InputError(f"{field}.from/to", (table["from"], table["to"]), str(exc), where) \
            from None
    for key, q in (("from", start), ("to", stop)):
        try:
            if unit is not None:
                to_si(q, unit)
            elif not q.unitless and not kind.text:
                raise ValueError(f"a dimensionless number, not {q.units:~}")
        except ValueError as exc:
            raise InputError(f"{field}.{key}", table[key], str(exc), where) from None
    first = float(start.magnitude)
    last = float(stop.to(start.units).magnitude)
    if steps == 1 and first != last:
        raise InputError(f"{field}.steps", steps, "at least 2 when from != to", where)
    if steps > 1 and first == last:
        raise InputError(field, table, "from != to (an empty range) or steps = 1", where)
    if scale == "log":
        if first <= 0 or last <= 0:
            raise InputError(f"{field}.scale", scale, "'log' only for positive from and to",
                             where)
        magnitudes = np.geomspace(first, last, steps)
    else:
        magnitudes = np.linspace(first, last, steps)
    if start.unitless:
        return [float(m) for m in magnitudes]
    if unit is None:  # a field that parses its own quantity strings
        return [f"{float(m)!r} {start.units}" for m in magnitudes]
    return [units().Quantity(float(m), start.units) for m in magnitudes]


def _coordinate(path: str, values: list, kind: _FieldKind) -> Coordinate:
    """Coordinate of one parameter: quantities in the unit of the first value, others as given."""
    if kind.unit is not None or (kind.text and all(isinstance(v, str) for v in values)):
        try:
            quantities = [to_quantity(v) for v in values]
        except ValueError:
            quantities = None  # reported by the case validation, with the field name
        if quantities is not None and not quantities[0].unitless:
            first = quantities[0].units
            try:
                mags = np.array([float(q.to(first).magnitude) for q in quantities])
                return Coordinate(path, mags, format(first, "~"))
            except Exception:  # wrong dimension: reported by the case validation
                pass
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return Coordinate(path, np.array(values, dtype=float), None)
    return Coordinate(path, np.array([v if isinstance(v, str) else json.dumps(v)
                                      for v in values], dtype=object), None)


def _set_path(config: dict[str, Any], path: str, value: Any) -> None:
    parts = path.split(".")
    node = config
    for part in parts[:-1]:
        child = node.get(part)
        if not isinstance(child, dict):
            child = {}
            node[part] = child
        node = child
    node[parts[-1]] = value


def _build_cases(spec: SweepSpec) -> list[Case]:
    cases = []
    for index in itertools.product(*(range(len(a)) for a in spec.axes)):
        raw = copy.deepcopy(spec.base)
        for axis, i in zip(spec.axes, index, strict=True):
            for path, value in axis.points[i].items():
                _set_path(raw, path, value)
        try:
            config = spec.model.config.model_validate(raw)
        except ValidationError as exc:
            raise _input_error(exc, spec, index) from None
        if spec.model.check is not None:
            try:
                spec.model.check(config)
            except InputError as exc:
                written = _as_written(spec, index, exc.field)
                field, value = written if written else (f"base.{exc.field}", exc.value)
                raise InputError(field, value, exc.allowed, _where(spec, index)) from None
        cases.append(Case(index, config, case_identity(spec.model.name, config)))
    return cases


_UNSET = object()


def _as_written(spec: SweepSpec, index: tuple[int, ...], path: str) -> tuple[str, Any] | None:
    """The configuration field ``path`` of case ``index`` as the spec writes it, and its value
    as written: ``("sweep.n2[3]", 1.5)``, ``("zip.run.flux[0]", "31 g/s")``,
    ``("base.mass_flux", "-75 g/s")``; None if the spec does not write it (a default)."""
    for axis, i in zip(spec.axes, index, strict=True):
        if path in axis.points[i]:
            owner = f"zip.{axis.name}.{path}" if axis.zipped else f"sweep.{path}"
            return f"{owner}[{i}]", _written_value(axis.points[i][path])
    node: Any = spec.base
    for part in path.split("."):
        node = node.get(part, _UNSET) if isinstance(node, dict) else _UNSET
    return None if node is _UNSET else (f"base.{path}", node)


def _written_value(value: Any) -> Any:
    """A swept value as the user reads it: a range's quantity as ``'28.5 deg'``."""
    if hasattr(value, "magnitude") and hasattr(value, "units"):
        return f"{float(value.magnitude):g} {value.units:~}"
    return value


def _input_error(exc: ValidationError, spec: SweepSpec, index: tuple[int, ...]) -> InputError:
    """The first pydantic error as an InputError naming the field as written in the spec."""
    errors = exc.errors()
    err = next((e for e in errors if e["type"] != "missing"), errors[0])  # given values first
    path = ".".join(str(p) for p in err["loc"])
    written = _as_written(spec, index, path) if path else None
    field = written[0] if written else (f"base.{path}" if path else "base")
    value = None if err["type"] == "missing" else err.get("input")
    if written is not None and not isinstance(value, dict):
        value = written[1]
    message = allowed_text(err)
    if err["type"] == "extra_forbidden":
        message = "a field the model knows (this one is not)"
    elif err["type"] == "missing":
        message = "a value: required (in [base] or swept)"
    return InputError(field, value, message, _where(spec, index))


def _where(spec: SweepSpec, index: tuple[int, ...]) -> str | None:
    case = ", ".join(f"{a.name}[{i}]" for a, i in zip(spec.axes, index, strict=True))
    parts = [p for p in (spec.source, f"case {case}" if case else None) if p]
    return "; ".join(parts) or None
