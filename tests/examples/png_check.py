#!/usr/bin/env python3
"""Checks screenshots of the windowed examples (Python standard library only).

  png_check.py project CAMERA W H X Y Z
      prints the pixel of world point (X, Y, Z) for CAMERA = "yaw,pitch,distance,tx,ty,tz,fov":
      an independent implementation of the examples' orbit camera (z up, gluLookAt,
      gluPerspective with near = distance/100, far = distance*100).
  png_check.py marker PNG RRGGBB X Y TOL [MIN_PIXELS]
      the pixels of colour RRGGBB (each channel within 8) must exist (at least MIN_PIXELS,
      default 4) and their centroid must be within TOL pixels of (X, Y).
  png_check.py pixel PNG RRGGBB X Y RADIUS
      some pixel of colour RRGGBB lies within RADIUS pixels of (X, Y).
  png_check.py absent PNG RRGGBB
      no pixel has colour RRGGBB.
  png_check.py compress IN.png OUT.png
      re-encodes a screenshot with zlib compression (for docs/images).
Exit status 0 when the check holds, 1 otherwise (with a message).
"""
import math
import struct
import sys
import zlib


def read_png(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        if zlib.crc32(kind + body) & 0xFFFFFFFF != crc:
            raise ValueError(f"{path}: bad CRC in {kind!r} chunk")
        if kind == b"IHDR":
            width, height, depth, ctype = struct.unpack(">IIBB", body[:10])
            if depth != 8 or ctype != 2:
                raise ValueError(f"{path}: expected 8-bit RGB, got depth {depth} type {ctype}")
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)  # also verifies the Adler-32 checksum
    stride = width * 3
    rows, prev = [], bytearray(stride)
    for y in range(height):
        base = y * (stride + 1)
        ftype, line = raw[base], bytearray(raw[base + 1:base + 1 + stride])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0
            b = prev[i]
            c = prev[i - 3] if i >= 3 else 0
            if ftype == 1:
                line[i] = (line[i] + a) & 255
            elif ftype == 2:
                line[i] = (line[i] + b) & 255
            elif ftype == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ftype == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, rows


def matching(rows, width, rgb, tol=8):
    r0, g0, b0 = (rgb >> 16) & 255, (rgb >> 8) & 255, rgb & 255
    for y, row in enumerate(rows):
        for x in range(width):
            r, g, b = row[3 * x], row[3 * x + 1], row[3 * x + 2]
            if abs(r - r0) <= tol and abs(g - g0) <= tol and abs(b - b0) <= tol:
                yield x + 0.5, y + 0.5


def project(camera, width, height, point):
    yaw, pitch, dist, tx, ty, tz, fov = camera
    yaw, pitch = math.radians(yaw), math.radians(pitch)
    target = (tx, ty, tz)
    eye = (tx + dist * math.cos(pitch) * math.cos(yaw),
           ty + dist * math.cos(pitch) * math.sin(yaw),
           tz + dist * math.sin(pitch))

    def sub(a, b):
        return tuple(x - y for x, y in zip(a, b))

    def dot(a, b):
        return sum(x * y for x, y in zip(a, b))

    def cross(a, b):
        return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])

    def unit(a):
        n = math.sqrt(dot(a, a))
        return tuple(x / n for x in a)

    f = unit(sub(target, eye))
    s = unit(cross(f, (0, 0, 1)))
    u = cross(s, f)
    rel = sub(point, eye)
    xe, ye, ze = dot(rel, s), dot(rel, u), -dot(rel, f)  # eye space, camera looks down -z
    t = 1 / math.tan(math.radians(fov) / 2)
    aspect = width / height
    ndc_x, ndc_y = (t / aspect) * xe / -ze, t * ye / -ze
    return (ndc_x + 1) / 2 * width, (1 - ndc_y) / 2 * height


def main(argv):
    cmd = argv[1]
    if cmd == "project":
        camera = [float(v) for v in argv[2].split(",")]
        w, h = int(argv[3]), int(argv[4])
        x, y = project(camera, w, h, tuple(float(v) for v in argv[5:8]))
        print(f"{x:.1f} {y:.1f}")
        return 0
    if cmd == "compress":  # re-encode an uncompressed screenshot for the docs (smaller)
        width, height, rows = read_png(argv[2])
        raw = b"".join(b"\x00" + r for r in rows)

        def chunk(kind, body):
            return (struct.pack(">I", len(body)) + kind + body +
                    struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

        with open(argv[3], "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
                    chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
        return 0
    width, height, rows = read_png(argv[2])
    rgb = int(argv[3], 16)
    if cmd == "absent":
        found = next(matching(rows, width, rgb), None)
        if found:
            print(f"{argv[2]}: colour {argv[3]} found at {found}")
            return 1
        return 0
    x, y, tol = float(argv[4]), float(argv[5]), float(argv[6])
    pts = list(matching(rows, width, rgb))
    if cmd == "marker":
        need = int(argv[7]) if len(argv) > 7 else 4
        if len(pts) < need:
            print(f"{argv[2]}: only {len(pts)} pixels of colour {argv[3]} (need {need})")
            return 1
        cx = sum(p[0] for p in pts) / len(pts)
        cy = sum(p[1] for p in pts) / len(pts)
        d = math.hypot(cx - x, cy - y)
        if d > tol:
            print(f"{argv[2]}: colour {argv[3]} centred at ({cx:.1f}, {cy:.1f}), "
                  f"expected ({x:.1f}, {y:.1f}) within {tol} px (off by {d:.1f})")
            return 1
        return 0
    if cmd == "pixel":
        best = min((math.hypot(p[0] - x, p[1] - y) for p in pts), default=math.inf)
        if best > tol:
            print(f"{argv[2]}: no pixel of colour {argv[3]} within {tol} px of ({x:.1f}, {y:.1f}) "
                  f"(nearest {best:.1f} px)")
            return 1
        return 0
    print(f"unknown command {cmd}")
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
