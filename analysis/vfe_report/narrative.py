"""The "what this means" paragraphs, generated from the numbers (reasons from docs/CONVENTIONS.md facts 1-3).

Each function returns a list of plain-text sentences; the HTML layer escapes and joins them.
"""

import math

import numpy as np

from vfe_report import display, statistics
from vfe_report.display import PARAMETER_DISPLAY, RAD_TO_DEG, SCALE, fmt

DETERMINED_MAX_UNOBSERVABLE = 0.1  # a parameter counts as determined at a point when at most 10% of trials lack it
UNDETERMINED_MIN_UNOBSERVABLE = 0.9

# Why a parameter goes undetermined: the excitation it needs (CONVENTIONS.md facts 1-3).
WHY_UNDETERMINED = {
    "roll": "the NHC carry no roll information (a rotation about V's x axis only turns the y-z residual within its "
            "plane, CONVENTIONS fact 1): roll needs a prior or another source",
    "pitch": "pitch needs forward motion (it comes from the vertical velocity, fact 2)",
    "yaw": "yaw needs forward motion (it comes from the lateral velocity, fact 2)",
    "lever_arm_x": "the lever arm's x component is excited only by yaw (and pitch) rate (fact 3)",
    "lever_arm_y": "the lever arm's y component is excited only by roll rate: body roll in turns, road undulation "
                   "(fact 3)",
    "lever_arm_z": "the lever arm's z component is excited only by roll rate: body roll in turns, road undulation "
                   "(fact 3)",
}


LEVER_ARM_YZ_REASON = ("the lever arm's y and z components are excited only by roll rate: body roll in turns, "
                       "road undulation (fact 3)")


def _reason(k, undetermined):
    if k in (4, 5) and 4 in undetermined and 5 in undetermined:
        return LEVER_ARM_YZ_REASON
    return WHY_UNDETERMINED[PARAMETER_DISPLAY[k][0]]


def _name(k):
    return PARAMETER_DISPLAY[k][1]


def _with_unit(value_si, k):
    return f"{fmt(value_si * SCALE[k], 3)} {PARAMETER_DISPLAY[k][2]}"


def classify(results, p):
    """(determined, partly, undetermined) parameter indices at point p, by the data alone (unobservable_fraction)."""
    unobs = results.points["unobservable_fraction"][p]
    n_used = results.points["n_used"][p]
    determined = [k for k in range(6) if n_used[k] > 0 and unobs[k] <= DETERMINED_MAX_UNOBSERVABLE]
    undetermined = [k for k in range(6) if k not in determined and not unobs[k] < UNDETERMINED_MIN_UNOBSERVABLE]
    partly = [k for k in range(6) if k not in determined and k not in undetermined]
    return determined, partly, undetermined


def _excitation(results, p):
    trials = results.trials
    rows = trials["point_index"] == p
    out = {}
    for name in ("speed_mean_mps", "yaw_rate_rms_radps", "roll_rate_rms_radps", "pitch_rate_rms_radps",
                 "nhc_violation_rms_mps"):
        if name in trials and rows.any():
            out[name] = float(np.nanmean(trials[name][rows]))
    return out


def _excitation_note(k, exc):
    key = PARAMETER_DISPLAY[k][0]
    if key == "lever_arm_x" and "yaw_rate_rms_radps" in exc:
        return f"; the yaw rate here is {fmt(exc['yaw_rate_rms_radps'] * RAD_TO_DEG, 3)} deg/s RMS"
    if key in ("lever_arm_y", "lever_arm_z") and "roll_rate_rms_radps" in exc:
        return f"; the roll rate here is {fmt(exc['roll_rate_rms_radps'] * RAD_TO_DEG, 3)} deg/s RMS"
    if key in ("pitch", "yaw") and "speed_mean_mps" in exc:
        return f"; the mean speed here is {fmt(exc['speed_mean_mps'], 3)} m/s"
    return ""


