"""Every row of the hostile-input table (tests/hostile/cases.py) is a clear refusal.

For each row: the exit status is the one expected (2: bad input); stderr is exactly one line,
``camber: error: ...``, containing the field as the user wrote it and none of a parser's or
validator's own words (pydantic's "Input should be ..."); stdout is empty; no file is
created in the case's folder and every file that was there is byte-identical afterwards.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from camber.cli import main
from tests.hostile.cases import CASES, Hostile

pytestmark = pytest.mark.cli

#: seconds a subprocess row may take (a hang is a failure, not a stuck test run)
ISOLATED_TIMEOUT = 120.0
#: address space of a subprocess row (an input that makes camber allocate without bound fails
#: with MemoryError instead of taking the machine's memory)
ISOLATED_MEMORY = 4 * 2**30


def _limit_memory() -> None:
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (ISOLATED_MEMORY, ISOLATED_MEMORY))


def snapshot(folder: Path) -> dict[str, bytes | None]:
    """Every file (its bytes) and folder (None) below ``folder``."""
    out: dict[str, bytes | None] = {}
    for path in sorted(folder.rglob("*")):
        key = str(path.relative_to(folder))
        out[key] = None if path.is_dir() else path.read_bytes()
    return out


def materialise(row: Hostile, folder: Path) -> list[str]:
    for name, content in row.files.items():
        if callable(content):  # made when the row runs (a binary file that takes time to make)
            content = content()
        target = folder / name
        target.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            target.write_bytes(content)
        else:
            target.write_text(content, encoding="utf-8")
    return [a.replace("{d}", str(folder)) for a in row.argv]


def run_isolated(argv: list[str]) -> tuple[int, str, str]:
    env = dict(os.environ, PYTHONHASHSEED="0")
    try:
        done = subprocess.run([sys.executable, "-c", "import sys; from camber.cli import main; "
                               "sys.exit(main(sys.argv[1:]))", *argv], capture_output=True,
                              text=True, timeout=ISOLATED_TIMEOUT, env=env,
                              preexec_fn=_limit_memory)
    except subprocess.TimeoutExpired:
        pytest.fail(f"no answer within {ISOLATED_TIMEOUT:g} s (a hang)")
    return done.returncode, done.stdout, done.stderr


#: seconds an in-process row may take; the thread method stops even a hang inside one C call
#: (a power tower evaluated by a units library) by ending the test process: a failure, not a
#: stuck run
IN_PROCESS_TIMEOUT = 120


#: a parser's or validator's own words: camber says what is allowed in its own
LIBRARY_WORDS = ("Input should", "Value error", "validation error", "Invalid value for",
                 "is not a valid")


def _param(row: Hostile):
    marks = [pytest.mark.xfail(strict=True, reason=row.xfail)] if row.xfail else []
    if not row.isolate:
        marks.append(pytest.mark.timeout(IN_PROCESS_TIMEOUT, method="thread"))
    return pytest.param(row, id=row.id, marks=marks)


@pytest.mark.parametrize("row", [_param(r) for r in CASES])
def test_refusal(row: Hostile, tmp_path: Path, capsys):
    folder = tmp_path / "case"
    folder.mkdir()
    argv = materialise(row, folder)
    before = snapshot(folder)
    if row.isolate:
        code, out, err = run_isolated(argv)
    else:
        code = main(argv)
        captured = capsys.readouterr()
        out, err = captured.out, captured.err
    lines = err.splitlines()
    assert "Traceback" not in err, err
    assert code == row.exit, f"exit {code}, expected {row.exit}; stderr: {err!r}"
    assert len(lines) == 1, f"{len(lines)} stderr lines: {err!r}"
    assert lines[0].startswith("camber: error: "), lines[0]
    assert row.message in lines[0], f"{row.message!r} not in {lines[0]!r}"
    assert not any(words in lines[0] for words in LIBRARY_WORDS), lines[0]
    assert out == "", f"stdout not empty: {out!r}"
    after = snapshot(folder)
    assert sorted(set(after) - set(before)) == [], "new files"
    assert after == before, "a file that existed was changed or removed"


def test_table_size_and_coverage():
    """At least 400 rows, and every command has rows."""
    assert len(CASES) >= 400
    assert len({r.id for r in CASES}) == len(CASES)
    commands = {r.command() for r in CASES}
    assert {"verify", "predict", "fit", "channel", "section", "sweep", "paper", "dem",
            "calibrate"} <= commands
    assert {r.argv[1] for r in CASES if r.command() == "dem"} == {"shear", "chute"}
