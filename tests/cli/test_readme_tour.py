"""Every ``camber ...`` command line of README.md runs as printed and exits with status 0.

The lines are taken from the README itself (inline code and code blocks), so a changed README is
tested as it reads. Each runs through :func:`camber.cli.main` with a temporary copy of the
repository's ``examples/`` folder in the working directory, so every output lands in the
temporary folder. A line that reads a file an earlier line writes (``camber calibrate dem.nc``
after ``camber dem shear ... --out dem.nc``) runs after that line, in the same folder.

The lines that cannot be cheap are marked slow: ``camber verify`` (the whole symbolic table,
about 19 s of CPU on a cold cache), ``camber paper`` (the main job) and ``camber dem shear`` /
``camber calibrate`` (LAMMPS runs).
"""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest

from camber.cli import main

pytestmark = pytest.mark.cli

ROOT = Path(__file__).resolve().parents[2]
SLOW = ("camber verify", "camber paper", "camber dem ", "camber calibrate")


def readme_commands(text: str) -> list[str]:
    """The ``camber ...`` command lines of a Markdown text: inline code spans (which may wrap
    over lines) and lines of fenced code blocks, whitespace collapsed, in order."""
    commands = []
    blocks = re.split(r"^```.*$", text, flags=re.MULTILINE)
    for i, block in enumerate(blocks):
        if i % 2 == 1:  # inside a fenced block
            commands += [" ".join(line.split()) for line in block.splitlines()
                         if line.strip().startswith("camber ")]
        else:
            commands += [" ".join(span.split()) for span in
                         re.findall(r"`(camber [^`]+)`", block)]
    return list(dict.fromkeys(commands))


COMMANDS = readme_commands((ROOT / "README.md").read_text(encoding="utf-8"))


def _outputs(command: str) -> set[str]:
    words = shlex.split(command)
    return {b for a, b in zip(words, words[1:], strict=False) if a == "--out"}


def _prerequisites(command: str) -> list[str]:
    """Earlier README lines whose --out this line reads."""
    words = set(shlex.split(command)[1:])
    earlier = COMMANDS[:COMMANDS.index(command)]
    return [c for c in earlier if _outputs(c) & words]


def test_the_tour_is_found():
    """The extraction sees the commands of the tour (a README without them would pass vacuously)."""
    names = {shlex.split(c)[1] for c in COMMANDS}
    assert {"verify", "predict", "fit", "paper", "channel", "section", "sweep", "dem",
            "calibrate"} <= names
    assert any(c.startswith("camber channel --flux 75g/s --slope 22.5deg --material glass-beads "
                            "--n2 -0.1") for c in COMMANDS)


@pytest.mark.parametrize("command", [
    pytest.param(c, marks=[pytest.mark.slow] if c.startswith(SLOW) else [],
                 id=" ".join(shlex.split(c)[:2])) for c in COMMANDS])
def test_readme_command_runs_as_printed(command, tmp_path, monkeypatch):
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)
    for line in [*_prerequisites(command), command]:
        status = main(shlex.split(line)[1:])
        assert status == 0, f"{line!r} exited with {status}"