# Sources of the sigma budget (/trials/sigma_budget) that vary from trial to trial in a Monte Carlo of one car: the
# noise and violations in the data, and the priors, whose centres the nominals draw. The rest (terms held at their
# priors, the drive resistance, the roll centre, the tyres' saturation, the slip's lag) are properties of the car,
# the same in every trial.
SAMPLED_SOURCES = ("data", "priors")
HELD_DOMINATES = 0.5  # share of the variance above which the held part is told


def budget_sentences(results, p):
    """What sets pitch's and yaw's reported sigma (docs/vehicle_terms.md, "Sigma budget"): the sources with at least
    10 % of the mean variance over the point's usable trials; where the car's own constants carry more than half,
    the bias in units of their part's sigma (the Monte Carlo of one car cannot sample them: their part of the
    sigma shows as a bias, |bias| / sigma of about 1 or less when the priors fit the car), and the trials' scatter
    in units of the sampled part's sigma (data and priors: about 1 when that part is honest)."""
    if "sigma_budget" not in results.trials or len(results.sigma_sources) != results.trials["sigma_budget"].shape[1]:
        return []
    t, names = results.trials, results.sigma_sources
    mask = statistics.used_mask(t)
    held = [i for i, n in enumerate(names) if n not in SAMPLED_SOURCES]
    sampled = [i for i, n in enumerate(names) if n in SAMPLED_SOURCES]
    sentences = []
    for k in (1, 2):
        rows = mask[:, k] & (t["point_index"] == p)
        if rows.sum() < 2:
            continue
        variance = np.nanmean(t["sigma_budget"][rows, :, k], axis=0)
        total = variance.sum()
        if not total > 0:
            continue
        share = variance / total
        order = [i for i in np.argsort(-share) if share[i] >= 0.1]
        held_words = [f"{names[i]} held at its prior" if names[i].startswith("K_") or names[i] == "x_pc"
                      else f"the {names[i]}" for i in range(len(names))]
        text = (f"{_name(k).capitalize()}'s reported sigma comes "
                + ", ".join(f"{fmt(100 * share[i], 2)} % from {'the ' if names[i] in SAMPLED_SOURCES else ''}"
                            f"{held_words[i] if names[i] not in SAMPLED_SOURCES else names[i]}" for i in order))
        held_share = share[held].sum()
        if held_share > HELD_DOMINATES:
            held_sigma = math.sqrt(variance[held].sum())
            errors = t["error"][rows, k]
            bias = float(np.mean(errors))
            text += (f"; the car's own constants (terms held at their priors, drive resistance, roll centre: "
                     f"{fmt(100 * held_share, 2)} % of the variance) are the same in every trial, so in this Monte "
                     f"Carlo of one car that part is a bias, not spread: the bias is {fmt(bias / held_sigma, 2)} "
                     f"times its sigma")
            sampled_variance = variance[sampled].sum()
            if sampled_variance > 0 and rows.sum() > 2:
                # the other part is what the trials sample: their scatter checks it
                scatter = float(np.std(errors, ddof=1)) / math.sqrt(sampled_variance)
                text += (f", and the trials' scatter is {fmt(scatter, 2)} times the sigma of the sampled part "
                         f"(data and priors)")
        sentences.append(text + ".")
    return sentences


