#!/usr/bin/env python3
"""Where pi-wkb's approximation holds (issue 4): the milk sphere of scenes/milk_sphere.json
(skim milk, HG g = 0.9) scaled from radius 0.03 mm (sigma_s r = 0.2 on red: a few scattering
events) to 10 mm (the reference scene: sigma_s' r = 7, diffusive), lit from the camera's side
(the reference scene's light: light must turn by 125 degrees towards the viewer) and from behind
(transmission: 35 degrees). For each, pi-wkb (reading A and B) against volpath; volpath is run
twice with different seeds for half the budget each, and the reference is their average, so
the table states how far the reference's own mean is known.

The camera scales with the sphere, so every image is the same picture of a different medium.
Appends a table to BENCHMARKS.md.

usage: tools/pi_wkb_regimes.py [--out BENCHMARKS.md] [--budget 40] [--size 64x48]
"""
import argparse
import json
import os
import subprocess
import tempfile

PIVOL = "build/bin/pivol"
SCENE = "scenes/milk_sphere.json"
RADII = [0.03, 0.1, 0.3, 1.0, 3.0, 10.0]
LIGHTS = {"front": "[-1,1,1]", "behind": "[0.4,-0.4,-1]"}


def render(out, width, height, defines, extra):
    args = [PIVOL, "render", SCENE, "-o", out, "--width", str(width), "--height", str(height), "-q",
            "-D", 'film/png=""'] + extra
    for d in defines:
        args += ["-D", d]
    subprocess.run(args, check=True, capture_output=True)


def stats(image):
    """Per-channel means of R, G, B (oiiotool --printstats)."""
    out = subprocess.run(["oiiotool", image, "--ch", "R,G,B", "--printstats"], check=True, capture_output=True, text=True)
    line = next(l for l in out.stdout.splitlines() if "Stats Avg:" in l)
    return [float(v) for v in line.split(":")[1].split()[:3]]


def diff(image, reference):
    out = subprocess.run([PIVOL, "diff", "--json", image, reference], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="BENCHMARKS.md")
    ap.add_argument("--budget", type=float, default=40, help="volpath seconds per configuration (two halves)")
    ap.add_argument("--size", default="64x48")
    args = ap.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    lines = ["", "## pi-wkb by regime (scaled milk sphere)", "",
             f"Command: `tools/pi_wkb_regimes.py --budget {args.budget:g} --size {args.size}`: `{SCENE}` with "
             "`-D shapes/0/radius=r -D camera/eye=[0,0,5r]` and the light's `to_light` as named; volpath for "
             f"{args.budget / 2:g} s twice (seeds 1, 2) averaged as the reference; pi-wkb at 4 spp, defaults "
             "(reading A) and `path=B`. Relative bias = mean(image - reference) / mean(reference) per channel; "
             "'reference mean known to' = |mean(run 1) - mean(run 2)| / (their sum), green.", "",
             "| radius (mm) | sigma_s r (R, B) | light | pi-wkb A: relative bias R, G, B | pi-wkb B: relative bias R, G, B | reference mean known to |",
             "|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as tmp:
        for light_name, to_light in LIGHTS.items():
            for r in RADII:
                scene = [f"shapes/0/radius={r}", f"camera/eye=[0,0,{5 * r}]", f"lights/0/to_light={to_light}"]
                runs = []
                for seed in (1, 2):
                    out = f"{tmp}/volpath_{seed}.exr"
                    render(out, width, height, scene,
                           ["--integrator", "volpath", "--time-budget", str(args.budget / 2), "--seed", str(seed)])
                    runs.append(out)
                reference = f"{tmp}/reference.exr"
                subprocess.run(["oiiotool", runs[0], "--ch", "R,G,B", runs[1], "--ch", "R,G,B", "--add", "--mulc", "0.5",
                                "-o", reference], check=True)
                m1, m2 = stats(runs[0])[1], stats(runs[1])[1]
                mean = stats(reference)
                cells = []
                for path in ("A", "B"):
                    image = f"{tmp}/pi_{path}.exr"
                    render(image, width, height, scene + [f"integrator/path={path}"], ["--integrator", "pi-wkb", "--spp", "4"])
                    bias = diff(image, reference)["mean_bias"]
                    cells.append(", ".join(f"{100 * b / m:+.0f} %" for b, m in zip(bias, mean)))
                lines.append(f"| {r:g} | {7.0 * r:.2g}, {19.0 * r:.2g} | {light_name} | {cells[0]} | {cells[1]} | "
                             f"{100 * abs(m1 - m2) / (m1 + m2):.1f} % |")
                print(lines[-1], flush=True)
    with open(args.out, "a") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
