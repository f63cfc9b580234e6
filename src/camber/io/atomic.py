"""Atomic file output: a file camber writes is either complete or absent.

Every writer of camber goes through :func:`atomic_path`: the content is written to a temporary
file in the target's folder (same file system), given the usual permissions (0666 less the umask,
not the 0600 of a temporary file) and then published in one step:

- ``overwrite=True``: renamed onto the target (``os.replace``);
- otherwise: hard-linked to the target, which fails atomically if the target exists (then an
  :class:`~camber.errors.InputError`, or with ``keep_existing=True`` the existing file is kept —
  for results identified by their content, such as a sweep case).

A failure at any point removes the temporary file and leaves the target untouched.

A temporary file is named after its owner, ``.<target>.<host>-<pid>.<random>.tmp``, so that a
clean-up of files left by a killed process (:func:`remove_orphaned_temporaries`) removes only
those whose owner is no longer running, never the temporary file of a live writer.
"""

from __future__ import annotations

import os
import re
import socket
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from camber.errors import InputError

__all__ = ["check_writable", "check_folder_writable", "check_output_folder", "atomic_path",
           "write_file_atomic", "check_output_and_figure", "write_with_figure",
           "owner_tag", "process_alive", "remove_orphaned_temporaries"]

_EXISTS = "a file that does not exist yet (use --force to overwrite it)"
_TEMPORARY = re.compile(r"^\..+\.(?P<host>[^.]*)-(?P<pid>[0-9]+)\.[^.]+\.tmp$")


def owner_tag() -> str:
    """``<host>-<pid>`` of this process (dots of the host name replaced by ``_``)."""
    return f"{socket.gethostname().replace('.', '_')}-{os.getpid()}"