def point_paragraph(results, p):
    pts = results.points
    sentences = []
    n = int(pts["n_trials"][p])
    if n == 0:
        return [f"No trial of this point has been written yet (requested: {results.attrs.get('trials_per_point')})."]
    determined, partly, undetermined = classify(results, p)
    exc = _excitation(results, p)
    if determined:
        parts = [f"{_name(k)} to {_with_unit(pts['std_empirical'][p, k], k)} (1 sigma)" for k in determined]
        sentences.append("Determined: " + "; ".join(parts) + ".")
    groups = {}  # parameters with the same reason and fraction are told together
    for k in undetermined:
        key = (fmt(100 * pts["unobservable_fraction"][p, k], 3), _reason(k, undetermined))
        groups.setdefault(key, []).append(k)
    for (percent, reason), ks in groups.items():
        names = " and ".join(_name(k) for k in ks)
        verb = "are" if len(ks) > 1 else "is"
        sentences.append(f"{names[0].upper() + names[1:]} {verb} undetermined in {percent}% of the trials: "
                         f"{reason}{_excitation_note(ks[0], exc)}.")
    for k in partly:
        sentences.append(f"{_name(k).capitalize()} is determined in only "
                         f"{fmt(100 * (1 - pts['unobservable_fraction'][p, k]), 3)}% of the trials: the drives sit at "
                         f"the edge of the excitation it needs ({WHY_UNDETERMINED[PARAMETER_DISPLAY[k][0]]})"
                         f"{_excitation_note(k, exc)}.")
    from_prior = [k for k in undetermined if pts["n_used"][p, k] > 0]
    if from_prior:
        sentences.append("The statistics of " + ", ".join(_name(k) for k in from_prior) + " come from the prior "
                         "alone: the sigma reported is the prior's ("
                         + ", ".join(_with_unit(pts["sigma_reported_mean"][p, k], k) for k in from_prior)
                         + "), and the error is the truth's scatter about the nominal.")
    if 0 in determined:
        sentences.append("Roll is reported determined by the data, which the NHC cannot do (CONVENTIONS fact 1): "
                         "suspect the observability test or the expected information.")
    bias_dominated = [k for k in determined
                      if np.isfinite(pts["bias"][p, k]) and abs(pts["bias"][p, k]) > pts["std_empirical"][p, k]]
    if bias_dominated:
        sentences.append("Bias dominates the error of " + ", ".join(
            f"{_name(k)} (bias {_with_unit(pts['bias'][p, k], k)}, sigma {_with_unit(pts['std_empirical'][p, k], k)})"
            for k in bias_dominated) + ": the error is systematic (model mismatch such as NHC violations at Vo), "
            "more trials or longer drives will not remove it.")
    elif determined:
        sentences.append("Noise dominates the error of every determined parameter (|bias| < sigma).")
    resolved = [k for k in determined if k not in bias_dominated
                and display.bias_fails(pts["bias_ci95_low"][p, k], pts["bias_ci95_high"][p, k])]
    if resolved:
        sentences.append("The trials still resolve a bias smaller than the sigma for " + ", ".join(
            f"{_name(k)} ({_with_unit(pts['bias'][p, k], k)}, 95% CI excludes 0)" for k in resolved) + ".")
    for group, ks in (("angle", [k for k in determined if k < 3]), ("lever-arm", [k for k in determined if k >= 3])):
        if len(ks) > 1:
            worst = max(ks, key=lambda k: pts["rmse"][p, k] if np.isfinite(pts["rmse"][p, k]) else -1)
            sentences.append(f"The largest {group} error is {_name(worst)}'s, RMSE "
                             f"{_with_unit(pts['rmse'][p, worst], worst)}.")
    over = [k for k in range(6) if display.ratio_fails(pts["spread_ratio"][p, k]) and pts["spread_ratio"][p, k] > 1]
    under = [k for k in range(6) if display.ratio_fails(pts["spread_ratio"][p, k]) and pts["spread_ratio"][p, k] < 1]
    if over:
        sentences.append("The estimator is over-confident for " + ", ".join(
            f"{_name(k)} (empirical/reported sigma {fmt(pts['spread_ratio'][p, k], 3)})" for k in over) + ".")
    if under:
        sentences.append("The estimator is conservative for " + ", ".join(
            f"{_name(k)} (ratio {fmt(pts['spread_ratio'][p, k], 3)})" for k in under) + ".")
    if not over and not under and determined:
        sentences.append("The reported sigmas match the Monte Carlo spread within 0.8-1.25 for every determined "
                         "parameter.")
    sentences += budget_sentences(results, p)
    rate = pts["convergence_rate"][p]
    if np.isfinite(rate) and rate < 1:
        sentences.append(f"{fmt(100 * (1 - rate), 3)}% of the trials did not converge.")
    return sentences


