"""``camber verify``: the thin-layer theory (Eq. 3–22 and beyond) derived, checked vs the paper."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from camber.errors import InputError

HELP = """Derive Eq. 3-22 (and lambda[f], the bound, the inverse, the drift reversal) from Eq. 1
with SymPy and compare each with the paper's printed expression.

\b
One row per equation: derived quantity, status (match / differs / error) and the
difference when it differs. Each comparison is symbolic (simplified difference) and
numeric (random points); 'error' means they disagree or a step failed.
Known misprints of the paper are expected to differ (see the note of each row).
Exit status 0 when every row is as expected, 1 otherwise; with --strict, 1 on any
'differs' or 'error'. --json and --latex write the table; existing files are kept
unless --force. Results are cached (in $CAMBER_CACHE_DIR, else $XDG_CACHE_HOME/camber, else
~/.cache/camber) under the SHA-256 of the sources of camber.symbolic and
camber.rheology.closure and the SymPy version; a miss derives and stores, --no-cache
forces a fresh derivation.
"""

_SHOWN_DIFFERENCE = 90  # characters of the difference shown in the terminal table


def verify(
    json_file: Annotated[Path | None, typer.Option(
        "--json", help="Write the table as JSON.")] = None,
    latex_file: Annotated[Path | None, typer.Option(
        "--latex", help="Write the derived equations as LaTeX.")] = None,
    force: Annotated[bool, typer.Option(
        "--force", help="Overwrite existing output files.")] = False,
    strict: Annotated[bool, typer.Option(
        "--strict", help="Fail on any 'differs', even a known misprint.")] = False,
    no_cache: Annotated[bool, typer.Option(
        "--no-cache", help="Derive the table afresh, ignoring the cache of results (keyed by "
        "the SHA-256 of the symbolic sources and the SymPy version); the result is stored.")
    ] = False,
) -> None:
    """Derive Eq. 3-22 from Eq. 1 and compare with the paper (see HELP)."""
    from camber.io.netcdf import check_writable

    targets = {}
    for option, path in (("--json", json_file), ("--latex", latex_file)):
        if path is not None:
            targets[option] = check_writable(path, overwrite=force, field=option)
    if len(targets) == 2 and targets["--json"].resolve() == targets["--latex"].resolve():
        raise InputError("--latex", str(latex_file), "a file other than --json")
    from camber.symbolic.cache import cached_checks
    from camber.symbolic.verification import check_specs

    console = Console()
    start = time.perf_counter()
    # Redrawn after each row, with no refresh thread: a single-threaded process may run half of
    # the table in a forked child (camber.symbolic.verification.run_checks).
    with Progress(TextColumn("[bold]verify"), BarColumn(), MofNCompleteColumn(),
                  TextColumn("{task.description}"), TimeElapsedColumn(),
                  console=Console(stderr=True), transient=True,
                  auto_refresh=False) as progress:
        task = progress.add_task("", total=len(check_specs()))
        progress.refresh()

        def advance(row) -> None:
            progress.update(task, advance=1, description=f"Eq. {row.equation} {row.status}")
            progress.refresh()

        rows, hit = cached_checks(use_cache=not no_cache, progress=advance)
    seconds = time.perf_counter() - start
    console.print(_table(rows))
    counts = {s: sum(r.status == s for r in rows) for s in ("match", "differs", "error")}
    unexpected = [r for r in rows if not r.as_expected]
    console.print(escape(f"{len(rows)} rows: {counts['match']} match, {counts['differs']} "
                         f"differ, {counts['error']} errors; {len(unexpected)} not as expected; "
                         f"{seconds:.1f} s"
                         + (" (from the cache of derived results; --no-cache derives afresh)"
                            if hit else "")))
    for r in rows:
        if r.status != "match" and r.note:
            console.print(escape(f"note, Eq. {r.equation} ({r.quantity}): {r.note}"))
    if "--json" in targets:
        _write(targets["--json"], json.dumps(
            {"checks": [r.as_dict() for r in rows], "counts": counts, "seconds": seconds},
            indent=2, ensure_ascii=False) + "\n")
        console.print(escape(f"wrote {targets['--json']}"))
    if "--latex" in targets:
        from camber.symbolic.document import latex_document

        _write(targets["--latex"], latex_document(rows, seconds))
        console.print(escape(f"wrote {targets['--latex']}"))
    failed = unexpected or (strict and (counts["differs"] or counts["error"]))
    if failed:
        print(f"camber verify: {len(unexpected)} row(s) not as expected"
              + (f", {counts['differs']} differ, {counts['error']} errors (--strict)"
                 if strict else ""), file=sys.stderr)
        raise typer.Exit(1)


def _write(path: Path, text: str) -> None:
    from camber.io.atomic import write_file_atomic

    write_file_atomic(path, text)


def _table(rows) -> Table:
    table = Table(title="camber verify: derived from Eq. 1 vs printed in the paper")
    for col, kw in (("Eq.", {"no_wrap": True}), ("quantity", {}), ("status", {"no_wrap": True}),
                    ("sym.", {"no_wrap": True}), ("num.", {"no_wrap": True}),
                    ("difference (derived - printed)", {})):
        table.add_column(col, **kw)
    style = {"match": "green", "differs": "yellow", "error": "red"}
    for r in rows:
        diff = "" if r.status == "match" else r.difference.replace("\n", " ")
        if len(diff) > _SHOWN_DIFFERENCE:
            diff = diff[:_SHOWN_DIFFERENCE - 3] + "..."
        status = r.status + ("" if r.as_expected else " (unexpected)")
        if r.status != "match" and r.as_expected:
            status += " (known)"
        table.add_row(escape(r.equation), escape(r.quantity),
                      f"[{style.get(r.status, 'red')}]{escape(status)}[/]", escape(r.symbolic),
                      escape(r.numeric), escape(diff))
    return table


def register(app: typer.Typer) -> None:
    app.command("verify", help=HELP)(verify)
