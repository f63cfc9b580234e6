"""The ``camber`` command line: a thin wrapper over library calls, no physics here.

Each sub-command lives in its own module of this package with a ``register(app)`` function; the
modules listed in ``COMMAND_MODULES`` are registered in that order. :func:`main` imports only
the module of the command it is given (all of them for ``--help`` or no command), so that a
command does not pay for the imports of the others (docs/numerics/section.md §6 gives the
start-up cost of ``camber section``). Bad input is reported as one
line on stderr with exit status 2 (no traceback); a solver that does not converge exits with 3.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys

import typer

from camber import __version__
from camber.errors import ConvergenceError, InputError

COMMAND_MODULES = ("paper", "verify", "predict", "fit", "channel", "section", "sweep", "dem",
                   "calibrate")

app = typer.Typer(
    name="camber",
    help="Surface curvature of steady granular flows: second-order granular rheology, "
         "thin-layer theory, laboratory profiles and the down-slope balance.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version(value: bool):
    if value:
        typer.echo(f"camber {__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="Print the version and exit.")):
    """camber: granular flows between levées, surface curvature and lateral eddies."""


_REGISTERED: set = set()
# commands that never use dask: in their own process (the console script) dask is hidden from
# the libraries that only probe for it (pint and xarray import dask and dask.array when it is
# installed, 0.8 s of CPU at start-up; docs/numerics/section.md §6)
WITHOUT_DASK = ("section",)


def _register(names=COMMAND_MODULES) -> None:
    for name in COMMAND_MODULES:
        if name not in names or name in _REGISTERED:
            continue
        full = f"{__name__}.{name}"
        if importlib.util.find_spec(full) is None:
            continue  # that command is not built yet
        importlib.import_module(full).register(app)
        _REGISTERED.add(name)


def _is_parser_error(exc: Exception) -> bool:
    """A usage or parameter error of the command-line parser (click, or the copy of click that
    typer ships): it has a one-line ``format_message()`` and its own exit status."""
    bases = tuple(b for b in (getattr(typer, "TyperException", None),
                              _click_exception()) if b is not None)
    return isinstance(exc, bases) and hasattr(exc, "format_message") and \
        hasattr(exc, "exit_code")


def _parser_error_line(exc: Exception) -> str:
    """The one line of a parser error. A value the parser could not convert (typer converts
    options with pydantic) is said as camber says bad input: the option, the value as typed
    and what is allowed (``--n2: got 'x'; allowed: a number``), not pydantic's words."""
    param = getattr(exc, "param", None)
    cause = exc.__cause__
    errors = getattr(cause, "errors", None)
    if param is not None and callable(errors) and type(cause).__name__ == "ValidationError":
        from camber.models.contract import allowed_text

        first = cause.errors()[0]
        opts = [o for o in getattr(param, "opts", ()) if o.startswith("--")]
        name = opts[0] if opts else str(getattr(param, "human_readable_name", param.name))
        return str(InputError(name, first.get("input"), allowed_text(first)))
    return " ".join(exc.format_message().split())


def _click_exception():
    try:
        import click
    except ImportError:  # typer without click
        return None
    return click.ClickException


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``camber`` console script."""
    args = sys.argv[1:] if argv is None else list(argv)
    command = next((a for a in args if not a.startswith("-")), None)
    if argv is None and command in WITHOUT_DASK and "dask" not in sys.modules:
        sys.modules["dask"] = None  # `import dask` raises ImportError: "not installed"
    _register((command,) if command in COMMAND_MODULES else COMMAND_MODULES)
    try:
        result = app(args=argv, standalone_mode=False)
    except InputError as exc:
        print(f"camber: error: {exc}", file=sys.stderr)
        return 2
    except ConvergenceError as exc:
        print(f"camber: error: {exc}", file=sys.stderr)
        return 3
    except SystemExit as exc:  # typer.Exit and click's own exits
        return int(exc.code or 0)
    except Exception as exc:  # the command-line parser's own errors carry their exit code
        if _is_parser_error(exc):  # a usage error: one line, as for InputError
            print(f"camber: error: {_parser_error_line(exc)}", file=sys.stderr)
            return int(exc.exit_code)
        if isinstance(exc, typer.Abort):
            print("camber: aborted", file=sys.stderr)
            return 1
        raise
    return result if isinstance(result, int) else 0