def sweep_paragraph(results, key):
    pts = results.points
    sentences = []
    values = results.values[key]
    if results.is_numeric(key):
        for name, points in _series(results, key).items():
            points = sorted(points, key=lambda p: values[p])
            lo, hi = points[0], points[-1]
            if lo == hi:
                continue
            v_lo, v_hi = values[lo], values[hi]
            parts = []
            for k in range(6):
                a, b = pts["rmse"][lo, k], pts["rmse"][hi, k]
                if np.isfinite(a) and np.isfinite(b) and a > 0 and b > 0:
                    factor = b / a
                    trend = "grows" if factor > 1.2 else ("falls" if factor < 1 / 1.2 else "stays")
                    text = f"{_name(k)} {trend} x{fmt(factor, 3)} ({_with_unit(a, k)} to {_with_unit(b, k)}"
                    if v_lo > 0 and v_hi > v_lo and trend != "stays":
                        text += f", about {key.rsplit('.', 1)[-1]}^{fmt(math.log(factor) / math.log(v_hi / v_lo), 2)}"
                    parts.append(text + ")")
                elif np.isfinite(a) != np.isfinite(b):
                    parts.append(f"{_name(k)} is determined only at {fmt(v_lo if np.isfinite(a) else v_hi)}")
                else:
                    parts.append(f"{_name(k)} is undetermined at both ends")
            at = f" (at {name})" if name else ""
            sentences.append(f"From {key} = {fmt(v_lo)} to {fmt(v_hi)}{at}, the RMSE of " + "; ".join(parts) + ".")
    else:
        for k in range(6):
            rmse = pts["rmse"][:, k]
            good = [p for p in range(results.n_points) if np.isfinite(rmse[p])]
            if not good:
                sentences.append(f"{_name(k).capitalize()} is undetermined for every {key}.")
                continue
            best = min(good, key=lambda p: rmse[p])
            worst = max(good, key=lambda p: rmse[p])
            missing = [values[p] for p in range(results.n_points) if p not in good]
            text = (f"{_name(k).capitalize()}: best {values[best]} (RMSE {_with_unit(rmse[best], k)}), worst "
                    f"{values[worst]} (RMSE {_with_unit(rmse[worst], k)})")
            if missing:
                text += f"; undetermined for {', '.join(dict.fromkeys(missing))}"
            sentences.append(text + ".")
    return sentences


def _series(results, key):
    """The points grouped by the values of the other swept keys (as the figures draw them)."""
    others = [k for k in results.swept_keys if k != key]
    groups = {}
    for p in range(results.n_points):
        name = ", ".join(f"{k} = {fmt(results.values[k][p]) if results.is_numeric(k) else results.values[k][p]}"
                         for k in others)
        groups.setdefault(name, []).append(p)
    return groups


def nees_paragraph(results):
    pts = results.points
    valid = [p for p in range(results.n_points) if np.isfinite(pts["nees_mean"][p])]
    if not valid:
        return ["No point has a usable NEES yet."]
    high = [p for p in valid if pts["nees_mean"][p] > pts["nees_ci95_high"][p]]
    low = [p for p in valid if pts["nees_mean"][p] < pts["nees_ci95_low"][p]]
    inside = len(valid) - len(high) - len(low)
    sentences = [f"{inside} of {len(valid)} points have a mean NEES inside the chi-square 95% bounds."]
    if high:
        sentences.append("Above the bounds (the reported covariance is too small, errors larger than claimed): points "
                         + ", ".join(str(p) for p in high) + ".")
    if low:
        sentences.append("Below the bounds (the reported covariance is too large, conservative): points "
                         + ", ".join(str(p) for p in low) + ".")
    return sentences


