"""vfe_report: turns a `vfe sweep` HDF5 results file into an HTML accuracy report.

The file layout is the contract in docs/results.md. Inside, every number stays in SI units (rad, m);
the report converts to degrees and millimetres only where it shows them, and says so in every label.
Entry points: `python3 -m vfe_report RESULTS.h5 -o DIR` and vfe_report.report.build_report(path, out_dir).
"""
