"""A PNG encoder for drawn figures: the RGBA pixels unfiltered, deflated at a low level.

Pillow (through matplotlib's ``savefig``) chooses a PNG filter per row by trying each one,
and that search, not the deflate, is most of its encoding time; a figure is mostly flat
colour, which deflate compresses well unfiltered. The pixels are written as they are
(8-bit RGBA, lossless), so the picture is the one ``savefig`` writes; the file is a few per
cent larger (``benchmarks/bench_figures.py`` prints the sizes; docs/performance.md).

PNG structure: W3C, *Portable Network Graphics (PNG) Specification (Third Edition)*: the
signature, ``IHDR``, ``pHYs`` (pixels per metre), ``tEXt`` ``Software``, ``IDAT`` (zlib
stream of rows, each prefixed by its filter type, 0 = none) and ``IEND``, each chunk with
its CRC-32 over type and data.
"""

from __future__ import annotations

import struct
import zlib

import numpy as np

#: The PNG file signature.
SIGNATURE = b"\x89PNG\r\n\x1a\n"

#: zlib level of the pixel data: 2 is about as fast as 1 here and a little smaller.
LEVEL = 2

#: Metres per inch (the ``pHYs`` chunk counts pixels per metre).
INCH = 0.0254


def chunk(kind: bytes, data: bytes) -> bytes:
    """One PNG chunk: length, type, data, CRC-32 of type and data."""
    crc = zlib.crc32(data, zlib.crc32(kind))
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)


def encode_png(rgba: np.ndarray, dpi: float, software: str = "") -> bytes:
    """The PNG file of an ``(height, width, 4)`` ``uint8`` RGBA image.

    Parameters
    ----------
    rgba : ndarray of uint8, shape (height, width, 4)
        The pixels, top row first (an Agg canvas's ``buffer_rgba``).
    dpi : float
        Resolution recorded in the ``pHYs`` chunk (dots per inch).
    software : str
        ``Software`` text chunk (Latin-1); none when empty.

    Returns
    -------
    bytes
        The whole PNG file.
    """
    pixels = np.asarray(rgba)
    if pixels.dtype != np.uint8 or pixels.ndim != 3 or pixels.shape[2] != 4:
        raise ValueError(f"expected (height, width, 4) uint8 RGBA, got {pixels.shape}")
    height, width = pixels.shape[:2]
    rows = np.empty((height, 1 + 4 * width), dtype=np.uint8)
    rows[:, 0] = 0  # filter type: none
    rows[:, 1:] = pixels.reshape(height, 4 * width)
    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)  # 8-bit RGBA
    per_metre = round(dpi / INCH)
    parts = [SIGNATURE, chunk(b"IHDR", header)]
    parts.append(chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1)))
    if software:
        parts.append(chunk(b"tEXt", b"Software\x00" + software.encode("latin-1")))
    parts.append(chunk(b"IDAT", zlib.compress(rows.tobytes(), LEVEL)))
    parts.append(chunk(b"IEND", b""))
    return b"".join(parts)


__all__ = ["INCH", "LEVEL", "SIGNATURE", "chunk", "encode_png"]
