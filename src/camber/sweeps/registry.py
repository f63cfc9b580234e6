"""The models a sweep can run, looked up by name.

A sweep model is a :class:`SweepModel`: a pydantic class validating one case's full
configuration (SI floats via :func:`camber.models.quantity`, or the model's own quantity strings;
``extra="forbid"``) and a pure ``solve`` function turning that configuration into an
:class:`xarray.Dataset` of results (scalars, or arrays whose coordinates do not depend on the
swept parameters). ``solve`` runs on Dask workers: it must be picklable, deterministic, and
raise :class:`camber.errors.InputError` (or any exception) for a combination of parameters it
cannot solve; the sweep records the message.

A model of the contract (:class:`camber.models.Model`: inputs -> problem -> solve -> Solution)
is a sweep model with no glue: :meth:`SweepModel.from_model` takes it and a ``results(problem,
solution) -> Dataset`` reduction; its cases are checked by building the problem (every domain
check, before anything runs) and solved by the contract's ``solve``.

Adding a model is one line in :data:`MODELS` (name -> ``"module:attribute"``, imported only when
used), or, without editing camber, a spec's ``model = "package.module:ATTRIBUTE"``.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass

import xarray as xr
from pydantic import BaseModel

from camber.errors import InputError
from camber.models.contract import Inputs, Model

__all__ = ["CaseConfig", "SweepModel", "MODELS", "get_model"]

#: Base class of a model's case configuration: the contract's :class:`camber.models.Inputs`
#: (unknown fields are errors; values are frozen).
CaseConfig = Inputs


@dataclass(frozen=True)
class _ContractSolve:
    """``solve(config)`` of a contract model: results(problem, model.solve(problem))."""

    model: Model
    results: Callable[[object, object], xr.Dataset] | None

    def __call__(self, config) -> xr.Dataset:
        problem = self.model.problem(config)
        solution = self.model.solve(problem)
        if self.results is None:
            return solution.to_dataset()
        return self.results(problem, solution)


@dataclass(frozen=True)
class SweepModel:
    """One model a sweep can run.

    Attributes
    ----------
    name
        The name used in a spec's ``model = ...``.
    config
        The pydantic class of one case's configuration (a :class:`CaseConfig`).
    solve
        ``solve(config) -> xarray.Dataset``: the case's results, deterministic.
    summary
        One line for ``camber sweep --help`` and the results' attributes.
    check
        Optional ``check(config)``, run for every case before anything is computed (the
        model's domain: material, N2, signs; no solving); an :class:`InputError` it raises
        names a field of the configuration and refuses the whole spec, reported with the field
        and the value as written in the spec, whether that field is in ``[base]`` or swept.
    """

    name: str
    config: type[BaseModel]
    solve: Callable[[BaseModel], xr.Dataset]
    summary: str = ""
    check: Callable[[BaseModel], object] | None = None

    @classmethod
    def from_model(cls, model: Model,
                   results: Callable[[object, object], xr.Dataset] | None = None
                   ) -> SweepModel:
        """The sweep model of a contract :class:`camber.models.Model`.

        ``results(problem, solution)`` reduces one case to its sweep results (default: the
        solution's whole ``to_dataset()``, whose coordinates must then not depend on the swept
        parameters). The check before anything runs is ``model.check`` (default
        ``model.problem``).
        """
        return cls(model.name, model.inputs, _ContractSolve(model, results), model.summary,
                   check=model.check or model.problem)


#: name -> "module:attribute" of a :class:`SweepModel`; imported lazily.
MODELS: dict[str, str] = {
    "thin-layer": "camber.sweeps.models.thin_layer:MODEL",
    "section": "camber.sweeps.models.section:MODEL",
    "channel": "camber.sweeps.models.channel:MODEL",
    "dem-shear": "camber.sweeps.models.dem_shear:MODEL",
}


def get_model(name: str) -> SweepModel:
    """The :class:`SweepModel` registered under ``name`` (or importable as ``"module:attribute"``).

    Examples
    --------
    >>> get_model("no-such-model")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    camber.errors.InputError: model: got 'no-such-model'; allowed: one of ['channel', ...
    """
    target = MODELS.get(name)
    if target is None and ":" in name:
        target = name
    if target is None:
        raise InputError("model", name, f"one of {sorted(MODELS)} or 'package.module:ATTRIBUTE'")
    module_name, _, attribute = target.partition(":")
    if not (module_name and attribute and not module_name.startswith(".")):
        raise InputError("model", name, "a model name, or 'package.module:ATTRIBUTE' with an "
                         "absolute module path and an attribute")
    try:
        model = getattr(importlib.import_module(module_name), attribute)
    except Exception as exc:  # noqa: BLE001 - importing user code may raise anything
        raise InputError("model", name, f"an importable SweepModel ({type(exc).__name__}: "
                         f"{exc})") from None
    if not isinstance(model, SweepModel):
        raise InputError("model", name, "a camber.sweeps.SweepModel")
    return model
