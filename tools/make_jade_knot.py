#!/usr/bin/env python3
"""Writes pivol's shipped textured translucent asset: a trefoil-knot tube as a PLY mesh with
texture coordinates (u, v per vertex, as pbrt-v4's plymesh reads them), and its albedo texture, a procedural jade (green stone with pale veins), as an 8-bit
sRGB PNG. Both are generated here from formulas, with the standard library only.

The knot's centre line is the trefoil (sin t + 2 sin 2t, cos t - 2 cos 2t, -sin 3t) scaled by
`--scale`; the tube of radius `--radius` around it has `--n-along` x `--n-around` quads, its
frame carried along the curve by parallel transport (rotation-minimising, Wang et al. 2008's
double reflection) with the frame's leftover twist spread evenly, so the tube closes on itself.
u runs along the knot (`--u-repeats` times round the texture), v around the tube. Normals face
outwards (counter-clockwise seen from outside), the mesh is closed once the seams' duplicated
vertices are welded, as pivol's loader does.

The texture is tileable in both directions: a periodic value-noise fBm turned into veins by
|sin(k (x + w fBm))|, between a deep and a pale jade green, reflectances within (0, 0.9).

scenes/jade_knot.ply and scenes/jade_knot_albedo.png are
`tools/make_jade_knot.py scenes/jade_knot.ply scenes/jade_knot_albedo.png` (the defaults).

usage: tools/make_jade_knot.py OUT.ply OUT.png [--scale S] [--radius R] [--n-along N]
                               [--n-around M] [--u-repeats K] [--texture-size T] [--seed S]
"""
import argparse
import math
import random
import struct
import zlib


def trefoil(t, scale):
    return (scale * (math.sin(t) + 2 * math.sin(2 * t)), scale * (math.cos(t) - 2 * math.cos(2 * t)),
            scale * -math.sin(3 * t))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def mul(a, s):
    return tuple(x * s for x in a)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(a):
    return mul(a, 1.0 / math.sqrt(dot(a, a)))


def transported_frames(points):
    """Rotation-minimising frames (Wang, Juttler, Zheng and Liu 2008, double reflection) along
    the closed polyline, with the holonomy's twist spread so that the last frame meets the first."""
    n = len(points)
    tangents = [normalize(sub(points[(i + 1) % n], points[i - 1])) for i in range(n)]
    t0 = tangents[0]
    helper = (0.0, 0.0, 1.0) if abs(t0[2]) < 0.9 else (1.0, 0.0, 0.0)
    r = normalize(cross(t0, helper))
    normals = [r]
    for i in range(n):
        x0, x1 = points[i], points[(i + 1) % n]
        t_i, t_next = tangents[i], tangents[(i + 1) % n]
        v1 = sub(x1, x0)
        c1 = dot(v1, v1)
        r_l = sub(r, mul(v1, 2 * dot(v1, r) / c1))
        t_l = sub(t_i, mul(v1, 2 * dot(v1, t_i) / c1))
        v2 = sub(t_next, t_l)
        c2 = dot(v2, v2)
        r = sub(r_l, mul(v2, 2 * dot(v2, r_l) / c2)) if c2 > 1e-300 else r_l
        normals.append(r)
    # The frame carried once round, against the first: the twist to undo along the way.
    end, start = normals[n], normals[0]
    twist = math.atan2(dot(cross(start, end), tangents[0]), dot(start, end))
    frames = []
    for i in range(n):
        angle = -twist * i / n
        t = tangents[i]
        nrm = normals[i]
        b = cross(t, nrm)
        nrm = add(mul(nrm, math.cos(angle)), mul(b, math.sin(angle)))
        frames.append((nrm, cross(t, nrm)))
    return frames


