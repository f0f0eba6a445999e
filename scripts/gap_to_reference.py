#!/usr/bin/env python3
"""Gaps of `reform bench` runs to the reference of another sweep of the same problems.

`reform bench` runs every method at one budget. The default optimiser (`hybrid`) runs at twice
the PSO's evaluations under the planner's default budget (optimizers/src/hybrid.rs), so it is
measured in a sweep of its own (`--budget 6000`) and compared here with the reference and the
other methods of a sweep at the default budget, problem by problem (the same base seed gives
the same problems).

Usage: gap_to_reference.py [--best-known] REFERENCE_DIR [OTHER_DIR ...]
With --best-known, each problem's reference is the best T known for it: the reference's or any
run's of any of the directories, whichever is lower (a method that beats the reference then
moves the mark for every other method).
Methods of an OTHER_DIR are named `method [OTHER_DIR's name]`. Each DIR holds one `runs.csv` per sub-directory `out-N` (N = vehicles), as written by
`reform bench --out DIR/out-N`. Prints, per method and per vehicle count, the problems the
reference solved, the 95th percentile and the largest gap to the reference, the problems missed
(the reference succeeded, the method did not) and the median wall time.
"""
import csv
import math
import sys
from collections import defaultdict
from pathlib import Path


def runs(directory):
    for sub in sorted(Path(directory).glob("out-*")):
        n = sub.name.split("-", 1)[1]
        with open(sub / "runs.csv", newline="") as f:
            for row in csv.DictReader(f):
                yield n, row


def quantile(values, p):
    """The nearest-rank quantile, as `reform bench` takes it."""
    v = sorted(values)
    return v[min(len(v) - 1, max(0, math.ceil(p * len(v)) - 1))] if v else float("nan")


def main(argv):
    best_known = "--best-known" in argv
    argv = [a for a in argv if a != "--best-known"]
    if len(argv) < 2:
        print(__doc__)
        return 2
    reference = {}
    rows = []
    for n, row in runs(argv[1]):
        if row["optimizer"] == "reference":
            if row["success"] == "true":
                reference[(n, row["problem"])] = float(row["t_s"])
        else:
            rows.append((n, row))
    for d in argv[2:]:
        # Methods of another sweep are told apart by its directory's name.
        for n, row in runs(d):
            row["optimizer"] = f'{row["optimizer"]} [{Path(d).name}]'
            rows.append((n, row))
    if best_known:
        for n, row in rows:
            key = (n, row["problem"])
            if key in reference and row["success"] == "true":
                reference[key] = min(reference[key], float(row["t_s"]))
    gaps = defaultdict(list)
    walls = defaultdict(list)
    for n, row in rows:
        t_ref = reference.get((n, row["problem"]))
        if t_ref is None:
            continue
        t = float(row["t_s"]) if row["success"] == "true" else None
        gap = (t - t_ref) / t_ref if t is not None else math.inf
        for key in (row["optimizer"], f'{row["optimizer"]} ({n} vehicles)'):
            gaps[key].append(gap)
            walls[key].append(float(row["wall_time_s"]))
    print("| method | problems | p95 gap to reference | max gap to reference | missed | median wall time |")
    print("|---|---|---|---|---|---|")
    for key in sorted(gaps):
        g = gaps[key]
        missed = sum(1 for x in g if x == math.inf)
        print(
            f"| {key} | {len(g)} | {100 * quantile(g, 0.95):.3f} % | {100 * max(g):.3f} % | "
            f"{missed} | {1e3 * quantile(walls[key], 0.5):.1f} ms |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
