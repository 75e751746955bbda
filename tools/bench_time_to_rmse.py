#!/usr/bin/env python3
"""How long `volpath` needs to reach each estimator's RMSE on one scene, and the estimators' local
error (issue 11's targets): bias per channel, 8x8 blocks within 10 %, speckle (`pivol diff`).

The reference is one `volpath` render of --reference-spp samples made as two halves (`render
--samples`, joined by `pivol merge`, equal to one run bit for bit). The halves are independent,
so MSE(half A, half B) / 4 is the merged reference's own noise, taken out of every estimator's
MSE, and MSE(A, B) / 2 times the half's spp is the variance of one `volpath` sample: `volpath`
at s samples has MSE variance / s, and its time to an MSE is its time per sample (the median
whole-process time of --volpath-spp renders, run between the estimators' so that the host's
drift hits all alike, divided by that spp; preparation included) times variance / MSE.
Estimators render at --spp with each of --seeds; the table gives medians. An estimator whose
ARGS hold --denoise gives two rows: its unbiased image (its time less the denoiser's, from the
denoised image's pivol:denoiseSeconds) and its denoised one, NAME+denoise (the whole time).
Prints a Markdown
section (`make bench-translucent` writes its three as a marked block of BENCHMARKS.md). Needs
oiiotool (for the reference's channel means).

usage: tools/bench_time_to_rmse.py SCENE --size WxH --reference-spp N --spp N --estimator NAME "ARGS" ...
       [--seeds 31 32 33] [--volpath-spp 16] [--references DIR] [--pivol BINARY] [-D POINTER=VALUE ...]
"""
import argparse
import hashlib
import os
import shlex
import statistics
import subprocess
import tempfile
import time

from pivol_images import channel_means, diff_metrics

PIVOL = "build/bin/pivol"  # --pivol replaces it
BASELINE = "volpath"  # the rows of the --volpath-spp renders that time one volpath sample


def run(args):
    start = time.monotonic()
    subprocess.run([PIVOL] + args, check=True, capture_output=True, text=True)
    return time.monotonic() - start


def render(scene, out, size, seed, extra):
    w, h = size.split("x")
    return run(["render", scene, "-o", out, "-q", "-D", 'film/png=""', "--width", w, "--height", h, "--seed",
                str(seed)] + extra)


def header_number(image, attribute):
    """A float attribute of an EXR's header (oiiotool --info -v)."""
    out = subprocess.run(["oiiotool", "--info", "-v", image], check=True, capture_output=True, text=True).stdout
    line = next(l for l in out.splitlines() if l.strip().startswith(attribute + ":"))
    return float(line.rsplit(":", 1)[1])


def reference(directory, scene, size, spp, defines):
    """The merged reference and its two halves in `directory`, named by the scene, size, spp and
    overrides, so a later run of the same configuration reuses them; and the halves' render times
    (none when reused)."""
    overrides = hashlib.sha1(" ".join(defines).encode()).hexdigest()[:8]
    key = f"{os.path.splitext(os.path.basename(scene))[0]}_{size}_{spp}spp_{overrides}"
    halves = [os.path.join(directory, f"{key}_half{i}.exr") for i in (0, 1)]
    merged = os.path.join(directory, f"{key}.exr")
    times = []
    for i, half in enumerate(halves):
        if not os.path.exists(half):
            samples = f"{i * spp // 2}:{(i + 1) * spp // 2}"
            times.append(render(scene, half, size, 21, ["--integrator", "volpath", "-D", f"film/spp={spp}",
                                                          "--samples", samples] + defines))
    if not os.path.exists(merged):
        run(["merge", "-o", merged] + halves)
    return merged, halves, times


