"""The report's figures (matplotlib, Agg backend), written as PNG files beside index.html.

Each function draws one figure from a Results and returns a Figure record (file name, caption, alt text), or None
when the file holds nothing to draw. Axis labels carry units; angles are shown in deg, lever arms in mm.
"""

import math
from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from vfe_report import conclusion, statistics  # noqa: E402
from vfe_report.display import PARAMETER_DISPLAY, RAD_TO_DEG, SCALE  # noqa: E402

DPI = 90
MAX_HISTOGRAM_POINTS = 24  # one histogram figure per sweep point, up to this many
MAX_LEGEND_SERIES = 10
# every file name the figures below write (build_report removes them from the output directory first)
FILE_PATTERNS = ("histograms_point*.png", "accuracy_vs_*.png", "bias_vs_*.png", "sigma_vs_*.png", "nees.png", "information.png",
                 "convergence_basin.png", "drive_example.png")


@dataclass
class Figure:
    file: str
    caption: str
    alt: str


def _legend(ax, **kwargs):
    if ax.get_legend_handles_labels()[0]:
        ax.legend(**kwargs)


def _axis_label(index):
    _, name, unit, _ = PARAMETER_DISPLAY[index]
    return f"{name} error [{unit}]"


def _save(fig, out_dir, file):
    # fixed margins instead of tight_layout, which costs more than the drawing itself
    fig.savefig(out_dir / file, dpi=DPI)
    plt.close(fig)
    return file


def _safe_name(key):
    return "".join(c if c.isalnum() else "_" for c in key)


def _grid_margins(fig, categorical=False, legend_rows=0):
    """Margins of the 2 x 3 parameter grids (room for rotated category labels when categorical, and for a figure
    legend of legend_rows rows below the panels)."""
    bottom = (0.17 if categorical else 0.09) + (0.035 * legend_rows + 0.03 if legend_rows else 0.0)
    fig.subplots_adjust(left=0.07, right=0.985, top=0.91, bottom=bottom,
                        hspace=0.55 if categorical else 0.38, wspace=0.3)


def series_colours(n):
    """n distinct colours, one per plotted series (tab10 up to 10, tab20 up to 20, else sampled from viridis)."""
    if n <= 10:
        return [plt.get_cmap("tab10")(i) for i in range(n)]
    if n <= 20:
        return [plt.get_cmap("tab20")(i) for i in range(n)]
    return [plt.get_cmap("viridis")(i / (n - 1)) for i in range(n)]


LEGEND_COLUMNS = 4


def _figure_legend(fig, axes):
    """One legend for the whole grid, below the panels, so no legend covers data; returns its number of rows."""
    handles, labels = {}, []
    for ax in np.ravel(axes):
        for handle, label in zip(*ax.get_legend_handles_labels()):
            if label not in handles:
                handles[label] = handle
                labels.append(label)
    if not labels:
        return 0
    # as many columns as fit the figure's width (about 5.5 px per character at fontsize 7 and DPI 90, plus the
    # marker and the spacing)
    width_px = fig.get_size_inches()[0] * DPI
    fit = int(width_px // (5.5 * max(len(label) for label in labels) + 70))
    ncol = max(1, min(LEGEND_COLUMNS, len(labels), fit))
    fig.legend([handles[label] for label in labels], labels, loc="lower center", ncol=ncol, fontsize=7,
               frameon=False, bbox_to_anchor=(0.5, 0.0))
    return math.ceil(len(labels) / ncol)


def spans_decades(values):
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    return values.size > 1 and values.min() > 0 and values.max() / values.min() > 10.0


def histograms(results, point, out_dir):
    """Error histogram per parameter at one sweep point with N(0, mean reported sigma) overlaid."""
    trials = results.trials
    used = statistics.used_mask(trials) & (trials["point_index"] == point)[:, None]
    if not used.any():
        return None
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5))
    for k, ax in enumerate(axes.flat):
        errors = trials["error"][used[:, k], k] * SCALE[k]
        if errors.size == 0:
            ax.text(0.5, 0.5, "undetermined in every trial", ha="center", va="center", transform=ax.transAxes)
            ax.set_xlabel(_axis_label(k))
            ax.set_yticks([])
            continue
        sigma = results.points["sigma_reported_mean"][point, k] * SCALE[k]
        bins = max(5, min(40, int(math.sqrt(errors.size)) + 1))
        ax.hist(errors, bins=bins, density=True, color="#8fb3d9", edgecolor="#2d5f8f", label="trials")
        if np.isfinite(sigma) and sigma > 0:
            lim = max(4 * sigma, np.max(np.abs(errors)))
            x = np.linspace(-lim, lim, 300)
            ax.plot(x, np.exp(-0.5 * (x / sigma) ** 2) / (sigma * math.sqrt(2 * math.pi)), color="#c0392b",
                    label=f"N(0, {sigma:.3g}) reported")
        ax.axvline(results.points["bias"][point, k] * SCALE[k], color="k", ls="--", lw=1, label="bias")
        ax.set_xlabel(_axis_label(k))
        ax.set_ylabel(f"density [1/{PARAMETER_DISPLAY[k][2]}]")
        ax.set_title(f"{PARAMETER_DISPLAY[k][1]} (n = {errors.size})", fontsize=10)
        _legend(ax, fontsize=7)
    fig.suptitle(f"Error histograms, point {point}: {results.labels[point]}", fontsize=10)
    _grid_margins(fig)
    file = _save(fig, out_dir, f"histograms_point{point}.png")
    return Figure(file, f"Point {point} ({results.labels[point]}): error of each parameter over the trials that "
                  "determined it; red: the Gaussian of the mean reported sigma centred on the truth; dashed: bias.",
                  f"error histograms, point {point}")


