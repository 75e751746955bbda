#!/usr/bin/env python3
"""Writes a closed torus as an OBJ: major radius R (centre of the tube to the axis), minor
radius a (the tube's), n_major x n_minor quads split into triangles, the axis along z, normals
facing outwards (counter-clockwise seen from outside). scenes/torus.obj is
`tools/make_torus.py scenes/torus.obj --major 20 --minor 8 --n-major 128 --n-minor 64`.

usage: tools/make_torus.py OUT.obj [--major R] [--minor a] [--n-major N] [--n-minor M]
"""
import argparse
import math


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--major", type=float, default=20.0)
    ap.add_argument("--minor", type=float, default=8.0)
    ap.add_argument("--n-major", type=int, default=128)
    ap.add_argument("--n-minor", type=int, default=64)
    args = ap.parse_args()
    if not 0 < args.minor < args.major:
        ap.error("need 0 < minor < major")
    n, m = args.n_major, args.n_minor
    lines = [f"# torus: R = {args.major:g}, a = {args.minor:g}, {n} x {m} quads (tools/make_torus.py)"]
    for i in range(n):
        u = 2 * math.pi * i / n
        for j in range(m):
            v = 2 * math.pi * j / m
            r = args.major + args.minor * math.cos(v)
            lines.append(f"v {r * math.cos(u):.6f} {r * math.sin(u):.6f} {args.minor * math.sin(v):.6f}")
    index = lambda i, j: (i % n) * m + (j % m) + 1  # OBJ indices start at 1
    for i in range(n):
        for j in range(m):
            a, b, c, d = index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)
            lines.append(f"f {a} {b} {c}")
            lines.append(f"f {a} {c} {d}")
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
