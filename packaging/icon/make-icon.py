#!/usr/bin/env python3
"""Draws MCA Studio's icon: a rod of automata (discs) striking a plate of them, as
mca-studio.svg (scalable) and mca-studio.png (256 x 256, the same drawing rasterised here with
4 x 4 supersampling), so that the two agree. Standard library only. Run it from anywhere:
    python3 packaging/icon/make-icon.py
"""
import math
import os
import struct
import zlib

SIZE = 256
R = 11.0  # disc radius
BG = (0x1f, 0x2a, 0x44)
PLATE = (0x8f, 0xa9, 0xc8)
HOT = (0xf2, 0x6b, 0x2a)
ROD = (0xf5, 0xc0, 0x4a)


def discs():
    out = []
    d = 2 * R
    h = d * math.sqrt(3) / 2
    # The plate: five rows of a hexagonal lattice across the icon, a crater in its top rows.
    for row in range(5):
        y = 150 + row * h
        off = (row % 2) * R
        x = 24 + off
        while x <= SIZE - 24:
            dist = abs(x - 128)
            if not (row < 2 and dist < 26):
                hot = max(0.0, 1.0 - math.hypot(x - 128, y - 150) / 90.0)
                out.append((x, y, mix(PLATE, HOT, hot)))
            x += d
    # The rod: two columns coming down into the crater.
    for k in range(5):
        y = 150 - k * h
        for x in ((128 - R, 128 + R) if k % 2 == 0 else (128,)):
            out.append((x, y - 4, ROD))
    return out


def mix(a, b, t):
    return tuple(round(a[i] + (b[i] - a[i]) * t) for i in range(3))


def hexcol(c):
    return "#%02x%02x%02x" % c


def write_svg(path, ds):
    parts = [
        '<svg xmlns="http://www.w3.org/2000/svg" width="256" height="256" viewBox="0 0 256 256">',
        '  <title>MCA Studio</title>',
        '  <rect x="8" y="8" width="240" height="240" rx="40" ry="40" fill="%s"/>' % hexcol(BG),
    ]
    for x, y, c in ds:
        parts.append('  <circle cx="%.2f" cy="%.2f" r="%.2f" fill="%s"/>' % (x, y, R - 1.0, hexcol(c)))
    parts.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(parts) + "\n")


def inside_rounded(x, y):
    lo, hi, rad = 8.0, 248.0, 40.0
    if x < lo or x > hi or y < lo or y > hi:
        return False
    cx = min(max(x, lo + rad), hi - rad)
    cy = min(max(y, lo + rad), hi - rad)
    return (x - cx) ** 2 + (y - cy) ** 2 <= rad * rad


def write_png(path, ds):
    ss = 4
    rows = []
    for py in range(SIZE):
        row = bytearray([0])  # filter: none
        cands = [d for d in ds if abs(d[1] - (py + 0.5)) <= R + 1]
        for px in range(SIZE):
            acc = [0, 0, 0, 0]
            for sy in range(ss):
                for sx in range(ss):
                    x = px + (sx + 0.5) / ss
                    y = py + (sy + 0.5) / ss
                    if not inside_rounded(x, y):
                        continue
                    col = BG
                    for dx, dy, c in cands:
                        if (x - dx) ** 2 + (y - dy) ** 2 <= (R - 1.0) ** 2:
                            col = c
                    acc[0] += col[0]
                    acc[1] += col[1]
                    acc[2] += col[2]
                    acc[3] += 255
            n = ss * ss
            a = acc[3] / n
            if a > 0:
                cov = acc[3] / 255
                row += bytes([round(acc[0] / cov), round(acc[1] / cov), round(acc[2] / cov), round(a)])
            else:
                row += bytes([0, 0, 0, 0])
        rows.append(bytes(row))

    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", SIZE, SIZE, 8, 6, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(b"".join(rows), 9))
    png += chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    ds = discs()
    write_svg(os.path.join(here, "mca-studio.svg"), ds)
    write_png(os.path.join(here, "mca-studio.png"), ds)
    print("wrote mca-studio.svg and mca-studio.png in", here)
