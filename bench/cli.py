#!/usr/bin/env python3
"""The command as a whole process: `ecoroute simulate --json` of the UDDS
driven 1000 times in a row as one drive-cycle CSV (1,369,001 rows at 1 Hz),
written to target/bench/udds1000.csv. The time is the process' CPU time
(user + system, from wait4's rusage: reading the file, the model, the JSON),
so that waiting for the CPU on a shared machine does not count. Median and
minimum of N runs per vehicle, alternating. Standard library only.
    python3 bench/cli.py --bin target/release/ecoroute --out target/bench/cli.json [--repeats N]"""

import argparse
import json
import os
import statistics
import subprocess


def cycle_1000(src, dst):
    rows = [line.strip().split(",") for line in open(src) if line[:1].isdigit()]
    with open(dst, "w") as f:
        f.write("time_s,speed_mps\n")
        t = 0
        for k in range(1000):
            for i, (_, v) in enumerate(rows):
                if k > 0 and i == 0:
                    continue  # the cycle ends where the next one starts: at rest
                f.write(f"{t},{v}\n")
                t += 1
    return t


def cpu_seconds(cmd):
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, ru = os.wait4(p.pid, 0)
    if status != 0:
        raise SystemExit(f"{' '.join(cmd)} failed: {p.stderr.read().decode()}")
    return ru.ru_utime + ru.ru_stime


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default="target/release/ecoroute")
    ap.add_argument("--out", required=True)
    ap.add_argument("--repeats", type=int, default=9)
    a = ap.parse_args()
    csv = os.path.join(os.path.dirname(a.out) or ".", "udds1000.csv")
    rows = cycle_1000("routes/cycles/udds.csv", csv)
    vehicles = ["camaro-bev", "camaro-conv", "camaro-phev"]
    times = {v: [] for v in vehicles}
    for _ in range(a.repeats):
        for v in vehicles:
            times[v].append(cpu_seconds([a.bin, "simulate", "--vehicle", v, "--route", csv, "--json"]))
    out = {"rows": rows, "repeats": a.repeats, "results": [
        {"vehicle": v, "median_ms": statistics.median(t) * 1e3, "min_ms": min(t) * 1e3, "median_ns_per_row": statistics.median(t) * 1e9 / rows}
        for v, t in times.items()]}
    json.dump(out, open(a.out, "w"), indent=1)
    for r in out["results"]:
        print(f"{r['vehicle']}: median {r['median_ms']:.0f} ms, min {r['min_ms']:.0f} ms, {r['median_ns_per_row']:.0f} ns per row")


if __name__ == "__main__":
    main()
