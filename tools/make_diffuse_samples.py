#!/usr/bin/env python3
"""Writes the synthetic inputs of `celkit diffuse` (assets/samples/diffuse_*.png); standard library only.

diffuse_holes.png        160x120 RGBA 8-bit: opaque colour strokes, a disc, a ring and a hue strip on a
                         transparent field whose hidden RGB is magenta (must not leak into the fill), plus
                         a half-transparent patch (alpha 200: filled too).
diffuse_grey_alpha.png   32x24 grey+alpha 16-bit: an opaque grey ramp in the left and right columns.
diffuse_transparent.png  8x8 RGBA 8-bit, every pixel alpha 0 (nothing to fill from).

Usage: tools/make_diffuse_samples.py [OUT_DIR]   (default assets/samples)
"""
import colorsys
import math
import os
import struct
import sys
import zlib


def write_png(path, width, height, colour_type, bit_depth, rows):
    """rows: one bytes object per row, samples already packed (big-endian for 16-bit)."""
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    raw = b"".join(b"\x00" + row for row in rows)  # filter type 0 on every row
    png = (b"\x89PNG\r\n\x1a\n"
           + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw, 9))
           + chunk(b"IEND", b""))
    with open(path, "wb") as f:
        f.write(png)


def holes(path):
    w, h = 160, 120
    rows = []
    for y in range(h):
        row = bytearray()
        for x in range(w):
            rgba = (255, 0, 255, 0)  # hidden colour of the holes
            if y < 3:
                r, g, b = colorsys.hsv_to_rgb(x / w, 0.8, 0.9)
                rgba = (round(r * 255), round(g * 255), round(b * 255), 255)
            elif (x - 40) ** 2 + (y - 45) ** 2 <= 12 ** 2:
                rgba = (220, 40, 30, 255)
            elif 20 ** 2 <= (x - 115) ** 2 + (y - 50) ** 2 <= 23 ** 2:
                rgba = (30, 160, 60, 255)
            elif 90 <= y <= 93 and 20 <= x <= 140:
                rgba = (40, 60, 200, 255)
            elif abs(y - 20 - 0.5 * x) < 1.2 and 10 <= x <= 70:
                rgba = (250, 210, 40, 255)
            elif 60 <= x < 76 and 100 <= y < 112:
                rgba = (0, 0, 0, 200)  # not opaque: filled
            row += bytes(rgba)
        rows.append(bytes(row))
    write_png(path, w, h, 6, 8, rows)


def grey_alpha(path):
    w, h = 32, 24
    rows = []
    for y in range(h):
        row = bytearray()
        for x in range(w):
            known = x in (0, w - 1)
            grey = round(65535 * (0.2 + 0.6 * y / (h - 1))) if known else 12345
            row += struct.pack(">HH", grey, 65535 if known else 65534)
        rows.append(bytes(row))
    write_png(path, w, h, 4, 16, rows)


def transparent(path):
    write_png(path, 8, 8, 6, 8, [bytes((10, 20, 30, 0)) * 8 for _ in range(8)])


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("assets", "samples")
    os.makedirs(out, exist_ok=True)
    holes(os.path.join(out, "diffuse_holes.png"))
    grey_alpha(os.path.join(out, "diffuse_grey_alpha.png"))
    transparent(os.path.join(out, "diffuse_transparent.png"))


if __name__ == "__main__":
    main()