def _series_for(results, key):
    """Groups the points by the values of the other swept keys: one plotted line per group."""
    others = [k for k in results.swept_keys if k != key]
    groups = {}
    for p in range(results.n_points):
        name = ", ".join(f"{k}={results.values[k][p]}" for k in others)
        groups.setdefault(name, []).append(p)
    return groups


def _x_positions(results, key, points):
    if results.is_numeric(key):
        return np.asarray(results.values[key], dtype=float)[points], None
    categories = list(dict.fromkeys(results.values[key]))
    return np.array([categories.index(results.values[key][p]) for p in points], dtype=float), categories


def _setup_x(ax, results, key, categories):
    if categories is not None:
        ax.set_xticks(range(len(categories)))
        ax.set_xticklabels(categories, rotation=30, ha="right", fontsize=8)
        ax.set_xlim(-0.5, len(categories) - 0.5)
    elif spans_decades(results.values[key]):
        ax.set_xscale("log")
        values = np.asarray(results.values[key], dtype=float)
        ax.set_xlim(values.min() / 1.5, values.max() * 1.5)
    ax.set_xlabel(key_label(results, key))


def _mark_if_empty(ax, arrays):
    """Writes a note into a panel whose data are all NaN (the parameter undetermined at every point)."""
    if not any(np.isfinite(np.asarray(a, dtype=float)).any() for a in arrays):
        ax.text(0.5, 0.5, "undetermined at every point", ha="center", va="center", transform=ax.transAxes)
        ax.set_ylim(-1, 1)
        return True
    return False


def key_label(results, key):
    """Axis label of a swept key: the key with its unit (the suffix convention of vfe's configs, e.g. `_mps`)."""
    unit = key_unit(key)
    return f"{key} [{unit}]" if unit else (f"{key} [1]" if results.is_numeric(key) else key)


_SUFFIX_UNITS = (("_mps2", "m/s^2"), ("_mps", "m/s"), ("_radps", "rad/s"), ("_degps", "deg/s"), ("_rad", "rad"),
                 ("_deg", "deg"), ("_m", "m"), ("_s", "s"), ("_hz", "Hz"), ("_mm", "mm"))


def key_unit(key):
    leaf = key.rsplit(".", 1)[-1]
    for suffix, unit in _SUFFIX_UNITS:
        if leaf.endswith(suffix):
            return unit
    return ""


def bias_vs_key(results, key, out_dir):
    """Bias with its 95% CI against one swept key, one panel per parameter."""
    pts = results.points
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5))
    groups = _series_for(results, key)
    colours = series_colours(len(groups))
    for k, ax in enumerate(axes.flat):
        _mark_if_empty(ax, [pts["bias"][:, k]])
        for i, (name, points) in enumerate(groups.items()):
            x, categories = _x_positions(results, key, points)
            shift = 0.08 * (i - (len(groups) - 1) / 2) if categories is not None else 0.0
            bias = pts["bias"][points, k] * SCALE[k]
            if not np.isfinite(bias).any():
                continue
            low = bias - pts["bias_ci95_low"][points, k] * SCALE[k]
            high = pts["bias_ci95_high"][points, k] * SCALE[k] - bias
            ax.errorbar(x + shift, bias, yerr=[low, high], fmt="o-" if categories is None else "o", capsize=3,
                        ms=4, color=colours[i], label=name if name and i < MAX_LEGEND_SERIES else None)
        ax.axhline(0, color="k", lw=0.7)
        _setup_x(ax, results, key, categories)
        ax.set_ylabel(f"{PARAMETER_DISPLAY[k][1]} bias [{PARAMETER_DISPLAY[k][2]}]")
    fig.suptitle(f"Bias (mean error) with 95% CI against {key}", fontsize=10)
    _grid_margins(fig, categorical=not results.is_numeric(key), legend_rows=_figure_legend(fig, axes))
    file = _save(fig, out_dir, f"bias_vs_{_safe_name(key)}.png")
    return Figure(file, f"Bias of each parameter against {key}, error bars: 95% CI of the mean (Student t).",
                  f"bias against {key}")


