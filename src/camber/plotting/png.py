"""A matplotlib figure as PNG: its bytes, or a file written atomically (:mod:`camber.io.atomic`)."""

from __future__ import annotations

import io
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from camber.io.atomic import write_file_atomic  # noqa: E402

__all__ = ["png_bytes", "save_png", "save_figure"]


def png_bytes(fig, dpi: int = 110) -> bytes:
    """The figure as PNG bytes (closes it)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    return buf.getvalue()


def save_png(data: bytes, path: str | os.PathLike) -> Path:
    """Write PNG bytes atomically (temporary name in the same folder, then rename)."""
    return write_file_atomic(path, data)


def save_figure(fig, path: str | os.PathLike, dpi: int = 120) -> Path:
    """Render ``fig`` as PNG (:func:`png_bytes`, closing it) and write it atomically to
    ``path`` (replacing a file there)."""
    return save_png(png_bytes(fig, dpi=dpi), path)
