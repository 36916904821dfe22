#!/usr/bin/env python3
"""The layering of vfe's folders: each includes only the folders below it (no upward includes), and the
libraries behind `vfe estimate` and `vfe import` use neither MuJoCo, OpenMP nor toml++.

    check_layering.py        exits 1 and names every include that breaks the layering

A folder's tests may also include the folders their CMakeLists.txt links for them (TEST_EXTRA).
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent

# folder -> the folders (besides itself) its sources may include; the order of experiments/CMakeLists.txt.
ALLOWED = {
    "estimator": set(),
    "sim": {"estimator"},
    "experiments/io": {"estimator"},
    "experiments/import": {"estimator", "experiments/io"},
    "experiments/estimate": {"estimator", "experiments/io"},
    "experiments/results": {"estimator", "sim", "experiments/io"},
    "experiments/sweep": {"estimator", "sim", "experiments/io", "experiments/results"},
    "experiments/design": {"estimator", "sim", "experiments/io", "experiments/results", "experiments/sweep"},
    "experiments/cli": {"estimator", "sim", "experiments/io", "experiments/import", "experiments/estimate",
                        "experiments/results", "experiments/sweep", "experiments/design"},
}
TEST_EXTRA = {
    "experiments/estimate": {"experiments/import"},
}
SHARED = {"estimator/testing", "experiments/testing"}  # test support headers, any test may include them
# Third-party headers the light libraries must not see.
HEAVY = re.compile(r"#include\s*[<\"](mujoco/|omp\.h|toml\+\+/)")
LIGHT = {"estimator", "experiments/io", "experiments/import", "experiments/estimate"}
INCLUDE = re.compile(r'#include\s*"([^"]+)/[^/"]+"')


def main():
    problems = []
    for folder, allowed in ALLOWED.items():
        for path in sorted((ROOT / folder).glob("*.[ch]*")):
            if path.suffix not in (".h", ".cc"):
                continue
            is_test = path.stem.endswith(("_test", "_benchmark"))
            may = allowed | {folder} | SHARED | (TEST_EXTRA.get(folder, set()) if is_test else set())
            for number, line in enumerate(path.read_text().splitlines(), 1):
                m = INCLUDE.match(line.strip())
                if m and m.group(1) not in may:
                    problems.append(f"{path.relative_to(ROOT)}:{number}: includes {m.group(1)}/ "
                                    f"(allowed: {', '.join(sorted(allowed)) or 'nothing'})")
                if folder in LIGHT and not is_test and HEAVY.match(line.strip()):
                    problems.append(f"{path.relative_to(ROOT)}:{number}: {folder} must not use "
                                    f"MuJoCo, OpenMP or toml++")
    for p in problems:
        print(p, file=sys.stderr)
    print(f"layering: {len(problems)} problem(s)")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
