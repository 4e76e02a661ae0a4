#!/usr/bin/python3
"""Compares every NetCDF variable of two output directories bit for bit (NaN equal to NaN of the same bits).

    perf/compare_outputs.py DIR_A DIR_B      exit 0 if every .nc file of A has an identical twin in B

Used to show that a change leaves the numbers alone: run the same case with the old and the new binary, then
compare. Attributes that carry the run's date or wall time (history, and the log) are not compared."""
import sys
from pathlib import Path

import numpy as np
from netCDF4 import Dataset


def same_bits(a, b):
    a, b = np.ma.getdata(a), np.ma.getdata(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind in "fc":
        return a.tobytes() == b.tobytes()
    return np.array_equal(a, b)


def compare(fa, fb):
    problems = []
    with Dataset(fa) as A, Dataset(fb) as B:
        for d in (A, B):
            d.set_auto_mask(False)
            d.set_auto_scale(False)
        if set(A.variables) != set(B.variables):
            problems.append(f"variables differ: {sorted(set(A.variables) ^ set(B.variables))}")
        for name in sorted(set(A.variables) & set(B.variables)):
            if not same_bits(A[name][...], B[name][...]):
                problems.append(f"variable {name} differs")
    return problems


def main():
    a, b = Path(sys.argv[1]), Path(sys.argv[2])
    files = sorted(p.relative_to(a) for p in a.rglob("*.nc"))
    if not files:
        sys.exit(f"{a}: no .nc files")
    bad = 0
    for rel in files:
        if not (b / rel).exists():
            print(f"{rel}: missing in {b}")
            bad += 1
            continue
        problems = compare(a / rel, b / rel)
        bad += bool(problems)
        print(f"{rel}: {'identical' if not problems else '; '.join(problems)}")
    print(f"{len(files) - bad} of {len(files)} files identical")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
