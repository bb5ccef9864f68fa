"""What the calibrate.json charts share: the studies' rows, the campaign's settings, markers and axes."""
import re

import matplotlib.lines
import matplotlib.ticker
import numpy as np

from ..common import NotRun, num
from ..data import cell_at, rev_voxel


def study_rows(c, key):
    """The rows of calibrate.json's study `key` (dicts), or NotRun naming the file and its stage."""
    cal = c.calibrate
    if cal is None:
        raise NotRun(f"OUT/calibrate.json is absent: {c.source('calibrate.json')} did not run")
    if not isinstance(cal, dict) or "unreadable" in cal:
        raise NotRun(f"OUT/calibrate.json unreadable ({c.source('calibrate.json')})")
    rows = cal.get(key)
    if not isinstance(rows, list) or not rows:
        raise NotRun(f"{c.source('calibrate.json')} has no {key} list")
    return [r for r in rows if isinstance(r, dict)]


COLLISION_COLOR = {"trt": "tab:blue", "bgk": "tab:red"}
LBM_STATUS = ["converged", "not converged", "diverged"]
DEM_STATUS = ["stable", "energy drift", "servo did not settle", "blow-up"]
DEM_STATUS_COLOR = {"stable": "tab:green", "energy drift": "tab:orange", "servo did not settle": "tab:brown", "blow-up": "tab:red"}
CAMPAIGN = dict(color="tab:purple", ls="--", lw=1.3, zorder=4)
BOTTOM = 0.04  # where a failed run's cross sits, as a fraction of the axis height


def calib_rows(rows, x):
    """The rows sorted by the numeric column x (rows without it last)."""
    return sorted(rows, key=lambda r: (num(r.get(x)) is None, num(r.get(x)) or 0.0))


def lbm_marker(status, color):
    """Marker style of an LBM solve: converged filled circle, not converged open circle, diverged cross."""
    if status == "diverged":
        return dict(marker="x", ms=8, mew=2, color=color, ls="none")
    if status == "converged":
        return dict(marker="o", ms=6, color=color, ls="none")
    return dict(marker="o", ms=7, mfc="none", mew=1.5, color=color, ls="none")


def mark_campaign(ax, x, text="campaign"):
    """The campaign's setting x as a vertical dashed line with a label at the top of the axis."""
    if x is None:
        return
    ax.axvline(x, label="campaign setting", **CAMPAIGN)
    ax.annotate(text, xy=(x, 1.0), xycoords=("data", "axes fraction"), xytext=(0, 2), textcoords="offset points",
                ha="center", va="bottom", fontsize=8, color=CAMPAIGN["color"], annotation_clip=False)


def plot_failed(ax, xs, **style):
    """Runs without a value (diverged, blown up) as crosses at the bottom of the axis (see bottom_strip)."""
    if xs:
        ax.plot(xs, [BOTTOM] * len(xs), "x", ms=9, mew=2, transform=ax.get_xaxis_transform(), clip_on=False, **style)
        ax.failed_crosses = True


def pad_y(ax, below=0.0, above=0.0):
    """Extends the y axis by these fractions of its height, in its own scale (linear, log or symlog)."""
    scale = ax.yaxis.get_transform()
    lo, hi = ax.get_ylim()
    tlo, thi = scale.transform(np.array([[lo], [hi]], dtype=float)).ravel()
    new = scale.inverted().transform(np.array([[tlo - below * (thi - tlo)], [thi + above * (thi - tlo)]])).ravel()
    ax.set_ylim(float(new[0]), float(new[1]))


def bottom_strip(ax, fraction=0.1):
    """Extends the y axis downwards by `fraction` of its height, so the crosses of plot_failed sit below every
    data point; call it after the last plot on the axis."""
    if getattr(ax, "failed_crosses", False):
        pad_y(ax, below=fraction)


def percent_symlog(ax, linthresh=1.0):
    """A y axis in % that is linear within ±linthresh and logarithmic beyond, ticks written plainly."""
    ax.set_yscale("symlog", linthresh=linthresh, linscale=1.0)
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))