def sigma_vs_key(results, key, out_dir):
    """Empirical sigma (with its chi-square 95% CI) and mean reported sigma against one swept key."""
    pts = results.points
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5))
    groups = _series_for(results, key)
    colours = series_colours(len(groups))
    for k, ax in enumerate(axes.flat):
        positive = []
        _mark_if_empty(ax, [pts["std_empirical"][:, k], pts["sigma_reported_mean"][:, k]])
        for i, (name, points) in enumerate(groups.items()):
            x, categories = _x_positions(results, key, points)
            shift = 0.08 * (i - (len(groups) - 1) / 2) if categories is not None else 0.0
            std = pts["std_empirical"][points, k] * SCALE[k]
            if not np.isfinite(std).any():
                continue
            ci = np.array([statistics.sigma_ci95(s, n) for s, n in zip(std, pts["n_used"][points, k])])
            reported = pts["sigma_reported_mean"][points, k] * SCALE[k]
            suffix = f" ({name})" if name else ""
            style = "-" if categories is None else ""
            ax.errorbar(x + shift, std, yerr=[std - ci[:, 0], ci[:, 1] - std], fmt="o" + style, capsize=3, ms=4,
                        color=colours[i], label=("empirical" + suffix) if i < MAX_LEGEND_SERIES else None)
            ax.plot(x + shift, reported, "s" + ("--" if categories is None else ""), mfc="none", ms=6,
                    color=colours[i], label=("reported" + suffix) if i < MAX_LEGEND_SERIES else None)
            positive.extend(v for v in np.concatenate([std, reported]) if np.isfinite(v) and v > 0)
        _setup_x(ax, results, key, categories)
        if len(positive) > 1 and max(positive) / min(positive) > 10.0:
            ax.set_yscale("log")
        ax.set_ylabel(f"{PARAMETER_DISPLAY[k][1]} sigma [{PARAMETER_DISPLAY[k][2]}]")
    fig.suptitle(f"Empirical sigma (95% CI) and mean reported sigma against {key}", fontsize=10)
    _grid_margins(fig, categorical=not results.is_numeric(key), legend_rows=_figure_legend(fig, axes))
    file = _save(fig, out_dir, f"sigma_vs_{_safe_name(key)}.png")
    return Figure(file, f"Sigma of each parameter against {key}: circles the empirical standard deviation of the "
                  "error with its chi-square 95% CI, squares the RMS of the sigma the estimator reported.",
                  f"sigma against {key}")


def accuracy_vs_key(results, key, out_dir):
    """The sweep's first figure: RMSE of each parameter (lever arm along the vehicle axes V when the file has the
    data) against one swept key, with the RMS reported sigma beside it; one colour per combination of the other
    keys."""
    rows = conclusion.sweep_rows(results)  # [parameter][point]
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5))
    groups = _series_for(results, key)
    colours = series_colours(len(groups))
    for k, ax in enumerate(axes.flat):
        rmse_all = [r.rmse for r in rows[k]]
        _mark_if_empty(ax, [rmse_all])
        categories = None
        positive = []
        for i, (name, points) in enumerate(groups.items()):
            x, categories = _x_positions(results, key, points)
            rmse = np.array([rows[k][p].rmse for p in points])
            reported = np.array([rows[k][p].reported for p in points])
            if not np.isfinite(rmse).any():
                continue
            suffix = f" ({name})" if name else ""
            line = "-" if categories is None else ""
            ax.plot(x, rmse, "o" + line, color=colours[i], ms=4,
                    label=("RMSE" + suffix) if i < MAX_LEGEND_SERIES else None)
            ax.plot(x, reported, "s" + (":" if categories is None else ""), mfc="none", ms=6, color=colours[i],
                    label=("reported sigma" + suffix) if i < MAX_LEGEND_SERIES else None)
            positive.extend(v for v in np.concatenate([rmse, reported]) if np.isfinite(v) and v > 0)
        _setup_x(ax, results, key, categories)
        if len(positive) > 1 and max(positive) / min(positive) > 10.0:
            ax.set_yscale("log")
        ax.set_ylabel(f"{rows[k][0].name} RMSE [{rows[k][0].unit}]", fontsize=9)
    fig.suptitle(f"Accuracy (RMSE) and RMS reported sigma against {key}", fontsize=10)
    _grid_margins(fig, categorical=not results.is_numeric(key), legend_rows=_figure_legend(fig, axes))
    file = _save(fig, out_dir, f"accuracy_vs_{_safe_name(key)}.png")
    return Figure(file, f"RMSE of each parameter against {key} (filled circles) and the RMS of the sigma the estimator "
                  "reported (open squares, same colour): where the squares lie below the circles the reported sigma "
                  "is too small. Lever arm along the vehicle axes V when the file holds the data.",
                  f"accuracy against {key}")


