"""The table run in two processes (``run_checks(parallel=True)``) is the serial table, row by row.

Run on twelve fast rows of the real table (six before Eq. 14, six from it on, so that the child
process gets rows); also when the child dies at once, in which case this process runs its rows.
"""

from __future__ import annotations

import os

import pytest

from camber.symbolic import verification as v

pytestmark = pytest.mark.unit

_ALL_SPECS = v.check_specs
_BEFORE = {"3", "4", "5", "6", "11"}
_FROM_14 = {"14", "16", "18", "21", "bound"}


@pytest.fixture
def twelve_rows(monkeypatch):
    specs = _ALL_SPECS()
    first_14 = next(i for i, s in enumerate(specs) if s.entry.equation == "14")
    before = [s for s in specs[:first_14] if s.entry.equation in _BEFORE][:6]
    after = [s for s in specs[first_14:] if s.entry.equation in _FROM_14][:6]
    monkeypatch.setattr(v, "check_specs", lambda: before + after)
    return len(before), len(after)


def _rows(rows):
    return [{k: val for k, val in r.as_dict().items() if k != "seconds"} for r in rows]


def test_parallel_equals_serial(twelve_rows):
    n_before, n_after = twelve_rows
    assert n_before == 6 and n_after == 6
    seen = []
    parallel = v.run_checks(progress=seen.append, parallel=True)
    serial = v.run_checks(parallel=False)
    assert _rows(parallel) == _rows(serial)
    assert len(seen) == 12 and {r.quantity for r in seen} == {r.quantity for r in serial}


def test_rows_of_a_dead_child_are_run_here(twelve_rows, monkeypatch):
    monkeypatch.setattr(v, "_run_block", lambda *args: os._exit(1))
    seen = []
    rows = v.run_checks(progress=seen.append, parallel=True)
    assert _rows(rows) == _rows(v.run_checks(parallel=False))
    assert len(seen) == 12


def test_small_tables_are_not_split(monkeypatch):
    specs = _ALL_SPECS()
    assert v._parallel_split(specs[:5]) is None
    index = v._parallel_split(specs)
    assert specs[index].entry.equation == "14" and specs[index - 1].entry.equation != "14"
