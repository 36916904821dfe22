"""Builds DIR/index.html (figures as PNG files beside it), DIR/summary.csv and DIR/summary.json from a results file.

Every number cell of the HTML tables carries `data-stat`, `data-point`, `data-param` and `data-value` (the shown
quantity in display units at full precision), so tests and scripts can read the table back.
"""

import html
import json
import math
import pathlib
from datetime import datetime, timezone

import numpy as np

from vfe_report import conclusion, display, figures, narrative, summary
from vfe_report.display import PARAMETER_DISPLAY, SCALE, fmt
from vfe_report.results import load

FLAG = "\u26a0"  # the symbol beside a cell that fails a consistency check

CSS = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1250px; color: #222; }
h1 { font-size: 1.5em; } h2 { border-bottom: 1px solid #ccc; margin-top: 1.6em; } h3 { font-size: 1.05em; }
table { border-collapse: collapse; margin: 0.4em 0 1em; font-size: 0.86em; }
th, td { border: 1px solid #ccc; padding: 2px 6px; }
th { background: #eef2f7; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.fail-bias { background: #fde2b8; } td.fail-ratio { background: #f8c4c4; } td.fail-nees { background: #e3c9f2; }
td.undetermined { color: #888; font-style: italic; }
.flag { font-weight: bold; margin-left: 2px; }
.meaning { background: #f4f8ec; border-left: 4px solid #7aa33c; padding: 0.4em 0.8em; }
.warning { background: #fff3cd; border-left: 4px solid #d9a400; padding: 0.4em 0.8em; }
figure { margin: 0.6em 0 1.2em; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #444; }
dl.header { display: grid; grid-template-columns: max-content auto; gap: 2px 14px; }
dl.header dt { font-weight: bold; } dl.header dd { margin: 0; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; }
div.scroll { overflow-x: auto; }
section.conclusion { background: #f7f9fc; border: 1px solid #c9d6e8; padding: 0.2em 0.9em 0.4em; }
section.conclusion h2 { margin-top: 0.3em; border: none; }
table.conclusion td { vertical-align: top; } table.conclusion td.words { max-width: 30em; }
p.verdict { margin: 0.3em 0; }
table.overview th { font-size: 0.92em; }
"""

PARAMETER_COLUMNS = (  # (stat, column head without unit, has unit)
    ("n_used", "trials used", False),
    ("bias", "bias", True),
    ("bias_ci95", "bias 95% CI over the drives", True),
    ("std_empirical", "empirical sigma", True),
    ("rmse", "RMSE", True),
    ("sigma_reported_mean", "mean reported sigma", True),
    ("spread_ratio", "ratio empirical / reported", False),
    ("unobservable_fraction", "fraction unobservable", False),
)


def _esc(text):
    return html.escape(str(text), quote=True)


def _cell(value, stat, point, param=None, classes=(), flag_title=None, text=None, axis=None):
    """A number cell; data-value holds the shown quantity at full precision (display units)."""
    cls = " ".join(("num",) + tuple(classes))
    attrs = f' data-stat="{stat}" data-point="{point}"'
    if param is not None:
        attrs += f' data-param="{PARAMETER_DISPLAY[param][0]}"'
    if axis is not None:
        attrs += f' data-axis="{axis}"'
    if isinstance(value, (int, np.integer)):
        attrs += f' data-value="{int(value)}"'
        shown = str(int(value))
    else:
        value = float(value)
        attrs += f' data-value="{repr(value) if math.isfinite(value) else ("nan" if math.isnan(value) else value)}"'
        shown = fmt(value)
    flag = f'<span class="flag" title="{_esc(flag_title)}">{FLAG}</span>' if flag_title else ""
    return f'<td class="{cls}"{attrs}>{_esc(text if text is not None else shown)}{flag}</td>'


def _parameter_table(results, p, ks, unit):
    pts = results.points
    heads = "".join(f"<th>{_esc(head)} [{unit if has_unit else '1'}]</th>" for _, head, has_unit in PARAMETER_COLUMNS)
    rows = []
    for k in ks:
        s = SCALE[k]
        n_used = int(pts["n_used"][p, k])
        cells = [f"<th>{_esc(PARAMETER_DISPLAY[k][1])} [{unit}]</th>", _cell(n_used, "n_used", p, k)]
        undetermined = ("undetermined",) if n_used == 0 else ()
        low, high = pts["bias_ci95_low"][p, k], pts["bias_ci95_high"][p, k]
        bias_fail = display.bias_fails(low, high)
        cells.append(_cell(pts["bias"][p, k] * s, "bias", p, k, undetermined + (("fail-bias",) if bias_fail else ()),
                           "bias: the 95% CI excludes 0" if bias_fail else None))
        ci_text = f"[{fmt(low * s)}, {fmt(high * s)}]"
        cells.append(f'<td class="num {" ".join(undetermined + (("fail-bias",) if bias_fail else ()))}" '
                     f'data-stat="bias_ci95" data-point="{p}" data-param="{PARAMETER_DISPLAY[k][0]}" '
                     f'data-low="{repr(float(low * s))}" data-high="{repr(float(high * s))}">{_esc(ci_text)}</td>')
        for stat in ("std_empirical", "rmse", "sigma_reported_mean"):
            cells.append(_cell(pts[stat][p, k] * s, stat, p, k, undetermined))
        ratio = pts["spread_ratio"][p, k]
        ratio_fail = display.ratio_fails(ratio)
        cells.append(_cell(ratio, "spread_ratio", p, k, undetermined + (("fail-ratio",) if ratio_fail else ()),
                           f"ratio outside {display.SPREAD_RATIO_LOW}-{display.SPREAD_RATIO_HIGH}"
                           if ratio_fail else None))
        cells.append(_cell(pts["unobservable_fraction"][p, k], "unobservable_fraction", p, k))
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (f'<table class="accuracy" data-point="{p}"><tr><th>parameter [unit]</th>{heads}</tr>'
            + "".join(rows) + "</table>")


def _lever_arm_V_table(results, p):
    """The lever-arm error along the true V axes (a bias fixed in the vehicle shows here whatever the mounting)."""
    pts = results.points
    if "lever_arm_bias_V" not in pts:
        return ""
    n = int(pts["lever_arm_n_used_V"][p])
    with_ci = "lever_arm_bias_ci95_low_V" in pts  # files written before 2026-12-23 lack it
    rows = []
    for i, axis in enumerate(("x_V", "y_V", "z_V")):
        ci = ""
        if with_ci:
            low, high = (pts[f"lever_arm_bias_ci95_{end}_V"][p, i] * display.M_TO_MM for end in ("low", "high"))
            ci = (f'<td class="num" data-stat="lever_arm_bias_ci95_V" data-point="{p}" data-axis="{i}" '
                  f'data-low="{repr(float(low))}" data-high="{repr(float(high))}">'
                  f"{_esc(f'[{fmt(low)}, {fmt(high)}]')}</td>")
        rows.append(f"<tr><th>lever arm {axis} [mm]</th>" + _cell(n, "lever_arm_n_used_V", p)
                    + _cell(pts["lever_arm_bias_V"][p, i] * display.M_TO_MM, "lever_arm_bias_V", p, axis=i) + ci
                    + _cell(pts["lever_arm_std_V"][p, i] * display.M_TO_MM, "lever_arm_std_V", p, axis=i) + "</tr>")
    ci_head = "<th>bias 95% CI over the drives [mm]</th>" if with_ci else ""
    return (f'<table class="accuracy-V" data-point="{p}"><tr><th>lever-arm error along V [unit]</th>'
            f"<th>trials used (all three determined) [1]</th><th>bias [mm]</th>{ci_head}<th>empirical sigma [mm]</th>"
            "</tr>" + "".join(rows) + "</table>")


def _point_cells(results, p):
    pts = results.points
    nees, low, high = pts["nees_mean"][p], pts["nees_ci95_low"][p], pts["nees_ci95_high"][p]
    nees_fail = display.nees_fails(nees, low, high)
    return [
        _cell(int(pts["n_trials"][p]), "n_trials", p),
        _cell(int(pts["n_converged"][p]), "n_converged", p),
        _cell(pts["convergence_rate"][p], "convergence_rate", p),
        _cell(nees, "nees_mean", p, None, ("fail-nees",) if nees_fail else (),
              "mean NEES outside its chi-square 95% bounds" if nees_fail else None),
        _cell(low, "nees_ci95_low", p),
        _cell(high, "nees_ci95_high", p),
        _cell(pts["nees_dof"][p], "nees_dof", p),
    ]


POINT_HEADS = ("trials [1]", "converged [1]", "convergence rate [1]", "mean NEES [1]", "NEES 95% low [1]",
               "NEES 95% high [1]", "mean NEES dof [1]")


def _value_text(results, key, p):
    return fmt(results.values[key][p]) if results.is_numeric(key) else results.values[key][p]


OVERVIEW_POINT_COLUMNS = 4  # trials, converged, convergence rate, mean NEES (the NEES bounds are in each point's table)


def _overview_table(results):
    """One row per point: its swept values (its label when nothing is swept), counts, mean NEES and the RMSE of each
    parameter; narrow enough for a 1400 px window at 12 points and two swept keys."""
    value_heads = "".join(f"<th>{_esc(figures.key_label(results, key))}</th>" for key in results.swept_keys) \
        or "<th>label</th>"
    rmse_heads = "".join(f"<th>{_esc(d[1])} RMSE [{d[2]}]</th>" for d in PARAMETER_DISPLAY)
    rows = []
    for p in range(results.n_points):
        values = "".join(f"<td>{_esc(_value_text(results, key, p))}</td>" for key in results.swept_keys) \
            or f"<td>{_esc(results.labels[p])}</td>"
        rmse = "".join(_cell(results.points["rmse"][p, k] * SCALE[k], "rmse", p, k,
                             ("undetermined",) if results.points["n_used"][p, k] == 0 else ())
                       for k in range(6))
        rows.append(f'<tr><td><a href="#point{p}">{p}</a></td>{values}'
                    + "".join(_point_cells(results, p)[:OVERVIEW_POINT_COLUMNS]) + rmse + "</tr>")
    return ('<table class="overview"><tr><th>point [index]</th>' + value_heads
            + "".join(f"<th>{h}</th>" for h in POINT_HEADS[:OVERVIEW_POINT_COLUMNS]) + rmse_heads + "</tr>"
            + "".join(rows) + "</table>")


def _meaning(sentences):
    return '<div class="meaning"><b>What this means.</b> ' + " ".join(_esc(s) for s in sentences) + "</div>"


def _figure_html(fig):
    if fig is None:
        return ""
    return (f'<figure><img src="{_esc(fig.file)}" alt="{_esc(fig.alt)}"><figcaption>{_esc(fig.caption)}'
            "</figcaption></figure>")


def _header(results):
    a = results.attrs
    trials = results.trials
    n_rows = results.n_rows
    swept = ", ".join(
        f"{key} = " + ", ".join(fmt(v) if results.is_numeric(key) else str(v) for v in dict.fromkeys(
            results.values[key].tolist() if results.is_numeric(key) else results.values[key]))
        for key in results.swept_keys) or "nothing (a single point)"
    run_time = a.get("run_time_s")
    names = results.status_names
    statuses = np.bincount(np.asarray(trials["status"], dtype=np.int64), minlength=len(names)) \
        if n_rows else np.zeros(len(names), dtype=np.int64)
    status_text = ", ".join(f"{names[i] if i < len(names) else i}: {c}"
                            for i, c in enumerate(statuses) if c)
    items = [
        ("experiment", a.get("experiment_name", "?")),
        ("swept", swept),
        ("sweep points", results.n_points),
        ("trials", f"{n_rows} written of {a.get('trials_per_point', '?')} per point x {results.n_points} points"
                   f" = {int(a.get('trials_per_point', 0)) * results.n_points} requested"),
        ("solver status", status_text or "-"),
        ("vfe version", f"{a.get('vfe_version', '?')} (revision {a.get('git_revision', '?')})"),
        ("master seed", a.get("master_seed", "?")),
        ("created (UTC)", a.get("created_utc", "?")),
        ("run time", f"{fmt(run_time)} s" if run_time is not None else "not recorded in the file"),
        ("overrides (--set)", a.get("overrides") or "none"),
        ("shard", a.get("shard", "1/1")),
        ("results file", results.path),
        ("report written (UTC)", datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")),
    ]
    out = '<dl class="header">' + "".join(f"<dt>{_esc(k)}</dt><dd>{_esc(v)}</dd>" for k, v in items) + "</dl>"
    if "experiment_toml" in a:
        out += ("<details><summary>Experiment file (TOML)</summary><pre>" + _esc(a["experiment_toml"])
                + "</pre></details>")
    if results.resolved_config:
        out += ("<details><summary>Resolved configuration of every point (JSON)</summary><pre>"
                + _esc(json.dumps(results.resolved_config, indent=1)) + "</pre></details>")
    return out


def _warnings(results):
    """The file's problems, shown above the conclusion (they qualify it)."""
    trials = results.trials
    n_rows = results.n_rows
    pairs = set(zip(trials["point_index"].tolist(), trials["trial_index"].tolist()))
    out = ""
    if not results.complete:
        out += ('<p class="warning">Partial results (attribute complete = 0): the run was interrupted or is still '
                "going. Statistics cover the trials written so far"
                + (", recomputed from /trials because /points lag behind them." if results.points_source ==
                   "recomputed" else ".") + "</p>")
    for warning in results.warnings:
        out += f'<p class="warning">{_esc(warning)}</p>'
    if len(pairs) != n_rows:
        out += (f'<p class="warning">{n_rows - len(pairs)} trial rows repeat a (point, trial) pair already in the '
                "file (a resumed run that re-ran trials); all rows are counted.</p>")
    return out


CONCLUSION_HEADS = ("parameter", "RMSE", "bias [95% CI]", "spread (1 sigma)", "reported sigma (RMS)",
                    "is the reported sigma honest?", "not determined by the data")


def _range_text(values, unit):
    values = [v for v in values if math.isfinite(v)]
    if not values:
        return "-"
    low, high = min(values), max(values)
    return f"{fmt(low, 3)} {unit}" if low == high else f"{fmt(low, 3)} to {fmt(high, 3)} {unit}"


def _conclusion_cells(rows):
    """The cells of one parameter over the points (one point: its values; a sweep: the range and the worst point)."""
    unit = rows[0].unit
    if len(rows) == 1:
        r = rows[0]
        bias = (f"{fmt(r.bias, 3)} [{fmt(r.ci_low, 3)}, {fmt(r.ci_high, 3)}] {unit}" if r.n_used else "-")
        undetermined = f"{100 * r.undetermined_fraction:.0f}% of trials" if r.undetermined_fraction > 0 else "-"
        return (_range_text([r.rmse], unit), bias, _range_text([r.spread], unit), _range_text([r.reported], unit),
                r.honesty(), undetermined)
    worst_bias = max(range(len(rows)), key=lambda p: abs(rows[p].bias) if math.isfinite(rows[p].bias) else -1)
    wb = rows[worst_bias]
    bias = (f"largest at point {worst_bias}: {fmt(wb.bias, 3)} [{fmt(wb.ci_low, 3)}, {fmt(wb.ci_high, 3)}] {unit}"
            if math.isfinite(wb.bias) else "-")
    dishonest = [p for p, r in enumerate(rows) if r.n_used and not r.is_honest()]
    if not dishonest:
        honesty = f"honest at all {len(rows)} points" if any(r.n_used for r in rows) else "nothing to judge"
    else:
        worst = max(dishonest, key=lambda p: abs(math.log(rows[p].ratio)) if rows[p].ratio > 0 else 0)
        honesty = f"not at {len(dishonest)} of {len(rows)} points; worst, point {worst}: {rows[worst].honesty()}"
    partly = [p for p, r in enumerate(rows) if r.undetermined_fraction > 0]
    undetermined = ("at points " + ", ".join(str(p) for p in partly[:8]) + (" ..." if len(partly) > 8 else "")
                    if partly else "-")
    return (_range_text([r.rmse for r in rows], unit), bias, _range_text([r.spread for r in rows], unit),
            _range_text([r.reported for r in rows], unit), honesty, undetermined)


def _conclusion(results):
    """The first screen: accuracy, honesty of the reported sigma, what the drive could not determine."""
    per_param = conclusion.sweep_rows(results)
    rows = []
    for k, over_points in enumerate(per_param):
        cells = _conclusion_cells(over_points)
        name = f"{over_points[0].name} [{over_points[0].unit}]"
        rows.append(f'<tr data-param="{PARAMETER_DISPLAY[k][0]}"><th>{_esc(name)}</th>'
                    + "".join(f'<td class="{"words" if i == 4 else "num"}">{_esc(c)}</td>' for i, c in enumerate(cells))
                    + "</tr>")
    n_rows = results.n_rows
    scope = (f"{n_rows} trials at one point" if results.n_points == 1 else
             f"{n_rows} trials over {results.n_points} sweep points of {', '.join(results.swept_keys)} "
             "(ranges over the points)")
    nees = [conclusion.nees_verdict(results, p) for p in range(results.n_points)]
    if results.n_points == 1:
        nees_text = nees[0]
    else:
        bad = [p for p, text in enumerate(nees) if "inside" not in text]
        nees_text = ("mean NEES inside its 95% bounds at every point" if not bad else
                     f"mean NEES outside its 95% bounds at {len(bad)} of {results.n_points} points (point {bad[0]}: "
                     f"{nees[bad[0]]})")
    missing = conclusion.undetermined_sentences([max(over, key=lambda r: r.undetermined_fraction)
                                                 for over in per_param])
    lever_axes = ("along the vehicle axes V (R_VB_true applied to the lever-arm error)"
                  if conclusion.has_vehicle_axes(results.trials) else
                  "along the IMU axes B (this file has no /trials/lever_arm_error_V)")
    return ('<section id="conclusion" class="conclusion"><h2>Conclusion</h2>'
            f'<p class="verdict">{_esc(scope)}. Angles: rotation errors about the vehicle axes, deg; lever arm '
            f"{_esc(lever_axes)}, mm. Honest: RMSE / reported sigma within {conclusion.HONEST_LOW}-"
            f"{conclusion.HONEST_HIGH}. Consistency: {_esc(nees_text)}.</p>"
            '<table class="conclusion"><tr>' + "".join(f"<th>{_esc(h)}</th>" for h in CONCLUSION_HEADS) + "</tr>"
            + "".join(rows) + "</table>"
            + ('<p class="verdict"><b>The drive could not determine:</b> ' + _esc("; ".join(missing)) + ".</p>"
               if missing else '<p class="verdict">The drive determined every parameter in every trial.</p>')
            + "</section>")


LEGEND = (
    "<p><b>Legend.</b> Angles are rotation errors about the vehicle axes (roll x, pitch y, yaw z of V) in deg; the "
    "lever arm p_BoVo_B in mm. A cell marked " + FLAG + " fails a consistency check: "
    '<span style="background:#fde2b8">bias</span> its 95% CI excludes 0; '
    '<span style="background:#f8c4c4">ratio</span> the empirical / mean reported sigma lies outside '
    f"{display.SPREAD_RATIO_LOW}-{display.SPREAD_RATIO_HIGH}; "
    '<span style="background:#e3c9f2">NEES</span> the mean NEES lies outside its chi-square 95% bounds. '
    '<span class="undetermined">Grey italics</span>: no trial determined the parameter. "-": not available.</p>')


def render(results, out_dir, max_histogram_points=figures.MAX_HISTOGRAM_POINTS):
    out_dir = pathlib.Path(out_dir)
    body = [f"<h1>vfe accuracy report: {_esc(results.attrs.get('experiment_name', '?'))}</h1>", _warnings(results),
            _conclusion(results)]

    if results.swept_keys and results.n_points > 1:
        body.append("<h2>Accuracy against the swept parameters</h2>")
        for key in results.swept_keys:
            body.append(_figure_html(figures.accuracy_vs_key(results, key, out_dir)))

    body.append("<h2>Summary over the sweep points</h2>")
    body.append('<div class="scroll">' + _overview_table(results) + "</div>")
    body.append(LEGEND)

    body.append('<h2 id="provenance">Provenance</h2>')
    body.append(_header(results))

    body.append("<h2>Accuracy per sweep point</h2>")
    for p in range(results.n_points):
        body.append(f'<h3 id="point{p}">Point {p}: {_esc(results.labels[p])}</h3>')
        body.append('<table class="point" data-point="' + str(p) + '"><tr>'
                    + "".join(f"<th>{h}</th>" for h in POINT_HEADS) + "</tr><tr>"
                    + "".join(_point_cells(results, p)) + "</tr></table>")
        body.append(_parameter_table(results, p, (0, 1, 2), "deg"))
        body.append(_parameter_table(results, p, (3, 4, 5), "mm"))
        body.append(_lever_arm_V_table(results, p))
        body.append(_meaning(narrative.point_paragraph(results, p)))
        if p < max_histogram_points:
            body.append(_figure_html(figures.histograms(results, p, out_dir)))
    if results.n_points > max_histogram_points:
        body.append(f"<p>Error histograms are drawn for the first {max_histogram_points} points only.</p>")

    if results.swept_keys and results.n_points > 1:
        body.append("<h2>Bias and sigma against the swept parameters</h2>")
        for key in results.swept_keys:
            body.append(f"<h3>{_esc(key)}</h3>")
            body.append(_figure_html(figures.bias_vs_key(results, key, out_dir)))
            body.append(_figure_html(figures.sigma_vs_key(results, key, out_dir)))
            body.append(_meaning(narrative.sweep_paragraph(results, key)))

    body.append("<h2>Consistency: NEES</h2>")
    body.append(_figure_html(figures.nees(results, out_dir)))
    body.append(_meaning(narrative.nees_paragraph(results)))

    body.append("<h2>Information matrix</h2>")
    body.append(_figure_html(figures.information(results, out_dir)))
    body.append(_meaning(narrative.information_paragraph(results)))

    body.append("<h2>Convergence basin</h2>")
    body.append(_figure_html(figures.convergence_basin(results, out_dir)))
    body.append(_meaning(narrative.basin_paragraph(results)))

    body.append("<h2>Representative drive</h2>")
    body.append(_figure_html(figures.drive(results, out_dir)))
    body.append(_meaning(narrative.drive_paragraph(results)))

    body.append('<p>Data: <a href="summary.csv">summary.csv</a>, <a href="summary.json">summary.json</a> (SI units, '
                "the statistics of the tables above).</p>")
    title = _esc(f"vfe report: {results.attrs.get('experiment_name', '?')}")
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{title}</title>'
            f"<style>{CSS}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")


def build_report(results_path, out_dir, max_histogram_points=figures.MAX_HISTOGRAM_POINTS):
    """Writes index.html, summary.csv, summary.json (and the figures) into out_dir; returns index.html's path.
    Error histograms are drawn for the first max_histogram_points sweep points."""
    results = load(results_path)
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    for pattern in figures.FILE_PATTERNS:  # figures of an earlier report into the same directory
        for old in out_dir.glob(pattern):
            old.unlink()
    page = render(results, out_dir, max_histogram_points)
    (out_dir / "index.html").write_text(page, encoding="utf-8")
    summary.write_json(results, out_dir / "summary.json")
    summary.write_csv(results, out_dir / "summary.csv")
    return str(out_dir / "index.html")