def write_knot(path, scale, radius, n_along, n_around, u_repeats):
    """A binary little-endian PLY: vertices x y z u v (float), triangles (uchar count, int indices)."""
    centres = [trefoil(2 * math.pi * i / n_along, scale) for i in range(n_along)]
    frames = transported_frames(centres)
    # Vertices on a (n_along + 1) x (n_around + 1) grid: the seams repeat positions with their own
    # texture coordinates (u = u_repeats and v = 1).
    vertices = bytearray()
    for i in range(n_along + 1):
        c = centres[i % n_along]
        nrm, bin_ = frames[i % n_along]
        for j in range(n_around + 1):
            phi = 2 * math.pi * (j % n_around) / n_around  # the seam repeats the first position exactly
            p = add(c, add(mul(nrm, radius * math.cos(phi)), mul(bin_, radius * math.sin(phi))))
            vertices += struct.pack("<5f", *p, u_repeats * i / n_along, j / n_around)
    index = lambda i, j: i * (n_around + 1) + j
    faces = bytearray()
    for i in range(n_along):
        for j in range(n_around):
            a, b, c, d = index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)
            # Around the tube counter-clockwise about the tangent: outward faces are a, d, c, b.
            faces += struct.pack("<B3i", 3, a, d, c) + struct.pack("<B3i", 3, a, c, b)
    header = (f"ply\nformat binary_little_endian 1.0\n"
              f"comment trefoil-knot tube: scale {scale:g}, radius {radius:g}, {n_along} x {n_around} quads "
              f"(tools/make_jade_knot.py)\n"
              f"element vertex {(n_along + 1) * (n_around + 1)}\nproperty float x\nproperty float y\n"
              f"property float z\nproperty float u\nproperty float v\n"
              f"element face {2 * n_along * n_around}\nproperty list uchar int vertex_indices\nend_header\n")
    with open(path, "wb") as f:
        f.write(header.encode() + vertices + faces)


def periodic_noise(size, cells, rng):
    """Value noise on a cells x cells lattice, periodic over the texture, smoothstep-interpolated."""
    lattice = [[rng.random() for _ in range(cells)] for _ in range(cells)]

    def cell(i):  # the lattice cell of texel i and its smoothstep weight
        f = i * cells / size
        t = f - int(f)
        return int(f), t * t * (3 - 2 * t)

    out = []
    for y in range(size):
        y0, sy = cell(y)
        row = []
        for x in range(size):
            x0, sx = cell(x)
            a, b = lattice[y0 % cells][x0 % cells], lattice[y0 % cells][(x0 + 1) % cells]
            c, d = lattice[(y0 + 1) % cells][x0 % cells], lattice[(y0 + 1) % cells][(x0 + 1) % cells]
            row.append((a * (1 - sx) + b * sx) * (1 - sy) + (c * (1 - sx) + d * sx) * sy)
        out.append(row)
    return out


def srgb_encode(linear):
    v = linear * 12.92 if linear <= 0.0031308 else 1.055 * linear ** (1 / 2.4) - 0.055
    return max(0, min(255, round(v * 255)))


def write_jade(path, size, seed):
    rng = random.Random(seed)
    octaves = [periodic_noise(size, 4 << k, rng) for k in range(4)]
    deep, pale = (0.04, 0.32, 0.10), (0.55, 0.80, 0.55)  # linear reflectances
    rows = []
    for y in range(size):
        row = bytearray([0])  # PNG filter type 0
        for x in range(size):
            fbm = sum(octaves[k][y][x] * 0.5 ** k for k in range(4)) / 1.875
            vein = abs(math.sin(2 * math.pi * (2 * x / size + 1.5 * fbm)))
            w = vein ** 6  # thin pale veins in deep green
            shade = 0.85 + 0.3 * octaves[1][y][x]
            for c in range(3):
                row.append(srgb_encode(min(0.9, shade * (deep[c] * (1 - w) + pale[c] * w))))
        rows.append(bytes(row))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", size, size, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(b"".join(rows), 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ply")
    ap.add_argument("png")
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--radius", type=float, default=0.5)
    ap.add_argument("--n-along", type=int, default=256)
    ap.add_argument("--n-around", type=int, default=24)
    ap.add_argument("--u-repeats", type=int, default=6)
    ap.add_argument("--texture-size", type=int, default=256)
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args()
    if not (args.radius > 0 and args.scale > 0 and args.n_along >= 8 and args.n_around >= 3):
        ap.error("need a positive scale and radius, n-along >= 8 and n-around >= 3")
    write_knot(args.ply, args.scale, args.radius, args.n_along, args.n_around, args.u_repeats)
    write_jade(args.png, args.texture_size, args.seed)


if __name__ == "__main__":
    main()
