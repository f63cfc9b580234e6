"""Reading a text input file (a TOML config, a sweep spec, a material file) strictly, once.

Every problem is an :class:`camber.errors.InputError` naming the option or argument the file came
from (``CONFIG``, ``SPEC``, ``material``), the file as given and what is wrong, with a line number
where there is one: a missing file, a directory, an unreadable file, bytes that are not UTF-8 (the
line and column of the first bad byte), or TOML that does not parse (tomllib's line and column).
"""

from __future__ import annotations

import os
import tomllib
from pathlib import Path
from typing import Any

from camber.errors import InputError

__all__ = ["read_input_bytes", "read_text_file", "read_toml_file", "parse_toml", "decode_utf8"]


def decode_utf8(data: bytes, field: str, shown: str) -> str:
    """``data`` as UTF-8 text; the error gives the line and column of the first bad byte."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise InputError(field, shown, f"a UTF-8 text file (byte 0x{data[exc.start]:02x} at "
                         f"line {line}, column {column} is not UTF-8)") from None


def read_input_bytes(path: str | os.PathLike, field: str, kind: str = "file") -> bytes:
    """The bytes of the input file ``path``: an InputError naming ``field`` and the file if it
    is missing, a directory or unreadable (``kind`` names what it should be, e.g. "TOML
    file")."""
    shown = str(path)
    target = Path(path)
    if target.is_dir():
        raise InputError(field, shown, f"a {kind}, not a directory")
    try:
        return target.read_bytes()
    except FileNotFoundError:
        raise InputError(field, shown, f"an existing {kind}") from None
    except OSError as exc:
        raise InputError(field, shown, f"a readable {kind} ({exc.strerror or exc})") from None


def read_text_file(path: str | os.PathLike, field: str, kind: str = "text file") -> str:
    """The UTF-8 text of the file ``path`` (``kind`` names what it should be, e.g. "TOML
    file")."""
    return decode_utf8(read_input_bytes(path, field, kind), field, str(path))


def read_toml_file(path: str | os.PathLike, field: str, kind: str = "TOML file"
                   ) -> tuple[dict[str, Any], str]:
    """The parsed TOML of ``path`` and its text."""
    text = read_text_file(path, field, kind)
    return parse_toml(text, field, str(path)), text


def parse_toml(text: str, field: str, shown: str) -> dict[str, Any]:
    """``text`` parsed as TOML; the error names the file and tomllib's line and column."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(field, shown, f"valid TOML ({exc})") from None
