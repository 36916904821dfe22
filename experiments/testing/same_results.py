#!/usr/bin/env python3
"""Exits 0 when two vfe results files hold bit-identical /trials and /points datasets.

usage: same_results.py A.h5 B.h5 [--sort-rows]

Every dataset under /trials and /points (names, dtypes, shapes and the raw bytes of the values; NaN
payloads included) must match; root attributes such as created_utc and run_time_s are not compared.
--sort-rows orders the /trials rows of each file by (point_index, trial_index) first: a virtual index
(vfe merge --virtual) holds them in shard order. Prints each difference on stderr.
"""
import sys

import h5py
import numpy as np


def datasets(f, group):
    out = {}

    def add(name, obj):  # visititems stops at the first callback that returns a value
        if isinstance(obj, h5py.Dataset):
            out[f"{group}/{name}"] = obj[()]

    f[group].visititems(add)
    return out


def main(argv):
    paths = [a for a in argv if not a.startswith("--")]
    sort_rows = "--sort-rows" in argv
    if len(paths) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    contents = []
    for path in paths:
        with h5py.File(path, "r") as f:
            d = {**datasets(f, "trials"), **datasets(f, "points")}
            if sort_rows:
                order = np.lexsort((d["trials/trial_index"], d["trials/point_index"]))
                for name in d:
                    if name.startswith("trials/"):
                        d[name] = d[name][order]
            contents.append(d)
    a, b = contents
    differences = []
    for name in sorted(set(a) | set(b)):
        if name not in a or name not in b:
            differences.append(f"{name}: only in {paths[0] if name in a else paths[1]}")
            continue
        x, y = np.asarray(a[name]), np.asarray(b[name])
        if x.dtype != y.dtype or x.shape != y.shape:
            differences.append(f"{name}: {x.dtype}{x.shape} vs {y.dtype}{y.shape}")
        elif x.dtype.kind == "O":
            if list(x.ravel()) != list(y.ravel()):
                differences.append(f"{name}: strings differ")
        elif x.tobytes() != y.tobytes():
            differences.append(f"{name}: values differ")
    for d in differences:
        print(f"same_results: {paths[0]} vs {paths[1]}: {d}", file=sys.stderr)
    if not a.get("trials/point_index", np.empty(0)).size:
        print("same_results: no trials", file=sys.stderr)
        return 1
    print(f"same_results: {len(a)} datasets identical" if not differences else
          f"same_results: {len(differences)} datasets differ")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
