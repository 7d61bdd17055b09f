#!/usr/bin/python3
"""tools/benchmark.py --goals runs and reports each of issue 14's ratios,
and --lost times a lost target's whole-frame searches.

A few frames, two rounds.  No figure is held against a speed (speed goals
belong to the benchmark, not to a test): the test checks that every
tracker ran in every round and that each ratio's median lies in its
range; and that --lost found frames searched whole, after the target
left, for both of its targets.  Skips (77) as the tool does when the
sequence is absent.
"""
import argparse
import re
import subprocess
import sys

ROUNDS = 2


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tools", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--seq", required=True)
    a = ap.parse_args()
    r = subprocess.run(["/usr/bin/python3", a.tools + "/benchmark.py",
                        "--build", a.build, "--seq", a.seq, "--frames", "12",
                        "--goals", str(ROUNDS)],
                       capture_output=True, text=True, timeout=200)
    sys.stdout.write(r.stdout)
    sys.stderr.write(r.stderr)
    if r.returncode == 77:
        return 77
    if r.returncode != 0:
        print(f"FAIL: benchmark.py exited {r.returncode}")
        return 1
    out = r.stdout
    labels = ["defaults none / auto", "paper's none / auto"]
    if "cvtracker not found" not in out:
        labels += ["defaults auto / MOSSE", "paper's auto / MOSSE"]
    bad = 0
    for k in range(1, ROUNDS + 1):
        if not re.search(rf"^round {k}: defaults auto [0-9.]+,", out, re.M):
            print(f"FAIL: no timings for round {k}")
            bad += 1
    for label in labels:
        m = re.search(re.escape(label) + r"\s*: median ([0-9.]+)x, "
                      r"([0-9.]+)-([0-9.]+)x over " + str(ROUNDS) +
                      " rounds", out)
        if not m:
            print(f"FAIL: no ratio line for {label!r}")
            bad += 1
            continue
        med, lo, hi = (float(v) for v in m.groups())
        if not (0.0 < lo <= med <= hi):
            print(f"FAIL: {label}: median {med} outside {lo}-{hi}")
            bad += 1
    bad += check_lost(a)
    print("PASS" if not bad else f"{bad} failures")
    return 1 if bad else 0


def check_lost(a):
    """Failures of a short --lost run: each lspf target's line must count
    whole-frame searches (the frames after one reported lost) and give
    their median."""
    r = subprocess.run(["/usr/bin/python3", a.tools + "/benchmark.py",
                        "--build", a.build, "--seq", a.seq, "--frames", "12",
                        "--lost", "1", "--lost-sizes", "640x360"],
                       capture_output=True, text=True, timeout=200)
    sys.stdout.write(r.stdout)
    sys.stderr.write(r.stderr)
    if r.returncode != 0:
        print(f"FAIL: benchmark.py --lost exited {r.returncode}")
        return 1
    bad = 0
    for target in ("box scaled", "box at its size"):
        m = re.search(r"lspf, " + target + r" \d+x\d+ ([0-9.]+) "
                      r"\((\d+) frames, mean [0-9.]+\)", r.stdout)
        if not m or int(m.group(2)) < 1:
            print(f"FAIL: --lost: no whole-frame search timed for {target}")
            bad += 1
    return bad


if __name__ == "__main__":
    sys.exit(main())
