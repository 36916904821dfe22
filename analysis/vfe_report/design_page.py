"""The page of `vfe design`: python3 -m vfe_report.design_page DIR/design.json -o DIR writes DIR/index.html with the
drive path on the area, the sigma-versus-drive-time curves, the test driver's printable instruction card, the
predicted accuracy against the targets, each segment's share of each parameter's information and, after
--verify-trials, predicted against achieved (docs/design.md). Angles in deg, lever arm in mm, both in V's axes."""

import argparse
import html
import json
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

LABELS = ["roll (deg)", "pitch (deg)", "yaw (deg)", "lever arm x_V (mm)", "lever arm y_V (mm)", "lever arm z_V (mm)"]
SCALE = [180.0 / math.pi] * 3 + [1000.0] * 3


def _cell(k, x):
    if x is None or not math.isfinite(x):
        return "-"
    return f"{x * SCALE[k]:.4f}" if k < 3 else f"{x * SCALE[k]:.1f}"


def _path_figure(d, out):
    p, area = d["path"], d["area"]
    fig, ax = plt.subplots(figsize=(7, 5))
    xs, ys = p["x_m"], p["y_m"]
    x0 = (min(xs) + max(xs) - area["length_m"]) / 2
    y0 = (min(ys) + max(ys) - area["width_m"]) / 2
    ax.add_patch(Rectangle((x0, y0), area["length_m"], area["width_m"], fill=False, ls="--", color="grey",
                           label=f"{area['kind']} {area['length_m']:.0f} m x {area['width_m']:.0f} m"))
    segments = sorted(set(p["segment"]))
    for s in segments:
        idx = [i for i, seg in enumerate(p["segment"]) if seg == s]
        ax.plot([xs[i] for i in idx], [ys[i] for i in idx], ".", ms=2, label=f"segment {s + 1}")
    ax.plot(xs[0], ys[0], "k^", label="start")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(out / "design_path.png", dpi=90)
    plt.close(fig)


def _curve_figure(d, out):
    c = d["sigma_vs_time"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for k in range(1, 6):
        ax = axes[0] if k < 3 else axes[1]
        t = [ti for ti, s in zip(c["drive_time_s"], c["sigma"]) if s[k] is not None]
        y = [s[k] * SCALE[k] for s in c["sigma"] if s[k] is not None]
        line, = ax.semilogy(t, y, label=LABELS[k])
        target = d["target"][k]
        if target is not None:
            ax.axhline(target * SCALE[k], ls=":", color=line.get_color())
    for ax, unit in zip(axes, ("deg", "mm")):
        ax.set_xlabel("drive time (s)")
        ax.set_ylabel(f"reported sigma ({unit})")
        ax.legend(fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle("sigma the estimator reports versus drive time (dotted: targets, RMSE)")
    fig.tight_layout()
    fig.savefig(out / "design_sigma_vs_time.png", dpi=90)
    plt.close(fig)


def _table(rows, head):
    h = "".join(f"<th>{html.escape(x)}</th>" for x in head)
    b = "".join("<tr>" + "".join(f"<td>{html.escape(str(x))}</td>" for x in r) + "</tr>" for r in rows)
    return f"<table><tr>{h}</tr>{b}</table>"


def build(design_json, out_dir):
    d = json.loads(pathlib.Path(design_json).read_text())
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _path_figure(d, out)
    _curve_figure(d, out)
    pred, ver = d["predicted"], d.get("verification")
    head = ["parameter", "target RMSE", "predicted sigma", "predicted bias", "predicted RMSE"]
    if ver:
        head += ["achieved RMSE", "achieved spread", "achieved bias (+- SE)"]
    rows = []
    for k in range(1, 6):
        r = [LABELS[k], _cell(k, d["target"][k]), _cell(k, pred["sigma"][k]), _cell(k, pred["bias"][k]),
             _cell(k, pred["rmse"][k])]
        if ver:
            r += [_cell(k, ver["rmse"][k]), _cell(k, ver["spread"][k]),
                  f"{_cell(k, ver['bias'][k])} +- {_cell(k, ver['bias_se'][k])}"]
        rows.append(r)
    shares = [[f"{i + 1}. {s['manoeuvre']}", f"{s['begin_s']:.0f}-{s['end_s']:.0f} s"] +
              ["-" if v is None else f"{100 * v:.0f} %" for v in s["information_share"][1:]]
              for i, s in enumerate(d["segments"])]
    card = "".join(f"<li>{html.escape(line.split(': ', 1)[1] if ': ' in line else line)} "
                   f"<span class='t'>({html.escape(line.split(': ', 1)[0].split('. ', 1)[-1])})</span></li>"
                   for line in d["instruction_card"])
    unreachable = "".join(f"<li>{html.escape(u)}</li>" for u in d["unreachable"])
    status = ("every target is reached" if d["reached"] else
              f"<b>not every target can be reached</b>:<ul>{unreachable}</ul>")
    page = f"""<!DOCTYPE html><html><head><meta charset="utf-8"><title>vfe design: {html.escape(d['design'])}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:auto}}table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:3px 8px;text-align:right}}.card{{border:2px solid #000;padding:10px 20px;
max-width:640px;page-break-inside:avoid}}.card li{{font-size:1.2em;margin:6px 0}}.t{{color:#555;font-size:.8em}}
@media print{{.noprint{{display:none}}}}</style></head><body>
<h1>Drive plan: {d['drive_duration_s']:.0f} s</h1>
<p class="noprint">Design {html.escape(d['design'])} ({d['mode']} mode, criterion {d['criterion']}), car, IMU and
estimator of {html.escape(d['experiment'])}: {status}. The plan as an experiment: <code>plan.toml</code>.</p>
<div class="card"><h2>Instruction card</h2><ol>{card}</ol>
<p>Limits: {d['limits']['max_speed_mps']:.0f} m/s, lateral {d['limits']['max_lateral_accel_mps2']:.1f} m/s^2,
longitudinal {d['limits']['max_longitudinal_accel_mps2']:.1f} m/s^2.</p></div>
<h2>Accuracy (V axes; RMSE includes the systematic bias)</h2>{_table(rows, head)}
<h2>Path on the {d['area']['kind']}</h2><img src="design_path.png" alt="the planned path inside the area">
<h2>Sigma versus drive time</h2><img src="design_sigma_vs_time.png" alt="reported sigma of each parameter versus drive time">
<h2>Why each segment is there: its share of each parameter's information</h2>
<p>1 - sigma_all^2 / sigma_without^2 with the segment's samples left out (100 %: nothing else determines it).</p>
{_table(shares, ["segment", "time"] + LABELS[1:])}
</body></html>"""
    index = out / "index.html"
    index.write_text(page)
    return index


def main(argv=None):
    parser = argparse.ArgumentParser(prog="vfe design page", description=__doc__)
    parser.add_argument("design_json")
    parser.add_argument("-o", "--output", required=True)
    args = parser.parse_args(argv)
    try:
        print(build(args.design_json, args.output))
    except (OSError, KeyError, ValueError) as error:
        print(f"vfe design: error: {args.design_json}: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
