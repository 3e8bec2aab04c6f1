#!/usr/bin/env python3
"""Decodes an 8-bit RGB or RGBA PNG (what Chromium's --screenshot writes) with zlib alone and
prints its size, its number of distinct colours and the standard deviation of its luminance.
With --min-colours N and --min-stddev S it exits 1 when the image has fewer colours or less
variance: a blank or single-colour canvas fails.

    png_stats.py shot.png --min-colours 500 --min-stddev 4
"""
import argparse
import struct
import sys
import zlib


def decode(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    channels = {2: 3, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace != 0:
        sys.exit(f"{path}: only 8-bit RGB or RGBA, non-interlaced PNGs are read (depth {depth}, colour type {colour})")
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        previous = line
    return width, height, channels, rows


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("png")
    parser.add_argument("--min-colours", type=int, default=0)
    parser.add_argument("--min-stddev", type=float, default=0.0)
    args = parser.parse_args()
    width, height, channels, rows = decode(args.png)
    colours, total, squares, count = set(), 0.0, 0.0, 0
    for line in rows:
        for x in range(0, width * channels, channels):
            r, g, b = line[x], line[x + 1], line[x + 2]
            colours.add((r, g, b))
            y = 0.2126 * r + 0.7152 * g + 0.0722 * b
            total += y
            squares += y * y
            count += 1
    mean = total / count
    stddev = max(0.0, squares / count - mean * mean) ** 0.5
    print(f"{args.png}: {width}x{height}, {len(colours)} colours, luminance mean {mean:.1f} stddev {stddev:.1f}")
    if len(colours) < args.min_colours or stddev < args.min_stddev:
        print(f"{args.png} looks blank: fewer than {args.min_colours} colours or stddev below {args.min_stddev}")
        sys.exit(1)


main()