def _point_axis(ax, results):
    ax.set_xticks(range(results.n_points))
    if results.n_points <= 12:
        ax.set_xticklabels([f"{p}" for p in range(results.n_points)])
    ax.set_xlabel("sweep point [index, see the table]")
    ax.set_xlim(-0.5, results.n_points - 0.5)


def nees(results, out_dir):
    """Mean NEES per point against its chi-square 95% bounds and its expected value (the mean dof)."""
    pts = results.points
    if not np.isfinite(pts["nees_mean"]).any():
        return None
    fig, ax = plt.subplots(figsize=(max(6, min(14, 0.5 * results.n_points + 4)), 4))
    x = np.arange(results.n_points)
    ax.bar(x, pts["nees_ci95_high"] - pts["nees_ci95_low"], bottom=pts["nees_ci95_low"], width=0.6,
           color="#b7e1b5", label="chi-square 95% bounds")
    ax.plot(x, pts["nees_dof"], "_", color="#1e7b1e", ms=24, mew=2, label="expected (mean dof)")
    ax.plot(x, pts["nees_mean"], "o", color="#2d5f8f", label="mean NEES")
    ax.set_ylabel("mean NEES [1]")
    _point_axis(ax, results)
    if np.nanmax(pts["nees_mean"]) / max(np.nanmin(pts["nees_ci95_low"]), 1e-12) > 20:
        ax.set_yscale("log")
    _legend(ax, fontsize=8)
    ax.set_title("Normalized estimation error squared over the determined parameters", fontsize=10)
    width_in = fig.get_size_inches()[0]
    # margins in inches (the figure's width varies with the number of points): room for the log tick labels and
    # the y label at any width
    fig.subplots_adjust(left=0.95 / width_in, right=1 - 0.15 / width_in, bottom=0.14, top=0.9)
    return Figure(_save(fig, out_dir, "nees.png"), "Mean NEES per sweep point; a consistent estimator's mean NEES "
                  "falls inside the green band (chi-square 95% bounds for n trials of dof parameters).", "NEES")


def information(results, out_dir):
    """Expected-information eigenvalue spectra (median over trials) and condition number per point."""
    trials = results.trials
    if "info_eigenvalues" not in trials or trials["info_eigenvalues"].shape[0] == 0:
        return None
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.5))
    cmap = plt.get_cmap("viridis")
    for p in range(results.n_points):
        rows = trials["point_index"] == p
        if not rows.any():
            continue
        eig = trials["info_eigenvalues"][rows]
        eig = np.where(np.isfinite(eig) & (eig > 0), eig, np.nan)
        # median over the trials with a positive eigenvalue; an eigenvalue that is 0 in every trial (roll without a
        # prior, CONVENTIONS fact 1) leaves a gap and is counted in the legend
        has = np.isfinite(eig).any(axis=0)
        median = np.full(6, np.nan)
        median[has] = np.nanmedian(eig[:, has], axis=0)
        zeros = int(np.count_nonzero(~has))
        label = f"{p}" + (f" ({zeros} zero)" if zeros else "")
        left.plot(np.arange(1, 7), median, "o-", color=cmap(p / max(1, results.n_points - 1)),
                  label=label if p < MAX_LEGEND_SERIES else None)
    if left.lines:
        left.set_yscale("log")
    left.set_xticks(range(1, 7))
    left.set_xlim(0.5, 6.5)
    left.set_xlabel("eigenvalue index, ascending [1]")
    left.set_ylabel("information eigenvalue [SI: 1/rad^2, 1/m^2]")
    left.set_title("Expected information spectrum (median over trials)", fontsize=10)
    _legend(left, title="point", fontsize=7)
    if "condition_number" in trials:
        data = [trials["condition_number"][(trials["point_index"] == p) & np.isfinite(trials["condition_number"])]
                for p in range(results.n_points)]
        x = [p for p in range(results.n_points) if data[p].size]
        if x:
            right.boxplot([data[p] for p in x], positions=x, widths=0.6)
            right.set_yscale("log")
        _point_axis(right, results)
        right.set_ylabel("condition number [1]")
        right.set_title("Condition number of the expected information", fontsize=10)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.13, top=0.91, wspace=0.25)
    return Figure(_save(fig, out_dir, "information.png"), "Left: eigenvalues of the expected information matrix "
                  "(median over the trials of each point; non-positive eigenvalues are not drawn). Right: "
                  "its condition number over the trials of each point (box: quartiles, whiskers: 1.5 IQR).",
                  "information spectra")


