#!/usr/bin/env python3
"""Decodes an 8-bit RGB or RGBA PNG (what Chromium's --screenshot writes) with zlib alone and
prints its size, its number of distinct colours and the standard deviation of its luminance.
With --min-colours N and --min-stddev S it exits 1 when the image has fewer colours or less
variance: a blank or single-colour canvas fails. With --differs-from OTHER.png and
--min-difference D it also prints the mean absolute difference of the two images' RGB channels
(0..255) over the area they share (both anchored at the top left) and exits 1 below D: two
pictures of different views must not be nearly the same picture; with --max-difference E it
exits 1 above E: two pictures of the same view must be nearly the same picture.

    png_stats.py shot.png --min-colours 500 --min-stddev 4
    png_stats.py scene.png --min-colours 1000 --min-stddev 4 --differs-from surface.png --min-difference 20
    png_stats.py scene.png --differs-from host-frame.png --max-difference 6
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
    parser.add_argument("--differs-from", metavar="OTHER_PNG")
    parser.add_argument("--min-difference", type=float, default=0.0)
    parser.add_argument("--max-difference", type=float, default=float("inf"))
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
    if args.differs_from:
        difference = mean_difference((width, height, channels, rows), decode(args.differs_from))
        print(f"{args.png} against {args.differs_from}: mean absolute difference {difference:.1f} of 255")
        if difference < args.min_difference:
            print(f"{args.png} is nearly {args.differs_from}: difference below {args.min_difference}")
            sys.exit(1)
        if difference > args.max_difference:
            print(f"{args.png} is not {args.differs_from}: difference above {args.max_difference}")
            sys.exit(1)


def mean_difference(a, b):
    """Mean |a − b| over the RGB channels of the pixels both images have (top-left anchored)."""
    (wa, ha, ca, ra), (wb, hb, cb, rb) = a, b
    width, height = min(wa, wb), min(ha, hb)
    total = 0
    for y in range(height):
        la, lb = ra[y], rb[y]
        for x in range(width):
            pa, pb = x * ca, x * cb
            total += abs(la[pa] - lb[pb]) + abs(la[pa + 1] - lb[pb + 1]) + abs(la[pa + 2] - lb[pb + 2])
    return total / (3 * width * height)


main()
