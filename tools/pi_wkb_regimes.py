#!/usr/bin/env python3
"""Where each estimator holds: the milk sphere of scenes/milk_sphere.json (skim milk, HG g = 0.9)
scaled from radius 0.03 mm (sigma_s r = 0.2 on red: a few scattering events) to 10 mm (the
reference scene: sigma_s' r = 7, diffusive), lit from the camera's side (the reference scene's
light: light must turn by 125 degrees towards the viewer) and from behind (transmission: 35
degrees). For each configuration every estimator (pi-wkb's readings A and B, diffusion and
hybrid, which is pi-wkb with ms = auto, each with the grid solve and the beam profile, and
mc-diffusion, volpath ending in diffusion, and mc-similarity, volpath going on in the
delta-Eddington medium) is measured against volpath; volpath is run twice with different seeds for half
the budget each, and the reference is their average, so the table states how far the
reference's own mean is known.

The camera scales with the sphere, so every image is the same picture of a different medium.
Writes its table as a block of BENCHMARKS.md (tools/benchmarks_md.py), leaving the rest of the
file as it is: `pi_wkb_regimes` (the section "Estimators by regime") with the default estimators,
`pi_wkb_regimes ESTIMATORS` with others, so that a run with a few columns replaces no other table.

usage: tools/pi_wkb_regimes.py [--out BENCHMARKS.md] [--budget 40] [--size 64x48]
                               [--estimators "pi-wkb A,diffusion"] [--references DIR]
"""
import argparse
import os
import subprocess
import tempfile

from benchmarks_md import write_block
from pivol_images import channel_means, diff_metrics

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


# The estimators compared, in the table's column order: name -> (integrator, extra defines,
# samples per pixel). The deterministic ones (per camera ray) need few samples; mc-diffusion and
# mc-similarity are Monte Carlo, and their image means need more.
ESTIMATORS = {
    "pi-wkb A": ("pi-wkb", [], 4),
    "pi-wkb B": ("pi-wkb", ["integrator/path=B"], 4),
    "diffusion": ("diffusion", [], 4),
    "diffusion beam": ("diffusion", ["integrator/diffusion_model=beam"], 4),
    "hybrid": ("hybrid", [], 4),
    "hybrid beam": ("hybrid", ["integrator/diffusion_model=beam"], 4),
    "mc-diffusion": ("mc-diffusion", [], 512),
    "mc-similarity": ("mc-similarity", [], 512),
}


def reference(directory, width, height, scene, budget):
    """volpath for budget/2 seconds twice (seeds 1, 2) and their average, kept in `directory`
    under a name made of the configuration, so a second run of the tool reuses it."""
    key = "_".join(d.split("=")[1].strip("[]").replace(",", "_") for d in scene) + f"_{width}x{height}_{budget:g}"
    runs = [f"{directory}/volpath_{key}_seed{seed}.exr" for seed in (1, 2)]
    for seed, out in zip((1, 2), runs):
        if not os.path.exists(out):
            render(out, width, height, scene,
                   ["--integrator", "volpath", "--time-budget", str(budget / 2), "--seed", str(seed)])
    average = f"{directory}/reference_{key}.exr"
    if not os.path.exists(average):
        subprocess.run(["oiiotool", runs[0], "--ch", "R,G,B", runs[1], "--ch", "R,G,B", "--add", "--mulc", "0.5",
                        "-o", average], check=True)
    m1, m2 = channel_means(runs[0])[1], channel_means(runs[1])[1]
    return average, abs(m1 - m2) / (m1 + m2)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="BENCHMARKS.md")
    ap.add_argument("--budget", type=float, default=40, help="volpath seconds per configuration (two halves)")
    ap.add_argument("--size", default="64x48")
    ap.add_argument("--estimators", default=",".join(ESTIMATORS), help="comma-separated columns, of: " +
                    ", ".join(ESTIMATORS))
    ap.add_argument("--references", help="folder that keeps the volpath references between runs (default: a "
                    "temporary one)")
    args = ap.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    columns = args.estimators.split(",")
    unknown = [c for c in columns if c not in ESTIMATORS]
    if unknown:
        ap.error(f"unknown estimator {unknown[0]!r} (expected some of: {', '.join(ESTIMATORS)})")
    described = "; ".join(f"{c}: `--integrator {ESTIMATORS[c][0]}" + "".join(f" -D {d}" for d in ESTIMATORS[c][1]) +
                          f" --spp {ESTIMATORS[c][2]}`" for c in columns)
    lines = ["", "## Estimators by regime (scaled milk sphere)", "",
             f"Command: `tools/pi_wkb_regimes.py --budget {args.budget:g} --size {args.size}`: `{SCENE}` with "
             "`-D shapes/0/radius=r -D camera/eye=[0,0,5r]` and the light's `to_light` as named; volpath for "
             f"{args.budget / 2:g} s twice (seeds 1, 2) averaged as the reference; the estimators: {described}. "
             "Relative bias = mean(image - reference) / mean(reference) per channel; "
             "'reference mean known to' = |mean(run 1) - mean(run 2)| / (their sum), green.", "",
             "| radius (mm) | sigma_s r (R, B) | light | " + " | ".join(f"{c}: bias R, G, B" for c in columns) +
             " | reference mean known to |",
             "|---|---|---|" + "---|" * len(columns) + "---|"]
    with tempfile.TemporaryDirectory() as tmp:
        keep = args.references or tmp
        os.makedirs(keep, exist_ok=True)
        for light_name, to_light in LIGHTS.items():
            for r in RADII:
                scene = [f"shapes/0/radius={r}", f"camera/eye=[0,0,{5 * r}]", f"lights/0/to_light={to_light}"]
                ref, known = reference(keep, width, height, scene, args.budget)
                mean = channel_means(ref)
                cells = []
                for column in columns:
                    integrator, defines, spp = ESTIMATORS[column]
                    image = f"{tmp}/estimate.exr"
                    render(image, width, height, scene + defines, ["--integrator", integrator, "--spp", str(spp)])
                    bias = diff_metrics(PIVOL, image, ref)["mean_bias"]
                    cells.append(", ".join(f"{100 * b / m:+.0f} %" for b, m in zip(bias, mean)))
                lines.append(f"| {r:g} | {7.0 * r:.2g}, {19.0 * r:.2g} | {light_name} | " + " | ".join(cells) +
                             f" | {100 * known:.1f} % |")
                print(lines[-1], flush=True)
    block = "pi_wkb_regimes" + ("" if columns == list(ESTIMATORS) else " " + ",".join(columns))
    write_block(args.out, block, "\n".join(lines))


if __name__ == "__main__":
    main()
