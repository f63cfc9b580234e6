"""Loading LAMMPS: the PyPI ``lammps`` wheel (with its ``mpi`` extra, MPICH) inside camber.

The wheel's ``liblammps.so`` needs ``libmpi.so.12``, which the ``mpich`` wheel puts in
``<prefix>/lib``, a folder the dynamic loader does not search unless it is on
``LD_LIBRARY_PATH`` when the process starts. camber loads that library itself (``ctypes``,
``RTLD_GLOBAL``) before importing ``lammps``, so that no environment variable is needed; the
library found by its soname then satisfies ``liblammps.so``. A missing or unloadable engine is an
:class:`LammpsUnavailable` error (exit status 2) that says how to install it.

Every LAMMPS instance camber makes runs on one process (``MPI_COMM_SELF`` semantics of a serial
launch), writes no log file and no screen output (``-log none -screen none -nocite``): a run is
then deterministic for a fixed seed.
"""

from __future__ import annotations

import ctypes
import functools
import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from camber.errors import InputError

__all__ = ["LammpsUnavailable", "REQUIRED_STYLES", "load_lammps", "new_lammps", "lammps_instance",
           "mpi_library_candidates", "lammps_version"]

#: LAMMPS styles camber's inputs use (GRANULAR and EXTRA-FIX packages).
REQUIRED_STYLES = (("pair", "granular"), ("fix", "deform/pressure"), ("fix", "nve/sphere"),
                   ("compute", "temp/profile"), ("compute", "pressure"),
                   ("fix", "ave/time"), ("compute", "stress/atom"), ("fix", "ave/chunk"),
                   ("fix", "gravity"), ("fix", "freeze"))

_INSTALL = ("the lammps package from PyPI with its MPI build: pip install 'camber[dem]' "
            "(lammps[mpi] >= 2025.7.22)")


class LammpsUnavailable(InputError):
    """LAMMPS cannot be loaded or lacks a style camber needs (exit status 2)."""

    def __init__(self, detail: str):
        super().__init__("LAMMPS", detail, _INSTALL)


def mpi_library_candidates() -> list[Path]:
    """Where the MPI library of the ``mpich`` wheel may be: ``<prefix>/lib/libmpi.so.12`` for
    the interpreter's prefix and base prefix, and each folder of ``LD_LIBRARY_PATH``."""
    folders = [Path(sys.prefix) / "lib", Path(sys.base_prefix) / "lib"]
    folders += [Path(p) for p in os.environ.get("LD_LIBRARY_PATH", "").split(os.pathsep) if p]
    seen, out = set(), []
    for folder in folders:
        candidate = folder / "libmpi.so.12"
        if candidate not in seen:
            seen.add(candidate)
            out.append(candidate)
    return out


@functools.cache
def load_lammps():
    """The ``lammps.lammps`` class, after loading the MPI library it needs (once per process).

    Raises
    ------
    LammpsUnavailable
        The package is not installed, the MPI library is not found, or a required style is
        missing (e.g. Debian's 2022 build has no ``fix deform/pressure``).
    """
    errors = []
    for candidate in mpi_library_candidates():
        if candidate.exists():
            try:
                ctypes.CDLL(str(candidate), mode=ctypes.RTLD_GLOBAL)
                break
            except OSError as exc:
                errors.append(f"{candidate}: {exc}")
    try:
        from lammps import lammps
    except ImportError as exc:
        raise LammpsUnavailable(f"import lammps failed ({exc})") from None
    try:
        probe = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    except OSError as exc:
        detail = "; ".join(errors) if errors else "no libmpi.so.12 next to the interpreter"
        raise LammpsUnavailable(f"{exc} ({detail})") from None
    try:
        missing = [f"{kind} {name}" for kind, name in REQUIRED_STYLES
                   if not probe.has_style(kind, name)]
        version = probe.version()
    finally:
        probe.close()
    if missing:
        raise LammpsUnavailable(f"version {version} lacks {', '.join(missing)}")
    return lammps


def new_lammps():
    """A fresh serial LAMMPS instance (no log, no screen output)."""
    return load_lammps()(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


@contextmanager
def lammps_instance(lmp=None) -> Iterator:
    """``lmp`` itself when given (the caller closes it), else a :func:`new_lammps` closed when
    the ``with`` block ends, however it ends."""
    if lmp is not None:
        yield lmp
        return
    own = new_lammps()
    try:
        yield own
    finally:
        own.close()


@functools.cache
def lammps_version() -> int:
    """LAMMPS's version number (e.g. 20250722)."""
    lmp = new_lammps()
    try:
        return int(lmp.version())
    finally:
        lmp.close()