def convergence_basin(results, out_dir):
    """Final estimate error against initial (nominal) error, per parameter; non-converged trials marked."""
    trials = results.trials
    if "initial_error" not in trials or trials["initial_error"].shape[0] == 0:
        return None
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5))
    converged = trials["converged"] != 0
    determined = trials["determined"] != 0
    for k, ax in enumerate(axes.flat):
        unit = PARAMETER_DISPLAY[k][2]
        x = trials["initial_error"][:, k] * SCALE[k]
        y = trials["error"][:, k] * SCALE[k]
        good = converged & determined[:, k] & np.isfinite(y)
        bad = ~converged & np.isfinite(y)
        ax.scatter(x[good], y[good], s=6, c="#2d5f8f", label="converged, determined")
        loose = converged & ~determined[:, k] & np.isfinite(y)
        if loose.any():
            ax.scatter(x[loose], y[loose], s=6, c="#999999", label="converged, undetermined")
        if bad.any():
            ax.scatter(x[bad], y[bad], s=14, c="#c0392b", marker="x", label="not converged")
        _legend(ax, fontsize=7)
        ax.set_xlabel(f"initial {PARAMETER_DISPLAY[k][1]} error [{unit}]")
        ax.set_ylabel(f"final {PARAMETER_DISPLAY[k][1]} error [{unit}]")
    fig.suptitle("Convergence basin: estimate error against initial error (all points)", fontsize=10)
    _grid_margins(fig)
    return Figure(_save(fig, out_dir, "convergence_basin.png"), "Final error against the initial (nominal minus "
                  "truth) error of each trial, all sweep points together; a flat cloud means the estimate does not "
                  "depend on where it started.", "convergence basin")


def drive(results, out_dir):
    """Time series of the representative drive: speed, body rates, NHC violation."""
    d = results.drive
    if "t" not in d or d["t"].size == 0:
        return None
    t = d["t"]
    fig, axes = plt.subplots(3, 1, figsize=(12, 7.5), sharex=True)
    if "speed_mps" in d:
        axes[0].plot(t, d["speed_mps"], color="#2d5f8f")
    axes[0].set_ylabel("speed [m/s]")
    if "w_V" in d:
        for i, name in ((2, "yaw rate"), (0, "roll rate"), (1, "pitch rate")):
            axes[1].plot(t, d["w_V"][:, i] * RAD_TO_DEG, lw=0.9, label=name)
        _legend(axes[1], fontsize=8, loc="upper right")
    axes[1].set_ylabel("w_V [deg/s]")
    if "nhc_violation_mps" in d:
        axes[2].plot(t, d["nhc_violation_mps"][:, 0], lw=0.9, label="v_V y (sideslip)")
        axes[2].plot(t, d["nhc_violation_mps"][:, 1], lw=0.9, label="v_V z (vertical)")
        _legend(axes[2], fontsize=8, loc="upper right")
    axes[2].set_ylabel("NHC violation [m/s]")
    axes[2].set_xlabel("time [s]")
    fig.suptitle(f"Representative drive of point 0: {d.get('description', '')}", fontsize=10)
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.08, top=0.93, hspace=0.12)
    return Figure(_save(fig, out_dir, "drive_example.png"), "The representative drive (/drives/example): speed, "
                  "angular rate of the vehicle in V, and the NHC violation at Vo.", "drive time series")
