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
  png_check.py shape PNG RRGGBB X Y TOL SHAPE
      the pixels of colour RRGGBB within 16 px of (X, Y) form the snap marker SHAPE (square,
      triangle, circle, diamond, cross, perpendicular, plus, parallel, near, grid, special,
      ortho) centred within TOL px of (X, Y): every shape is rasterised here from its own
      description (the same strokes freecad_snap draws, as OpenGL fills quads: pixel centres
      inside), aligned to the found pixels, and SHAPE must be the best match (intersection
      over union >= 0.6) with its centre within TOL.
  png_check.py line PNG RRGGBB X0 Y0 X1 Y1 RADIUS MIN_FRACTION
      along the segment (X0, Y0)-(X1, Y1), at least MIN_FRACTION of the points (one per
      pixel) have a pixel of colour RRGGBB within RADIUS (dotted guide lines, wires).
  png_check.py circle3d CAMERA W H PNG RRGGBB CX CY CZ NX NY NZ R RADIUS MIN_FRACTION
      the same for the projection of the world circle (centre, normal, radius).
  png_check.py snaps OUTPUT EXPECTED
      freecad_snap --print lines against expected lines, one each, in order:
        EVENT none                               (EVENT: mouse, click or print)
        EVENT MODE X Y Z [line X0 Y0 Z0 X1 Y1 Z1 | circle CX CY CZ NX NY NZ R]
      numbers equal within 1e-3, or within T when written VALUE~T.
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


# Snap markers as freecad_snap draws them (demo_support.c ds_marker_*): lists of strokes
# (x0, y0, x1, y1, width) relative to the centre, or filled rectangles (x0, y0, x1, y1, None).
def _square(r, w):
    return [(-r, -r, r, -r, w), (r, -r, r, r, w), (r, r, -r, r, w), (-r, r, -r, -r, w)]


def _diamond(r, w):
    return [(0, -r, r, 0, w), (r, 0, 0, r, w), (0, r, -r, 0, w), (-r, 0, 0, -r, w)]


def _cross(r, w):
    return [(-r, -r, r, r, w), (-r, r, r, -r, w)]


def _plus(r, w):
    return [(-r, 0, r, 0, w), (0, -r, 0, r, w)]


def _circle(r, w, n=24):
    pts = [(r * math.cos(2 * math.pi * i / n), r * math.sin(2 * math.pi * i / n)) for i in range(n + 1)]
    return [(pts[i][0], pts[i][1], pts[i + 1][0], pts[i + 1][1], w) for i in range(n)]


def _triangle(r, w):
    h = 0.866 * r
    return [(0, -r, r, h, w), (r, h, -r, h, w), (-r, h, 0, -r, w)]


def _perpendicular(r, w):
    return [(-r, r, r, r, w), (0, r, 0, -r, w), (0, 0.4 * r, 0.6 * r, 0.4 * r, w),
            (0.6 * r, 0.4 * r, 0.6 * r, r, w)]


def _parallel(r, w):
    return [(-0.9 * r, r, -0.1 * r, -r, w), (0.1 * r, r, 0.9 * r, -r, w)]


SHAPES = {
    "square": _square(7, 2.5),
    "triangle": _triangle(8, 2.5),
    "circle": _circle(7, 2.5),
    "diamond": _diamond(8, 2.5),
    "cross": _cross(7, 2.5),
    "perpendicular": _perpendicular(8, 2.5),
    "plus": _plus(8, 2.5),
    "parallel": _parallel(7, 2.5),
    "near": _diamond(5, 2),
    "grid": _cross(5, 1.5) + _square(5, 1.5),
    "special": [(-5, -5, 5, 5, None)],
    "ortho": _plus(9, 2) + _square(4.5, 2),
}