def process_alive(pid: int) -> bool:
    """True if a process ``pid`` exists on this machine (signal 0 probe)."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # it exists, owned by someone else
        return True
    except OverflowError:
        return False
    return True


def check_folder_writable(folder: str | os.PathLike, field: str = "out",
                          shown: str | None = None) -> Path:
    """Check, before any work, that files can be created in the existing ``folder``.

    The test is a real one: a temporary file is created in the folder and removed (permission
    bits alone do not say it: root ignores them, and /proc or a read-only mount refuse anyway).
    ``shown`` is the path as the user wrote it (default: ``folder``).
    """
    folder = Path(folder)
    try:
        fd, name = tempfile.mkstemp(prefix=f".camber-probe.{owner_tag()}.", suffix=".tmp",
                                    dir=folder)
    except OSError as exc:
        raise InputError(field, shown or str(folder), "a folder camber can create files in "
                         f"({exc.strerror or type(exc).__name__})") from None
    os.close(fd)
    os.unlink(name)
    return folder


def check_writable(path: str | os.PathLike, overwrite: bool = False,
                   field: str = "out") -> Path:
    """Check, before any work is done, that ``path`` may be written.

    Raises :class:`InputError` (naming ``field``, e.g. ``"--out"``, and the path as given) if
    the target is a directory, its folder does not exist or cannot be written to, or it exists
    and ``overwrite`` is false.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> check_writable(folder / "new.nc").name
    'new.nc'
    """
    target = Path(path)
    if target.is_dir():
        raise InputError(field, str(path), "a file name, not a directory")
    if not target.parent.is_dir():
        raise InputError(field, str(path), "a file in an existing directory")
    if target.exists() and not overwrite:
        raise InputError(field, str(path), _EXISTS)
    check_folder_writable(target.parent, field, shown=str(path))
    return target


def check_output_folder(folder: str | os.PathLike, names, overwrite: bool = False,
                        field: str = "--out") -> Path:
    """Check, before any work, that the files ``names`` may be written into ``folder``.

    ``folder`` is an existing directory, or a new one whose nearest existing ancestor is a
    directory camber can create files in (it is not created here: a refusal or a failed run
    leaves nothing); each of ``names`` that exists already is refused unless ``overwrite``
    (``--force``). The error names ``field``, the path as given and the first file in the way.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> root = pathlib.Path(tempfile.mkdtemp())
    >>> check_output_folder(root / "new" / "fit", ["fit.json"]).name
    'fit'
    """
    target = Path(folder)
    shown = str(folder)
    if target.exists() and not target.is_dir():
        raise InputError(field, shown, "a directory (or a new name), not a file")
    if target.is_dir():
        for name in names:
            if (target / name).exists() and not overwrite:
                raise InputError(field, shown, f"a directory without an earlier {name} (use "
                                 "--force to replace the earlier outputs)")
        check_folder_writable(target, field, shown)
        return target
    ancestor = target.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise InputError(field, shown, f"a directory that can be created ({ancestor} is a "
                         "file)")
    check_folder_writable(ancestor, field, shown)
    return target


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def atomic_path(path: str | os.PathLike, overwrite: bool = False, keep_existing: bool = False,
                field: str = "out") -> Iterator[Path]:
    """Yield a temporary path to write to; publish it as ``path`` when the block succeeds.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "a.txt"
    >>> with atomic_path(target) as tmp:
    ...     _ = tmp.write_text("done")
    >>> target.read_text()
    'done'
    """
    target = Path(path)
    try:
        fd, name = tempfile.mkstemp(prefix=f".{target.name}.{owner_tag()}.", suffix=".tmp",
                                    dir=target.parent)
    except OSError as exc:
        raise InputError(field, str(path), "a file in a folder camber can create files in "
                         f"({exc.strerror or type(exc).__name__})") from None
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        if overwrite:
            os.replace(tmp, target)
            return
        try:
            os.link(tmp, target)
        except FileExistsError:
            if not keep_existing:
                raise InputError(field, str(target), _EXISTS) from None
        except OSError:  # a file system without hard links: check, then rename
            if target.exists():
                if not keep_existing:
                    raise InputError(field, str(target), _EXISTS) from None
            else:
                os.replace(tmp, target)
    finally:
        tmp.unlink(missing_ok=True)


def write_file_atomic(path: str | os.PathLike, data: bytes | str, overwrite: bool = True
                      ) -> Path:
    """Write ``data`` (text is UTF-8 encoded) to ``path`` atomically; replaces by default."""
    with atomic_path(path, overwrite=overwrite) as tmp:
        tmp.write_bytes(data.encode("utf-8") if isinstance(data, str) else data)
    return Path(path)


def check_output_and_figure(out: str | os.PathLike, plot: str | os.PathLike | None,
                            overwrite: bool = False) -> None:
    """Check, before any work, the output ``out`` (``--out``) and the optional figure ``plot``
    (``--plot``) of a command: each may be written (:func:`check_writable`) and they are two
    different files."""
    check_writable(out, overwrite, "--out")
    if plot is not None:
        check_writable(plot, overwrite, "--plot")
        if Path(plot).resolve() == Path(out).resolve():
            raise InputError("--plot", str(plot), "a file different from --out")


def write_with_figure(write_out: Callable[[], Path], plot: str | os.PathLike | None,
                      png: bytes | None, overwrite: bool = False) -> Path:
    """Write a command's output, then its figure: both files or neither.

    ``write_out()`` writes the output atomically and returns its path; then the PNG bytes
    ``png`` (drawn beforehand, so that a plotting failure writes nothing), if not None, go to
    ``plot`` atomically. If the figure cannot be written (e.g. its target appeared meanwhile),
    the output just written is removed and the error raised.
    """
    out = write_out()
    if png is not None:
        try:
            write_file_atomic(plot, png, overwrite=overwrite)
        except BaseException:
            Path(out).unlink(missing_ok=True)
            raise
    return out


def remove_orphaned_temporaries(folder: str | os.PathLike) -> list[Path]:
    """Remove the temporary files in ``folder`` whose owner (on this host) is not running.

    Only files named by :func:`atomic_path` are considered; a temporary file of a live process,
    or of a process on another host (its liveness cannot be checked from here), is left alone.
    Returns the files removed.
    """
    host = owner_tag().rpartition("-")[0]
    removed = []
    for path in Path(folder).glob(".*.tmp"):
        match = _TEMPORARY.match(path.name)
        if match is None or match["host"] != host or process_alive(int(match["pid"])):
            continue
        try:
            path.unlink()
        except FileNotFoundError:
            continue
        removed.append(path)
    return removed