def campaign_settings(c, cal):
    """The settings the campaign's own runs used: calibrate.json "campaign", else what other files tell (voxel
    from rev.csv, safety = dt / critical_step of shear/summary.json, collision, τ and gradient from the
    lbm_stability choice text; the inertial number from summary.json). {voxel, tau, gradient, collision, safety,
    inertial_number, inferred: [what was inferred]}."""
    given = cal.get("campaign") if isinstance(cal.get("campaign"), dict) else {}
    s = {k: num(given.get(k)) for k in ("voxel", "tau", "gradient", "safety", "inertial_number")}
    s["collision"] = str(given["collision"]).lower() if isinstance(given.get("collision"), str) else None
    inferred = []
    if s["voxel"] is None and rev_voxel(c) is not None:
        s["voxel"] = rev_voxel(c)
        inferred.append("voxel from rev.csv")
    dt, crit = num(c.summary.get("dt")), num(c.summary.get("critical_step"))
    if s["safety"] is None and dt and crit:
        s["safety"] = dt / crit
        inferred.append("safety from shear/summary.json dt / critical_step")
    if s["inertial_number"] is None and num(c.summary.get("inertial_number")) is not None:
        s["inertial_number"] = num(c.summary.get("inertial_number"))
        inferred.append("inertial number from shear/summary.json")
    choices = cal.get("choices") if isinstance(cal.get("choices"), dict) else {}
    text = choices.get("lbm_stability") if isinstance(choices.get("lbm_stability"), str) else ""
    m = re.search(r"\b(TRT|BGK)\b at τ = ([0-9.eE+-]*[0-9]).*?gradient of ([0-9.eE+-]*[0-9])", text)
    found = []
    for key, value in (zip(("collision", "tau", "gradient"), (m.group(1).lower(), num(m.group(2)), num(m.group(3))))
                       if m else ()):
        if s[key] is None and value is not None:
            s[key] = value
            found.append(key)
    if found:
        inferred.append(f"{', '.join('τ' if k == 'tau' else k for k in found)} from the lbm_stability choice text")
    s["inferred"] = inferred
    return s


def calib_cell_text(c, cal, flow=True, whole_cell=False):
    """What the studies measured: the calibration cell (box in calibrate.json's "cell") for the voxel
    measures, its centred lbm_cube_edge cube for the LBM studies, e.g. 'the centred 2 mm cube of
    cell 1 (shear band; cell box …), flow along y'."""
    cell = cal.get("cell") if isinstance(cal.get("cell"), dict) else {}
    box = cell.get("box") if isinstance(cell.get("box"), list) and len(cell.get("box")) == 6 else None
    box = [num(v) for v in box] if box else None
    edge, axis = num(cell.get("lbm_cube_edge")), cell.get("axis")
    where, cid, zone = None, None, None
    if box and None not in box:
        where = ", ".join(f"{n} {1e3 * box[i]:.2f}–{1e3 * box[i + 3]:.2f}" for i, n in enumerate("xyz"))
        cid, zone = cell_at(c, [(box[i] + box[i + 3]) / 2 for i in range(3)])
    named = f"cell {cid} ({zone}; box {where} mm)" if cid else (f"the cell box {where} mm" if where else "the calibration cell")
    if whole_cell:
        text = f"the whole of {named}"
    else:
        text = (f"the centred {1e3 * edge:g} mm cube of {named}" if edge else f"a centred cube of {named}")
    return text + (f", flow along {axis}" if flow and isinstance(axis, str) else "")


def campaign_handle():
    return matplotlib.lines.Line2D([], [], label="campaign setting", **CAMPAIGN)


def lbm_setting(camp):
    """'TRT, τ = 1, gradient 1e-05' (the parts known)."""
    parts = [(camp["collision"] or "").upper(), f"τ = {camp['tau']:.4g}" if camp["tau"] is not None else "",
             f"gradient {camp['gradient']:.4g}" if camp["gradient"] is not None else ""]
    return ", ".join(p for p in parts if p) or "unknown"
