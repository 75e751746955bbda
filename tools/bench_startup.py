#!/usr/bin/env python3
"""Process start-up: the shared libraries a pivol binary links (ldd) and the wall time of
`pivol --version` and of a tiny render, for two binaries run alternately (median of N each),
so that the load of a shared machine falls on both alike. Prints a Markdown table.

usage: tools/bench_startup.py OLD_PIVOL NEW_PIVOL [--repeats 5]
"""
import argparse
import os
import statistics
import subprocess
import tempfile
import time

COMMANDS = {
    "pivol --version": ["--version"],
    "render 64x48, 1 spp": ["render", "scenes/milk_sphere.json", "--width", "64", "--height", "48", "--spp", "1",
                            "-q", "-o", "OUT/x.exr"],
}


def libraries(binary):
    return len(subprocess.run(["ldd", binary], check=True, capture_output=True, text=True).stdout.splitlines())


def seconds(binary, args, tmp):
    start = time.perf_counter()
    subprocess.run([binary] + [a.replace("OUT", tmp) for a in args], check=True, capture_output=True)
    return time.perf_counter() - start


def main():
    p = argparse.ArgumentParser()
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--repeats", type=int, default=5)
    a = p.parse_args()
    print(f"| | old ({a.old}) | new ({a.new}) |\n|---|---|---|")
    print(f"| shared libraries (`ldd \\| wc -l`) | {libraries(a.old)} | {libraries(a.new)} |")
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in COMMANDS.items():
            times = {a.old: [], a.new: []}
            for _ in range(a.repeats):
                for binary in (a.old, a.new):
                    times[binary].append(seconds(binary, args, tmp))
            old, new = statistics.median(times[a.old]), statistics.median(times[a.new])
            print(f"| {name}, median of {a.repeats} | {old:.3f} s | {new:.3f} s |")


if __name__ == "__main__":
    main()