def information_paragraph(results):
    trials = results.trials
    if "condition_number" not in trials or trials["condition_number"].size == 0:
        return ["The file holds no information-matrix data."]
    medians = []
    for p in range(results.n_points):
        c = trials["condition_number"][(trials["point_index"] == p) & np.isfinite(trials["condition_number"])]
        if c.size:
            medians.append((float(np.median(c)), p))
    if not medians:
        return ["Every trial's condition number is infinite: the information matrix is singular (some direction "
                "is not excited at all)."]
    best, worst = min(medians), max(medians)
    sentences = [f"The median condition number of the expected information ranges from {fmt(best[0], 3)} (point "
                 f"{best[1]}) to {fmt(worst[0], 3)} (point {worst[1]})."]
    if worst[0] > 1e6:
        sentences.append("Condition numbers above 1e6 mean one direction of (roll, pitch, yaw, lever arm) is barely "
                         "excited; the parameters along it come from the prior or are undetermined.")
    return sentences


def basin_paragraph(results):
    trials = results.trials
    if "initial_error" not in trials or trials["initial_error"].shape[0] == 0:
        return ["The file holds no initial errors."]
    converged = trials["converged"] != 0
    sentences = [f"{int(converged.sum())} of {converged.size} trials converged."]
    flat = []
    for k in range(6):
        pick = converged & (trials["determined"][:, k] != 0) & np.isfinite(trials["error"][:, k]) \
            & np.isfinite(trials["initial_error"][:, k])
        x, y = np.abs(trials["initial_error"][pick, k]), np.abs(trials["error"][pick, k])
        if x.size > 2 and np.std(x) > 0 and np.std(y) > 0:
            r = float(np.corrcoef(x, y)[0, 1])
            from_data = trials.get("from_data", trials["determined"])[pick, k]
            if abs(r) < 0.3:
                flat.append(k)
            elif np.mean(from_data == 0) > 0.5:
                sentences.append(f"The {_name(k)} error follows the initial error (r = {fmt(r, 2)}) as expected: the "
                                 "data do not determine it, so the estimate stays near the nominal (the prior's "
                                 "centre).")
            else:
                sentences.append(f"The {_name(k)} error correlates with the initial error (r = {fmt(r, 2)}) although "
                                 "the data determine it: the solution depends on the start.")
    if flat:
        sentences.append("The final error does not depend on the initial error for " +
                         ", ".join(_name(k) for k in flat) + " (|r| < 0.3) over initial errors up to " +
                         ", ".join(_with_unit(np.nanmax(np.abs(trials['initial_error'][:, k])), k) for k in flat) + ".")
    init = np.abs(trials["initial_error"][:, :3]).max(axis=1)
    if (~converged).any() and np.isfinite(init[~converged]).any():
        worst = np.nanmax(init[~converged]) * RAD_TO_DEG
        sentences.append(f"The non-converged trials started at up to {fmt(worst, 3)} deg of angle error.")
    return sentences


def drive_paragraph(results):
    d = results.drive
    if "t" not in d or d["t"].size == 0:
        return ["The file holds no example drive."]
    sentences = [f"{fmt(d['t'][-1] - d['t'][0], 4)} s of driving"]
    if "speed_mps" in d:
        sentences[0] += f" at {fmt(np.mean(d['speed_mps']), 3)} m/s mean speed"
    sentences[0] += "."
    if "w_V" in d:
        rms = np.sqrt(np.mean(d["w_V"] ** 2, axis=0)) * RAD_TO_DEG
        sentences.append(f"RMS rates: yaw {fmt(rms[2], 3)}, roll {fmt(rms[0], 3)}, pitch {fmt(rms[1], 3)} deg/s; "
                         "yaw rate excites the lever arm's x component, roll rate its y and z components.")
    if "nhc_violation_mps" in d:
        rms = np.sqrt(np.mean(d["nhc_violation_mps"] ** 2, axis=0))
        sentences.append(f"NHC violation at Vo: {fmt(rms[0], 3)} m/s RMS sideways, {fmt(rms[1], 3)} m/s RMS "
                         "vertically" + (" (the constraints hold exactly: a kinematic drive)."
                                         if rms.max() == 0 else "; it acts as measurement noise and, where it "
                                         "correlates with the motion, as bias."))
    return sentences
