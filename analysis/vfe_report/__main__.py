"""Command line: python3 -m vfe_report RESULTS.h5 -o DIR (what `vfe report` runs)."""

import argparse
import pathlib
import sys

from vfe_report.figures import MAX_HISTOGRAM_POINTS
from vfe_report.report import build_report
from vfe_report.results import ResultsError


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="vfe report",
        description="Write DIR/index.html, DIR/summary.csv and DIR/summary.json from a `vfe sweep` results file.")
    parser.add_argument("results", help="HDF5 file written by `vfe sweep` (layout: docs/results.md)")
    parser.add_argument("-o", "--output", required=True, help="output directory (created if missing)")
    parser.add_argument("--max-histograms", type=int, default=MAX_HISTOGRAM_POINTS, metavar="N",
                        help=f"draw error histograms for the first N sweep points (default {MAX_HISTOGRAM_POINTS})")
    args = parser.parse_args(argv)
    if args.max_histograms < 0:
        parser.error("--max-histograms must be >= 0")
    output = pathlib.Path(args.output)
    if output.exists() and not output.is_dir():
        print(f"vfe report: error: -o {output}: exists and is not a directory (the report is a directory: "
              "index.html, summary.csv, summary.json and the figures); choose a directory", file=sys.stderr)
        return 2
    try:
        index = build_report(args.results, args.output, args.max_histograms)
    except ResultsError as error:
        print(f"vfe report: error: {error}", file=sys.stderr)
        return 2
    except OSError as error:  # the output cannot be written (permissions, a full disk): the OS says why
        where = error.filename or args.output
        print(f"vfe report: error: cannot write {where}: {error.strerror or error}", file=sys.stderr)
        return 2
    print(index)
    return 0


if __name__ == "__main__":
    sys.exit(main())
