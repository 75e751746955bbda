"""Image measurements the benchmark scripts share: `pivol diff`'s metrics and an image's channel
means. Imported by the scripts beside it (Python puts a script's own folder on the path)."""
import json
import subprocess


def diff_metrics(pivol, image, reference):
    """`pivol diff --json IMAGE REFERENCE` as a dict (mse, rel_mse, mean_bias, blocks, speckle...)."""
    out = subprocess.run([pivol, "diff", "--json", image, reference], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def channel_means(image):
    """Per-channel means of R, G, B (oiiotool --printstats)."""
    out = subprocess.run(["oiiotool", image, "--ch", "R,G,B", "--printstats"], check=True, capture_output=True,
                         text=True)
    line = next(l for l in out.stdout.splitlines() if "Stats Avg:" in l)
    return [float(v) for v in line.split(":")[1].split()[:3]]