def _covered(strokes, px, py):
    for x0, y0, x1, y1, w in strokes:
        if w is None:
            if x0 <= px <= x1 and y0 <= py <= y1:
                return True
            continue
        dx, dy = x1 - x0, y1 - y0
        length = math.hypot(dx, dy)
        if length == 0:
            continue
        t = ((px - x0) * dx + (py - y0) * dy) / length
        n = abs((px - x0) * dy - (py - y0) * dx) / length
        if 0 <= t <= length and n <= w / 2:
            return True
    return False


def rasterise(strokes, cx, cy, window):
    # Pixel (x, y) is covered when its centre (x + 0.5, y + 0.5) is inside a stroke quad.
    return {(x, y) for (x, y) in window if _covered(strokes, x + 0.5 - cx, y + 0.5 - cy)}


def match_shape(found, x, y):
    # Best (iou, shape, cx, cy): each shape aligned by its bounding-box centre to the found
    # pixels' one, then refined by half-pixel shifts.
    window = {(i, j) for i in range(int(x) - 20, int(x) + 21) for j in range(int(y) - 20, int(y) + 21)}
    fx = (min(p[0] for p in found) + max(p[0] for p in found) + 1) / 2
    fy = (min(p[1] for p in found) + max(p[1] for p in found) + 1) / 2
    best, per_shape = None, {}
    for name, strokes in SHAPES.items():
        own = rasterise(strokes, 0.0, 0.0, {(i, j) for i in range(-12, 12) for j in range(-12, 12)})
        ox = (min(p[0] for p in own) + max(p[0] for p in own) + 1) / 2
        oy = (min(p[1] for p in own) + max(p[1] for p in own) + 1) / 2
        for sx in (-0.5, 0.0, 0.5):
            for sy in (-0.5, 0.0, 0.5):
                cx, cy = fx - ox + sx, fy - oy + sy
                ideal = rasterise(strokes, cx, cy, window)
                iou = len(ideal & found) / max(1, len(ideal | found))
                if best is None or iou > best[0]:
                    best = (iou, name, cx, cy)
                per_shape[name] = max(per_shape.get(name, 0.0), iou)
    runner_up = max((v, k) for k, v in per_shape.items() if k != best[1])
    return best + runner_up[::-1]


def fraction_near(rows, width, height, rgb, points, radius):
    r0, g0, b0 = (rgb >> 16) & 255, (rgb >> 8) & 255, rgb & 255
    rr = int(math.ceil(radius))

    def near(px, py):
        for j in range(int(py) - rr, int(py) + rr + 1):
            if not 0 <= j < height:
                continue
            row = rows[j]
            for i in range(int(px) - rr, int(px) + rr + 1):
                if not 0 <= i < width or math.hypot(i + 0.5 - px, j + 0.5 - py) > radius:
                    continue
                r, g, b = row[3 * i], row[3 * i + 1], row[3 * i + 2]
                if abs(r - r0) <= 8 and abs(g - g0) <= 8 and abs(b - b0) <= 8:
                    return True
        return False

    points = list(points)
    return sum(1 for p in points if near(*p)) / max(1, len(points))


def _number(expected, got):
    value, _, tol = expected.partition("~")
    return abs(float(value) - float(got)) <= (float(tol) if tol else 1e-3)


def check_snaps(output, expected):
    got = [l.split() for l in open(output) if l.strip()]
    want = [l.split() for l in open(expected) if l.strip() and not l.startswith("#")]
    errors = []
    if len(got) != len(want):
        errors.append(f"{len(got)} lines, expected {len(want)}")
    for n, (g, w) in enumerate(zip(got, want), 1):
        line = " ".join(g)
        try:
            arrow = g.index("->")
            event, snap = g[0], g[arrow + 1:]
            if event != w[0] or snap[0] != "snap" or snap[1] != w[1]:
                raise ValueError("event or mode")
            if w[1] == "none":
                if len(snap) != 2:
                    raise ValueError("extra fields")
                continue
            if snap[2] != "point" or not all(_number(e, v) for e, v in zip(w[2:5], snap[3:6])):
                raise ValueError("point")
            guide = snap[snap.index("guide") + 1:] if "guide" in snap else []
            if (guide[:1] or ["none"])[0] != (w[5:6] or ["none"])[0]:
                raise ValueError("guide kind")
            if len(guide) != len(w[5:]) or not all(_number(e, v) for e, v in zip(w[6:], guide[1:])):
                raise ValueError("guide geometry")
        except (ValueError, IndexError) as e:
            errors.append(f"line {n}: {line}\n  expected {' '.join(w)} ({e})")
    for e in errors:
        print(e)
    return 1 if errors else 0


