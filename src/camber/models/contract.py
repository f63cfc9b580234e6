"""The contract every camber model follows: inputs -> Problem -> solve -> Solution -> Dataset.

A :class:`Model` is four things:

1. ``inputs``: a pydantic schema (an :class:`Inputs` subclass: unknown fields are errors,
   values frozen). Quantity fields take strings with units (:func:`camber.models.quantity`,
   parsed by the one strict parser :func:`camber.units.parse_quantity`); a material is named
   (``"glass-beads"``) or a ``camber-material/1`` file.
2. ``problem(inputs) -> Problem``: builds the frozen problem. Every domain check is done here,
   before any work: the material checks its own parameters when it is built
   (:mod:`camber.materials`), the model adds its own limits. A refusal is an
   :class:`camber.errors.InputError` naming the input field.
3. ``solve(problem) -> Solution``: the work (may raise :class:`camber.errors.ConvergenceError`).
4. ``Solution.to_dataset() -> xarray.Dataset``: the results, SI, CF attributes.

The command line (options or a TOML file), the sweep models (:mod:`camber.sweeps`), the report
and the library all go through :meth:`Model.build` and :meth:`Model.solve`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from pydantic import AfterValidator, BaseModel, ConfigDict, ValidationError

from camber.errors import InputError

__all__ = ["Inputs", "Solution", "Model", "input_error", "integer_at_least", "allowed_text"]


class Inputs(BaseModel):
    """Base class of a model's input schema: unknown fields are errors; values are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


def integer_at_least(minimum: int) -> AfterValidator:
    """The pydantic check of a whole-number field with a lower bound, for ``Annotated[int,
    integer_at_least(n)]``: a value below ``minimum`` is refused with "an integer >= n"
    (which :func:`input_error` turns into the InputError naming the field)."""

    def check(value: int) -> int:
        if value < minimum:
            raise ValueError(f"an integer >= {minimum}")
        return value

    return AfterValidator(check)


@runtime_checkable
class Solution(Protocol):
    """What ``solve`` returns: anything with ``to_dataset()``."""

    def to_dataset(self) -> Any:  # pragma: no cover - protocol
        ...


#: what a pydantic error type allows, in camber's words (the "allowed" of an InputError)
_ALLOWED = {
    "float_parsing": "a number", "float_type": "a number", "int_parsing": "an integer",
    "int_type": "an integer", "int_from_float": "an integer (no fractional part)",
    "finite_number": "a finite number", "bool_parsing": "true or false",
    "bool_type": "true or false", "string_type": "a string (in quotes)",
    "list_type": "a list", "dict_type": "a table", "model_type": "a table",
    "greater_than": "> {gt}", "greater_than_equal": ">= {ge}", "less_than": "< {lt}",
    "less_than_equal": "<= {le}", "literal_error": "one of {expected}",
    "enum": "one of {expected}",
}


def allowed_text(error: Mapping[str, Any]) -> str:
    """What one pydantic error (an item of ``ValidationError.errors()``) allows, in camber's
    words: ``"a number"``, ``"> 0"``, ``"one of 'a' or 'b'"``; a validator's own message as it
    is (validators state what they allow, e.g. "an integer >= 4").

    Examples
    --------
    >>> allowed_text({"type": "float_parsing", "msg": "Input should be a valid number"})
    'a number'
    >>> allowed_text({"type": "greater_than", "ctx": {"gt": 0.0}, "msg": "..."})
    '> 0.0'
    """
    template = _ALLOWED.get(error.get("type", ""))
    if template is not None:
        try:
            return template.format(**(error.get("ctx") or {}))
        except (KeyError, IndexError):
            pass
    return str(error.get("msg", "")).removeprefix("Value error, ")


def input_error(exc: ValidationError, where: str | None = None,
                names: Mapping[str, str] | None = None,
                messages: Mapping[str, str] | None = None) -> InputError:
    """The first pydantic error as an :class:`InputError` naming the field (dotted path, or its
    name in ``names``, e.g. ``{"mass_flux": "--flux"}``); ``messages`` overrides the text of an
    error type (``"extra_forbidden"``, ``"missing"``)."""
    errors = exc.errors()
    err = next((e for e in errors if e["type"] != "missing"), errors[0])  # given values first
    path = ".".join(str(p) for p in err["loc"])
    field = (names or {}).get(path, path or "inputs")
    kind = err["type"]
    default = {"extra_forbidden": "no such field", "missing": "a value (required)"}
    message = (messages or {}).get(kind) or default.get(kind) or allowed_text(err)
    return InputError(field, None if kind == "missing" else err.get("input"), message, where)


def _as_written(exc: InputError, data: Mapping[str, Any] | BaseModel,
                names: Mapping[str, str]) -> Any:
    """The value of the input the user wrote under the name ``names[exc.field]`` as written
    (``'-75 g/s'``), if ``data`` holds it as text; else the value of the error (SI)."""
    if isinstance(data, Mapping):
        for key, value in data.items():
            if names.get(key) == names[exc.field] and isinstance(value, str):
                return value
    return exc.value


@dataclass(frozen=True)
class Model:
    """One camber model (see the module docstring).

    Attributes
    ----------
    name
        The model's name (``camber.models.MODELS``; a sweep spec's ``model = ...``).
    inputs
        The pydantic schema of its inputs (an :class:`Inputs` subclass).
    problem
        ``problem(inputs) -> Problem``: every check, no work.
    solve
        ``solve(problem) -> Solution``.
    summary
        One line describing the model.
    check
        Optional ``check(inputs)``: the checks of :attr:`problem` that hold wherever the
        inputs sit in parameter space (material, N2), for a sweep to refuse a spec before
        anything runs while a case without a solution (a slope without a steady channel) is a
        failed case; default: :attr:`problem` itself.
    """

    name: str
    inputs: type[BaseModel]
    problem: Callable[[Any], Any]
    solve: Callable[[Any], Solution]
    summary: str = ""
    check: Callable[[Any], object] | None = None

    def validate(self, data: Mapping[str, Any] | BaseModel, where: str | None = None,
                 names: Mapping[str, str] | None = None) -> BaseModel:
        """The inputs as the schema (InputError naming the field, or its name in ``names``)."""
        if isinstance(data, self.inputs):
            return data
        if isinstance(data, BaseModel):
            data = data.model_dump()
        try:
            return self.inputs.model_validate(dict(data))
        except ValidationError as exc:
            raise input_error(exc, where, names) from None

    def build(self, data: Mapping[str, Any] | BaseModel, where: str | None = None,
              names: Mapping[str, str] | None = None, **options: Any) -> Any:
        """Validate ``data`` and build the Problem: every check, before any work.

        ``names`` maps the fields (and the problem's own field names) to the names the caller's
        user wrote, e.g. ``{"mass_flux": "--flux", "flux": "--flux"}`` on the command line;
        ``options`` go to the model's ``problem``.
        """
        inputs = self.validate(data, where, names)
        try:
            return self.problem(inputs, **options)
        except InputError as exc:
            if names and exc.field in names:
                raise InputError(names[exc.field], _as_written(exc, data, names), exc.allowed,
                                 exc.where or where) from None
            raise

    def run(self, data: Mapping[str, Any] | BaseModel) -> Solution:
        """build + solve."""
        return self.solve(self.build(data))

    def dataset(self, data: Mapping[str, Any] | BaseModel):
        """build + solve + to_dataset."""
        return self.run(data).to_dataset()