def main():
    global PIVOL
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("--size", default="512x384")
    ap.add_argument("--reference-spp", type=int, required=True)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--seeds", type=int, nargs="+", default=[31, 32, 33])
    ap.add_argument("--volpath-spp", type=int, default=16)
    ap.add_argument("--estimator", nargs=2, action="append", metavar=("NAME", "ARGS"), required=True)
    ap.add_argument("--references", help="folder keeping the reference between runs (default: a temporary one)")
    ap.add_argument("--pivol", default=PIVOL)
    ap.add_argument("-D", dest="defines", action="append", default=[], help="scene override for every render")
    args = ap.parse_args()
    PIVOL = args.pivol
    defines = [a for d in args.defines for a in ("-D", d)]
    with tempfile.TemporaryDirectory() as tmp:
        keep = args.references or tmp
        os.makedirs(keep, exist_ok=True)
        ref, halves, ref_times = reference(keep, args.scene, args.size, args.reference_spp, defines)
        halves_mse = diff_metrics(PIVOL, halves[0], halves[1])["mse"]
        ref_noise = halves_mse / 4
        sample_variance = halves_mse / 2 * (args.reference_spp // 2)
        ref_mean = channel_means(ref)
        runs = [(name, ["--spp", str(args.spp)] + shlex.split(extra)) for name, extra in args.estimator]
        if any(name in (BASELINE, BASELINE + "+denoise") for name, _ in runs):
            ap.error(f"the estimator name {BASELINE!r} is the baseline's; name it otherwise (\"volpath 64 spp\")")
        runs.append((BASELINE, ["--integrator", "volpath", "--spp", str(args.volpath_spp)]))
        rows = {name: [] for name, _ in runs}
        out = os.path.join(tmp, "image.exr")
        denoised = os.path.join(tmp, "image.denoised.exr")
        for name, extra in runs:
            if "--denoise" in extra:
                rows[name + "+denoise"] = []
        for seed in args.seeds:
            for name, extra in runs:
                t = render(args.scene, out, args.size, seed, extra + defines)
                if "--denoise" in extra:
                    rows[name + "+denoise"].append((t, diff_metrics(PIVOL, denoised, ref)))
                    t -= header_number(denoised, "pivol:denoiseSeconds")
                rows[name].append((t, diff_metrics(PIVOL, out, ref)))
    print_table(args, rows, ref_noise, sample_variance, ref_mean, ref_times)


def print_table(args, rows, ref_noise, sample_variance, ref_mean, ref_times):
    med = lambda values: statistics.median(values)
    t_sample = med([t for t, _ in rows[BASELINE]]) / args.volpath_spp
    made = f", made in {sum(ref_times):.0f} s" if ref_times else ""
    overrides = "".join(f" `-D {d}`" for d in args.defines)
    print(f"`{args.scene}`{overrides} at {args.size}. Reference: `volpath` {args.reference_spp} spp (seed 21, two "
          f"halves{made}), its own RMSE {ref_noise ** 0.5:.4g} taken out of each MSE; one `volpath` sample's variance "
          f"{sample_variance:.4g}, {t_sample:.3g} s per spp (medians of {args.volpath_spp}-spp renders). Estimators "
          f"at {args.spp} spp, seeds {', '.join(map(str, args.seeds))}, medians:\n")
    print("| estimator | time | RMSE (reference noise out) | bias R, G, B | blocks within 10 % | speckle | "
          "`volpath` to the same RMSE |")
    print("|---|---|---|---|---|---|---|")
    for name, estimator_rows in rows.items():
        t = med([t for t, _ in estimator_rows])
        d = [m for _, m in estimator_rows]
        blocks, speckle = med([m["blocks_within_10_percent"] for m in d]), med([m["speckle_fraction"] for m in d])
        if name == BASELINE:
            print(f"| `volpath` {args.volpath_spp} spp | {t:.1f} s | | | {100 * blocks:.0f} % | {100 * speckle:.1f} % | |")
            continue
        mse = max(med([m["mse"] for m in d]) - ref_noise, 1e-300)
        bias = "/".join(f"{100 * med([m['mean_bias'][c] for m in d]) / ref_mean[c]:+.1f}" for c in range(3))
        t_volpath = t_sample * sample_variance / mse
        print(f"| {name} | {t:.1f} s | {mse ** 0.5:.4g} | {bias} % | {100 * blocks:.0f} % | {100 * speckle:.1f} % | "
              f"{t_volpath:.3g} s: {t_volpath / t:.1f}x |")


if __name__ == "__main__":
    main()