def main(argv):
    cmd = argv[1]
    if cmd == "snaps":
        return check_snaps(argv[2], argv[3])
    if cmd == "circle3d":
        camera = [float(v) for v in argv[2].split(",")]
        w, h = int(argv[3]), int(argv[4])
        width, height, rows = read_png(argv[5])
        rgb = int(argv[6], 16)
        c = [float(v) for v in argv[7:10]]
        nrm = [float(v) for v in argv[10:13]]
        radius, near_px, need = float(argv[13]), float(argv[14]), float(argv[15])
        a = (1.0, 0.0, 0.0) if abs(nrm[0]) < 0.9 * math.hypot(*nrm) else (0.0, 1.0, 0.0)
        e1 = (nrm[1] * a[2] - nrm[2] * a[1], nrm[2] * a[0] - nrm[0] * a[2], nrm[0] * a[1] - nrm[1] * a[0])
        l1 = math.sqrt(sum(v * v for v in e1))
        e1 = tuple(v / l1 for v in e1)
        ln = math.sqrt(sum(v * v for v in nrm))
        n = tuple(v / ln for v in nrm)
        e2 = (n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2], n[0] * e1[1] - n[1] * e1[0])
        pts = []
        for k in range(360):
            t = 2 * math.pi * k / 360
            p = tuple(c[i] + radius * (math.cos(t) * e1[i] + math.sin(t) * e2[i]) for i in range(3))
            pts.append(project(camera, w, h, p))
        f = fraction_near(rows, width, height, rgb, pts, near_px)
        if f < need:
            print(f"{argv[5]}: colour {argv[6]} along the circle at {f:.2f} of the points, need {need}")
            return 1
        return 0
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
    if cmd == "shape":
        shape = argv[7]
        found = {(int(p[0]), int(p[1])) for p in pts if math.hypot(p[0] - x, p[1] - y) <= 16}
        if len(found) < 4:
            print(f"{argv[2]}: no marker of colour {argv[3]} near ({x:.1f}, {y:.1f})")
            return 1
        iou, name, cx, cy, other, other_iou = match_shape(found, x, y)
        if name != shape or iou < 0.6:
            print(f"{argv[2]}: marker near ({x:.1f}, {y:.1f}) looks like a {name} "
                  f"(intersection over union {iou:.2f}), expected a {shape}")
            return 1
        d = math.hypot(cx - x, cy - y)
        if d > tol:
            print(f"{argv[2]}: {shape} marker centred at ({cx:.1f}, {cy:.1f}), expected "
                  f"({x:.1f}, {y:.1f}) within {tol} px (off by {d:.1f})")
            return 1
        print(f"{shape} at ({cx:.1f}, {cy:.1f}), intersection over union {iou:.2f} "
              f"(next best: {other} {other_iou:.2f})")
        return 0
    if cmd == "line":
        x1, y1, need = float(argv[6]), float(argv[7]), float(argv[9])
        radius = float(argv[8])
        n = max(2, int(math.hypot(x1 - x, y1 - y)))
        f = fraction_near(rows, width, height, rgb, ((x + (x1 - x) * k / n, y + (y1 - y) * k / n) for k in range(n + 1)), radius)
        if f < need:
            print(f"{argv[2]}: colour {argv[3]} along ({x:.1f}, {y:.1f})-({x1:.1f}, {y1:.1f}) at {f:.2f} "
                  f"of the points, need {need}")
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
