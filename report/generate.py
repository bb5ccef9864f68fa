#!/usr/bin/python3
"""Method-validation report of a `shearperm reproduce` campaign (the DEM shear + LBM permeability
study of "A multiscale DEM-LBM analysis on permeability evolutions inside a dilatant shear band").

Usage: /usr/bin/python3 report/generate.py OUT [--quiet]

Reads only OUT/'s files:
  required  stages.json        per stage: status, wall time, jobs run and reused
            results.json       headline numbers beside the paper's (value, paper, low, high, within)
            cells.csv          per cell, strain and axis: porosity, Euler numbers, S/V, LBM k
            upscale.csv        FEM of the band block beside the arithmetic/geometric/harmonic means
            anisotropy.csv     mean k_y/k_x per zone and strain
            block.csv          direct LBM solve of the band block (header only when block = false)
            kc.json            Kozeny-Carman fit per axis
            rev.csv            REV curves: normalized dissipation of growing centred sub-cubes
            crosschecks.json   OpenVDB, CGAL and OpenFOAM cross-checks, or skipped with the reason
            shear/history.csv  the DEM shear history ('# key: value' metadata lines)
            shear/profiles.csv height profiles over the last strain interval
            shear/fabric.csv   contact-normal rose bins (initial, band, host)
            shear/summary.json shear run summary (scene, grains, threads, strength, compaction)
            shear/band.json    the located band (bounds, centre, thickness, fabric)
  optional  cells.json         which cells form the 3 x 3 band block (else all but the host cells)
            shear/scene.json   grain size d50 and settings
            provenance.json    commit, compiler, libraries, machine, threads, date
            calibrate.json     speed against accuracy studies (the calibrate stage; format below)
            fields/*.vti       LBM velocity fields cCC_sSTRAIN_AXIS.vti (VTK ImageData, ASCII, binary or appended)

calibrate.json (written by the calibrate stage; every list present is charted and tabulated, the others read
"not run"; errors and changes are relative, the report shows them in %):
  cell            {box: [x0, y0, z0, x1, y1, z1] m, lbm_cube_edge: m, axis}: the cell the studies cut their cube from
  voxel_measures  [{voxel m, porosity, euler_26, surface_to_pore_volume 1/m, porosity_error, euler_error, sv_error}]:
                  changes against the finest voxel (whose row holds 0)
  lbm_voxel       [{voxel m, k m², k_change (against the finest voxel), steps, wall_s, status, collision, tau,
                  gradient, cube_edge m, voxels, fluid_nodes, max_mach, percolating}]
  lbm_stability   [{sweep: tau | gradient, collision: bgk | trt, tau, gradient, status: converged | not converged |
                  diverged, k, k_error (against the campaign's own solve; both absent when diverged), reason (when
                  diverged), steps, wall_s, max_mach}]
  dem_timestep    [{safety, dt s, status: stable | energy drift | blow-up, energy_error, peak_ratio, peak_strain,
                  residual_ratio, dilation, grains, steps, wall_s, peak_ratio_change, residual_ratio_change,
                  dilation_change, largest_change, within_1pct}]; a blow-up row has only safety, status, reason
  dem_stability   [{safety, status}]
  choices         {study: text}: the setting the campaign used and what it costs, written under that study's chart
  campaign        optional {voxel m, tau, gradient, collision, safety}: the campaign's settings, marked in the
                  charts; without it the voxel comes from rev.csv, the safety from shear/summary.json
                  (dt / critical_step), collision, τ and gradient from choices.lbm_stability

Optional formats this script defines (no stage writes them yet):
  provenance.json  {"commit", "compiler", "libraries": {name: version}, "machine", "threads", "date", ...}:
                   every key is shown in the header; absent keys read "unknown".

Writes OUT/report/index.html with figNN_*.png (and calib_*.png) beside it. The report is built in a
temporary folder inside OUT/ and renamed into place, so a failed run leaves no half-written report.
Prints the path of index.html on stdout. A missing or unreadable required input: one line on stderr
naming the file and the stage to rerun, exit 2, nothing written.
"""
import argparse
import base64
import datetime
import html
import json
import math
import re
import shutil
import sys
import tempfile
import traceback
from pathlib import Path

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.lines  # noqa: E402
import matplotlib.ticker  # noqa: E402

DARCY = 9.869233e-13  # m² per darcy
PAPER_LAST_STRAIN = 0.12  # the paper's band/host values are stated at 12% shear strain
STAGE_ORDER = ["shear", "band", "voxelize", "morph", "perm", "upscale", "kc", "rev", "block", "crosschecks", "calibrate", "results"]
REQUIRED = {  # file under OUT/ -> the stage that writes it
    "shear/history.csv": "shear", "shear/profiles.csv": "shear", "shear/fabric.csv": "shear",
    "shear/summary.json": "shear", "shear/band.json": "shear", "cells.csv": "perm",
    "upscale.csv": "upscale", "anisotropy.csv": "upscale", "kc.json": "kc", "rev.csv": "rev",
    "block.csv": "block", "crosschecks.json": "crosschecks", "results.json": "results", "stages.json": None,
}
ZONES = ["shear band", "upper transition", "lower transition", "host matrix"]
ZONE_COLOR = {"shear band": "tab:red", "upper transition": "tab:orange", "lower transition": "tab:blue",
              "host matrix": "tab:green"}
PAPER = dict(color="black", zorder=5)
DPI = 110


class InputProblem(Exception):
    """A required input is missing or unreadable: the one line printed before exit 2."""


class NotRun(Exception):
    """A figure or table cannot be drawn from these inputs; the reason goes into the report."""


# ---------------------------------------------------------------- numbers and tables

def num(v):
    """v as a finite float, else None (None, NaN, inf, text, lists)."""
    if isinstance(v, bool) or v is None:
        return None
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def fmt(v, digits=4):
    """A table cell: finite numbers with `digits` significant digits, '–' for anything else."""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, str):
        return html.escape(v) if v else "–"
    f = num(v)
    if f is None:
        return "–"
    if f == int(f) and abs(f) < 1e6 and isinstance(v, int):
        return str(int(f))
    if f != 0 and (abs(f) >= 1e5 or abs(f) < 1e-3):
        return f"{f:.{digits - 1}e}"
    return f"{f:.{digits}g}"


def fnan(v):
    """v as a finite float, else NaN (for plotting: matplotlib leaves NaN points out)."""
    f = num(v)
    return np.nan if f is None else f


class Table:
    """Rows of a CSV file (dicts of float or str) with its '# key: value' metadata lines."""

    def __init__(self, name, header, rows, meta):
        self.name, self.header, self.rows, self.meta = name, header, rows, meta

    def need(self, *columns):
        """Raises NotRun unless the table has rows and these columns."""
        missing = [c for c in columns if c not in self.header]
        if missing:
            raise NotRun(f"{self.name} lacks column(s) {', '.join(missing)}")
        if not self.rows:
            raise NotRun(f"{self.name} has no rows")

    def column(self, name, rows=None):
        return np.array([np.nan if num(r.get(name)) is None else num(r.get(name)) for r in (self.rows if rows is None else rows)])

    def where(self, **equal):
        return [r for r in self.rows if all(r.get(k) == v for k, v in equal.items())]

    def values(self, name):
        """The distinct values of a column, in order of appearance."""
        seen = []
        for r in self.rows:
            if r.get(name) not in seen:
                seen.append(r.get(name))
        return seen


def parse_field(text):
    try:
        return float(text)
    except ValueError:
        return text


def read_table(path, name):
    header, rows, meta = [], [], {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                key, _, value = s[1:].partition(":")
                meta[key.strip()] = parse_field(value.strip())
            elif not header:
                header = [h.strip() for h in s.split(",")]
            else:
                rows.append({h: parse_field(v.strip()) for h, v in zip(header, s.split(","))})
    return Table(name, header, rows, meta)


def skey(strain):
    """A strain rounded for grouping rows of different files."""
    return round(float(strain), 6)


# ---------------------------------------------------------------- loading OUT/

class Campaign:
    """Everything the report reads from OUT/."""

    def __init__(self, out):
        self.out = out
        self.notes = []  # observations on the inputs, listed in the report


def stage_hint(out, stage, scene):
    where = f" --from {stage}" if stage else ""
    return f"run `shearperm reproduce {scene} -o {out}{where}`"


def guess_scene(out):
    try:
        return json.loads((out / "shear/summary.json").read_text()).get("scene") or "SCENE"
    except (OSError, ValueError, AttributeError):
        return "SCENE"


def check_required(out):
    missing = [rel for rel in REQUIRED if not (out / rel).is_file()]
    if not missing:
        return
    order = {s: i for i, s in enumerate(STAGE_ORDER)}
    first = min(missing, key=lambda rel: order.get(REQUIRED[rel], -1))
    raise InputProblem(f"{out / first}: missing; {stage_hint(out, REQUIRED[first], guess_scene(out))}")


def load_json(out, rel, optional=False):
    path = out / rel
    if optional and not path.is_file():
        return None
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        if optional:
            return {"unreadable": str(e)}
        raise InputProblem(f"{path}: unreadable ({e}); {stage_hint(out, REQUIRED.get(rel), guess_scene(out))}")


def load_csv(out, rel):
    try:
        return read_table(out / rel, rel)
    except (OSError, UnicodeDecodeError) as e:
        raise InputProblem(f"{out / rel}: unreadable ({e}); {stage_hint(out, REQUIRED.get(rel), guess_scene(out))}")


def load_campaign(out):
    check_required(out)
    c = Campaign(out)
    for rel in ["stages.json", "results.json", "kc.json", "crosschecks.json", "shear/summary.json", "shear/band.json"]:
        setattr(c, Path(rel).stem, load_json(out, rel))
    for rel in ["cells.csv", "upscale.csv", "anisotropy.csv", "block.csv", "rev.csv",
                "shear/history.csv", "shear/profiles.csv", "shear/fabric.csv"]:
        setattr(c, Path(rel).stem, load_csv(out, rel))
    c.cells_json = load_json(out, "cells.json", optional=True)
    c.scene = load_json(out, "shear/scene.json", optional=True)
    c.provenance = load_json(out, "provenance.json", optional=True)
    c.calibrate = load_json(out, "calibrate.json", optional=True)
    c.fields = sorted((out / "fields").glob("*.vti")) if (out / "fields").is_dir() else []
    for name in ["stages", "results", "kc", "crosschecks", "summary", "band"]:
        if not isinstance(getattr(c, name), dict):
            raise InputProblem(f"{out / name}.json: not a JSON object; {stage_hint(out, None, guess_scene(out))}")
    return c


def paper(c, name):
    """The results.json headline entry `name` as {value, paper, low, high, within}, or None."""
    for e in c.results.get("headline", []) or []:
        if isinstance(e, dict) and e.get("name") == name:
            return e
    return None


def paper_value(c, name):
    e = paper(c, name)
    return num(e.get("paper")) if e else None


def d50_of(c):
    b = c.band
    t, td = num(b.get("thickness")), num(b.get("thickness_d50"))
    if t and td:
        return t / td
    try:
        return num(c.scene["packing"]["d50"])
    except (TypeError, KeyError):
        return None


def strains_of(c):
    return sorted({skey(r["strain"]) for r in c.cells.rows if num(r.get("strain")) is not None})


def axes_of(c):
    return [a for a in c.cells.values("axis") if isinstance(a, str)]


def morph_rows(c):
    """One cells.csv row per cell and strain (the morphology does not depend on the axis)."""
    axes = axes_of(c)
    return c.cells.where(axis=axes[0]) if axes else c.cells.rows


# ---------------------------------------------------------------- drawing helpers

def new_fig(nrows, ncols, width, height, **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), constrained_layout=True, squeeze=False, **kw)
    return fig, axes


def pct(values):
    return np.asarray(values, dtype=float) * 100.0


def strain_axis(ax, label="shear strain γ (%)"):
    ax.set_xlabel(label)
    ax.grid(alpha=0.3)


def paper_level(ax, entry, scale=1.0, label="paper", transform=None):
    """The paper's value as a dashed horizontal line with its tolerance band shaded."""
    if not entry or num(entry.get("paper")) is None:
        return
    f = transform or (lambda v: v * scale)
    ax.axhline(f(num(entry["paper"])), ls="--", lw=1.2, label=label, **PAPER)
    lo, hi = num(entry.get("low")), num(entry.get("high"))
    if lo is not None and hi is not None:
        ax.axhspan(f(lo), f(hi), color="black", alpha=0.07, lw=0)


def paper_point(ax, x, entry, label="paper", scale=1.0, xerr=None, transform=None, marker="*", tag=None):
    """The paper's value at strain x (%) with its tolerance as a y error bar (`tag`: a word written beside it)."""
    if not entry or num(entry.get("paper")) is None:
        return
    f = transform or (lambda v: v * scale)
    y = f(num(entry["paper"]))
    lo, hi = num(entry.get("low")), num(entry.get("high"))
    yerr = None if lo is None or hi is None else [[max(y - f(lo), 0)], [max(f(hi) - y, 0)]]
    ax.errorbar([x], [y], yerr=yerr, xerr=xerr, fmt=marker, ms=12 if marker == "*" else 8, capsize=4, label=label, **PAPER)
    if tag:
        ax.annotate(tag, (x, y), xytext=(-8, 0), textcoords="offset points", ha="right", va="center", fontsize=8,
                    bbox=dict(facecolor="white", alpha=0.75, lw=0, pad=1))


def finite_xy(x, y):
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    return x[ok], y[ok]


def zone_stats(table, rows, quantity, strains):
    """Per zone: (strains %, mean, min, max) of a quantity over the zone's cells at each strain."""
    out = {}
    for zone in ZONES:
        means, lows, highs, xs = [], [], [], []
        for s in strains:
            v = table.column(quantity, [r for r in rows if r.get("zone") == zone and skey(r["strain"]) == s])
            v = v[np.isfinite(v)]
            if v.size:
                xs.append(s * 100), means.append(v.mean()), lows.append(v.min()), highs.append(v.max())
        if xs:
            out[zone] = tuple(np.array(a) for a in (xs, means, lows, highs))
    return out


def draw_zone_stats(ax, stats, scale=1.0, step=0.0):
    """Mean per zone with min/max whiskers, zones offset by `step` % of strain so whiskers do not overlap."""
    for i, (zone, (x, m, lo, hi)) in enumerate(stats.items()):
        dx = (i - 1.5) * step
        ax.errorbar(x + dx, m * scale, yerr=[(m - lo) * scale, (hi - m) * scale], fmt="o-", ms=4, capsize=3,
                    color=ZONE_COLOR.get(zone), label=zone)


def block_cell_ids(c):
    """The cells of the 3 x 3 band block: from cells.json, else every cell outside the host matrix."""
    cells = c.cells_json.get("cells") if isinstance(c.cells_json, dict) else None
    if isinstance(cells, list):
        ids = {num(e.get("id")) for e in cells if isinstance(e, dict) and list(e.get("block", [-1]))[:1] != [-1]}
        ids.discard(None)
        if ids:
            return ids
    return {num(r["cell"]) for r in c.cells.rows if r.get("zone") != "host matrix"}


def kc_factor(phi):
    phi = np.asarray(phi, dtype=float)
    return phi ** 3 / (1.0 - phi) ** 2


# ---------------------------------------------------------------- DEM figures

def draw_fig03_strength(c):
    h = c.history
    h.need("strain", "stress_ratio", "friction_angle_deg")
    g = pct(h.column("strain"))
    fig, ax = new_fig(1, 2, 11, 4.2)
    a1, a2 = ax[0]
    a1.plot(g, h.column("stress_ratio"), color="tab:blue", label="this run")
    a2.plot(g, h.column("friction_angle_deg"), color="tab:blue", label="this run")
    peak, ps, res = paper(c, "peak_friction_angle_deg"), paper(c, "peak_strain"), paper(c, "residual_friction_angle_deg")
    tan = (lambda v: math.tan(math.radians(v)))
    x_peak = 100 * num(ps["paper"]) if ps and num(ps.get("paper")) is not None else None
    xerr = None
    if x_peak is not None and num(ps.get("low")) is not None and num(ps.get("high")) is not None:
        xerr = [[x_peak - 100 * ps["low"]], [100 * ps["high"] - x_peak]]
    if x_peak is not None:
        paper_point(a2, x_peak, peak, label="paper peak (±tolerance)", xerr=xerr)
        paper_point(a1, x_peak, peak, label="paper peak, tan φ", xerr=xerr, transform=tan)
    paper_level(a2, res, label="paper residual")
    paper_level(a1, res, label="paper residual, tan φ", transform=tan)
    mark_run_peak(c, a1, a2)
    a1.set_ylabel("stress ratio τ_xy / σ_yy (–)")
    a2.set_ylabel("mobilised friction angle φ (°)")
    for a in (a1, a2):
        strain_axis(a)
        a.legend(fontsize=8, loc="lower right")
    return fig, ("Stress ratio (left) and mobilised friction angle φ = atan(τ/σ) (right) against shear strain. "
                 "Stars: the paper's peak, 33.6° at 4.4%, with the tolerance box of results.json; dashed: the paper's "
                 "residual angle 22.2° with its tolerance band (on the left as tan φ). Open circle: this run's peak.")


def mark_run_peak(c, a1, a2):
    s = c.summary.get("strength") if isinstance(c.summary.get("strength"), dict) else {}
    x, ang = num(s.get("peak_strain")), num(s.get("peak_friction_angle_deg"))
    if x is None or ang is None:
        return
    a2.plot([100 * x], [ang], "o", mfc="none", mec="tab:red", ms=10, label="this run's peak")
    a1.plot([100 * x], [math.tan(math.radians(ang))], "o", mfc="none", mec="tab:red", ms=10, label="this run's peak")


def draw_fig04_mean_stress(c):
    h = c.history
    h.need("strain", "mean_stress")
    g = pct(h.column("strain"))
    fig, ax = new_fig(1, 1, 7, 4.2)
    a = ax[0][0]
    a.plot(g, h.column("mean_stress") / 1e3, color="tab:blue", lw=2, label="mean stress p")
    for col, style in (("sigma_xx", ":"), ("sigma_yy", "--"), ("sigma_zz", "-.")):
        if col in h.header:
            a.plot(g, h.column(col) / 1e3, ls=style, lw=1, color="grey", label=col.replace("sigma_", "σ_"))
    target = num(h.meta.get("vertical_stress"))
    if target is not None:
        a.axhline(target / 1e3, color="tab:purple", lw=1, ls="--", label=f"servo σ_yy target {target / 1e3:.0f} kPa")
    pm = num(((c.summary.get("compaction") or {}).get("paper") or {}).get("mean_stress"))
    if pm is not None:
        a.plot([0], [pm / 1e3], "*", ms=12, label=f"paper: isotropic compaction {pm / 1e3:.0f} kPa", **PAPER)
    a.set_ylabel("stress (kPa)")
    strain_axis(a)
    a.legend(fontsize=8)
    return fig, ("Mean stress p = (σ_xx + σ_yy + σ_zz)/3 (thick) and the normal stresses against shear strain, with the "
                 "vertical stress the servo holds and the paper's compaction stress (star at 0%).")


def history_pair(c, left, right, paper_name, paper_label):
    """Two history columns against strain side by side: `left` and `right` are (column, y label,
    scale); the paper's value of `paper_name` (results.json) is drawn at 0% on the left panel."""
    h = c.history
    h.need("strain", left[0], right[0])
    g = pct(h.column("strain"))
    fig, ax = new_fig(1, 2, 11, 4.2)
    for a, (column, ylabel, scale) in zip(ax[0], (left, right)):
        a.plot(g, np.asarray(h.column(column), dtype=float) * scale, color="tab:blue", label="this run")
        a.set_ylabel(ylabel)
    paper_point(ax[0][0], 0.0, paper(c, paper_name), label=paper_label)
    for a in ax[0]:
        strain_axis(a)
        a.legend(fontsize=8)
    return fig, ax[0]


def draw_fig05_porosity_dilation(c):
    fig, (_, a2) = history_pair(c, ("porosity", "porosity φ (–)", 1.0), ("volumetric_strain", "volumetric strain ε_v (%, dilation > 0)", 100.0),
                                "compacted_porosity", "paper after compaction (±tolerance)")
    a2.axhline(0, color="grey", lw=0.8)
    return fig, ("Porosity of the whole sample (left) and volumetric strain (right, positive = dilation) against shear "
                 "strain. Star: the paper's compacted porosity 0.337 at the start of shear; the paper gives no "
                 "whole-sample porosity or dilation value during shear to draw.")


def draw_fig06_coordination_sliding(c):
    fig, _ = history_pair(c, ("coordination", "coordination number Z (contacts per grain, –)", 1.0), ("sliding_fraction", "sliding contacts (% of contacts)", 100.0),
                          "compacted_coordination", "paper after compaction (±tolerance)")
    return fig, ("Coordination number (left) and the fraction of contacts at the Coulomb limit (right) against shear "
                 "strain. Star: the paper's coordination 5.52 after compaction.")


PROFILE_PANELS = [  # (columns, x label, scale)
    (["porosity"], "porosity φ (–)", 1.0),
    (["void_ratio"], "void ratio e (–)", 1.0),
    (["strain_increment"], "shear strain increment Δγ (%)", 100.0),
    (["rotation_increment"], "grain rotation increment Δθ_z (rad)", 1.0),
    (["horizontal_stress", "vertical_stress_eq3"], "stress (kPa)", 1e-3),
    (["horizontal_stress_ratio"], "σ_xx / reference stress (–)", 1.0),
]


def profile_panels(p):
    """PROFILE_PANELS present in profiles.csv, then one panel per column this script does not know."""
    known = {col for cols, _, _ in PROFILE_PANELS for col in cols} | {"y"}
    panels = [([col for col in cols if col in p.header], label, scale) for cols, label, scale in PROFILE_PANELS]
    panels = [pl for pl in panels if pl[0]]
    panels += [([col], f"{col} (units as written)", 1.0) for col in p.header if col not in known]
    return panels


def mark_band(ax, c, mm):
    b = c.band
    lo, hi, centre = num(b.get("lower")), num(b.get("upper")), num(b.get("centre"))
    if lo is not None and hi is not None:
        ax.axhspan(lo * mm, hi * mm, color="tab:red", alpha=0.12, lw=0, label="located band")
    if centre is not None:
        ax.axhline(centre * mm, color="tab:red", ls="--", lw=1, label="band centre")
    faces = b.get("platen_faces")
    if isinstance(faces, list) and len(faces) == 2 and all(num(f) is not None for f in faces):
        ax.axhline(faces[0] * mm, color="grey", lw=2, label="platen faces")
        ax.axhline(faces[1] * mm, color="grey", lw=2)
        f = num((b.get("paper") or {}).get("centre_height_fraction")) if isinstance(b.get("paper"), dict) else None
        if f is not None:
            ax.axhline((faces[0] + f * (faces[1] - faces[0])) * mm, ls="-.", lw=1,
                       label=f"paper band centre ({f:g} of the height)", **PAPER)


def mark_paper_thickness(ax, c, mm):
    centre, d50, th = num(c.band.get("centre")), d50_of(c), paper(c, "band_thickness_d50")
    if centre is None or d50 is None or not th:
        return
    lo, hi = num(th.get("low")), num(th.get("high"))
    if lo is None or hi is None:
        return
    for k, t in enumerate((lo, hi)):
        for sign in (-1, 1):
            ax.axhline((centre + sign * t * d50 / 2) * mm, color="tab:purple", ls=(0, (2, 2)), lw=1.2,
                       label=f"paper thickness {lo:g}–{hi:g} D50" if k == 0 and sign < 0 else None)


def draw_fig08_profiles(c):
    p = c.profiles
    p.need("y")
    panels = profile_panels(p)
    if not panels:
        raise NotRun("profiles.csv holds no profile column besides y")
    ncols = min(3, len(panels))
    nrows = math.ceil(len(panels) / ncols)
    fig, ax = new_fig(nrows, ncols, 4 * ncols, 4.3 * nrows, sharey=True)
    mm = 1e3
    y = p.column("y") * mm
    for a, (cols, label, scale) in zip(ax.flat, panels):
        for col, style in zip(cols, ("o-", "s--")):
            a.plot(p.column(col) * scale, y, style, ms=3, label=col.replace("_", " ") if len(cols) > 1 else None)
        if len(cols) > 1:
            a.legend(fontsize=7, loc="upper right")
        mark_band(a, c, mm)
        if "strain_increment" in cols:
            mark_paper_thickness(a, c, mm)
        if "porosity" in cols:
            mark_paper_porosity(a, c)
        a.set_xlabel(label)
        a.grid(alpha=0.3)
    handles, labels = unique_legend(list(ax.flat)[:len(panels)], skip=("horizontal stress", "vertical stress eq3"))
    fig.legend(handles, labels, loc="upper center", ncol=min(5, len(labels)), fontsize=8, bbox_to_anchor=(0.5, -0.01))
    for a in ax[:, 0]:
        a.set_ylabel("height y (mm)")
    for a in list(ax.flat)[len(panels):]:
        a.set_visible(False)
    return fig, profile_caption(c)


def mark_paper_porosity(ax, c):
    for name, style, label in (("porosity_band_cells", "--", "paper band, 12%"), ("porosity_host_cells", ":", "paper host, 12%")):
        v = paper_value(c, name)
        if v is not None:
            ax.axvline(v, ls=style, lw=1.2, label=label, **PAPER)


def profile_caption(c):
    m = c.profiles.meta
    s0, s1 = num(m.get("strain_from")), num(m.get("strain_to"))
    span = f" over the strain interval {100 * s0:.1f}–{100 * s1:.1f}%" if s0 is not None and s1 is not None else ""
    t = num(c.band.get("thickness_d50"))
    located = f" The located band is {t:.1f} D50 thick." if t is not None else ""
    return (f"Height profiles{span}: every column of shear/profiles.csv against the height y. Shaded: the band "
            f"located in band.json, dashed red its centre, grey the platens' inner faces.{located} Purple dashes "
            "(strain increment): the paper's thickness of 13–16 D50 about the located centre; black lines (porosity): "
            "the paper's band ≈0.40 and host ≈0.342 at 12%; dash-dot: the paper's band centre height (band.json "
            "paper.centre_height_fraction, measured from the bottom platen face).")


def draw_fig09_fabric_rose(c):
    f = c.fabric
    f.need("angle_lo_deg", "angle_hi_deg")
    sets = [s for s in ("initial", "band", "host") if s in f.header]
    if not sets:
        raise NotRun("fabric.csv holds none of the columns initial, band, host")
    lo, hi = np.radians(f.column("angle_lo_deg")), np.radians(f.column("angle_hi_deg"))
    ok = np.isfinite(lo) & np.isfinite(hi)
    if not ok.any():
        raise NotRun("fabric.csv has no bin with finite angles")
    lo, hi = lo[ok], hi[ok]
    fig, ax = new_fig(1, len(sets), 4.2 * len(sets), 4.6, subplot_kw={"projection": "polar"})
    rmax = np.nanmax([np.nanmax(f.column(s)) for s in sets]) * 1.1
    fab = c.band.get("fabric") if isinstance(c.band.get("fabric"), dict) else {}
    for a, s in zip(ax[0], sets):
        v = np.nan_to_num(f.column(s))[ok]
        theta = np.concatenate([(lo + hi) / 2, (lo + hi) / 2 + np.pi])
        a.bar(theta, np.concatenate([v, v]), width=np.concatenate([hi - lo, hi - lo]), color=ZONE_COLOR.get(
            {"band": "shear band", "host": "host matrix"}.get(s, ""), "tab:grey"), alpha=0.7, edgecolor="k", lw=0.4)
        mark_directions(a, fab.get(s) if isinstance(fab.get(s), dict) else {}, rmax)
        a.set_ylim(0, rmax)
        a.set_title(rose_title(s, fab.get(s)), fontsize=9)
        a.tick_params(labelsize=7)
        a.set_rlabel_position(67.5)
    fig.supxlabel("contact-normal angle θ from the shear direction x (°); radius: fraction of contacts per bin (–)", fontsize=9)
    handles, labels = unique_legend(ax[0])
    fig.legend(handles, labels, loc="upper center", ncol=2, fontsize=8, bbox_to_anchor=(0.5, -0.01))
    strain = num(f.meta.get("strain"))
    when = f" at {100 * strain:.1f}% strain" if strain is not None else ""
    return fig, (f"Rose diagrams of contact-normal orientation in the x–y shear plane: the initial packing and the band "
                 f"and host contacts{when} (radius: fraction of contacts per bin, –; bins mirrored through 180°). "
                 "Lines: the fabric's and the stress's major directions from band.json. The paper gives the roses "
                 "only as pictures, no values to draw.")


def mark_directions(ax, fab, rmax):
    for key, style, label in (("fabric_major_direction_deg", "-", "fabric major direction"),
                              ("stress_major_direction_deg", "--", "stress major direction")):
        d = num(fab.get(key))
        if d is not None:
            t = math.radians(d)
            ax.plot([t, t + math.pi], [rmax, rmax], alpha=0)
            ax.plot([t, t], [0, rmax], style, color="black", lw=1.3, label=label)
            ax.plot([t + math.pi, t + math.pi], [0, rmax], style, color="black", lw=1.3)


def rose_title(name, fab):
    fab = fab if isinstance(fab, dict) else {}
    parts = [name]
    if num(fab.get("contacts")) is not None:
        parts.append(f"{int(fab['contacts'])} contacts")
    if num(fab.get("fabric_anisotropy")) is not None:
        parts.append(f"anisotropy {fab['fabric_anisotropy']:.3f}")
    return ", ".join(parts)


# ---------------------------------------------------------------- unit-cell figures

def draw_fig11_rev(c):
    r = c.rev
    r.need("cell", "zone", "strain", "edge_m", "normalized_dissipation")
    groups = []
    for row in r.rows:
        g = (row["cell"], row["zone"], row.get("axis", ""))
        if g not in groups:
            groups.append(g)
    if not groups:
        raise NotRun("rev.csv has no rows")
    fig, ax = new_fig(1, len(groups), 5.2 * len(groups), 4.2, sharey=True)
    for a, (cell, zone, axis) in zip(ax[0], groups):
        rows = [x for x in r.rows if (x["cell"], x["zone"], x.get("axis", "")) == (cell, zone, axis)]
        strains = sorted({skey(x["strain"]) for x in rows})
        cmap = plt.get_cmap("viridis")
        for i, s in enumerate(strains):
            sub = [x for x in rows if skey(x["strain"]) == s]
            xs, ys = finite_xy(r.column("edge_m", sub) * 1e3, r.column("normalized_dissipation", sub))
            a.plot(xs, ys, "o-", ms=4, color=cmap(i / max(1, len(strains) - 1)), label=f"γ = {100 * s:g}%")
        a.axhline(1.0, color="grey", lw=0.8, ls="--")
        a.set_title(f"cell {int(cell)} ({zone}), flow along {axis}", fontsize=9)
        a.set_xlabel("sub-cube edge (mm)")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
        add_edge_fraction_axis(a, r, rows)
    ax[0][0].set_ylabel("normalized dissipation ⟨2ε:ε⟩_sub / ⟨2ε:ε⟩_cell (–)")
    return fig, ("REV test: mean viscous dissipation of growing centred sub-cubes over the whole cell's, per cell and "
                 "strain (top axis: edge as a fraction of the cell edge). A representative volume shows the curve "
                 "settling near 1 before the full edge. The paper shows the same curves without tabulated values.")


def add_edge_fraction_axis(ax, r, rows):
    if "edge_fraction" not in r.header:
        return
    e, fr = finite_xy(r.column("edge_m", rows), r.column("edge_fraction", rows))
    ok = fr > 0
    if not ok.any():
        return
    cell_mm = float(np.median(e[ok] / fr[ok])) * 1e3
    top = ax.secondary_xaxis("top", functions=(lambda x: x / cell_mm, lambda f: f * cell_mm))
    top.set_xlabel("edge / cell edge (–)", fontsize=8)


MORPH_PANELS = [  # (column, y label, scale)
    ("porosity", "porosity φ (–)", 1.0),
    ("euler_26", "Euler number χ of the pores, 26-connected (–)", 1.0),
    ("euler_6", "Euler number χ of the pores, 6-connected (–)", 1.0),
    ("surface_to_pore_volume", "surface / pore volume S/V_p (1/mm)", 1e-3),
]
# the paper's Fig. 12 text: Euler numbers of the pore space "from around -500 to -250" over all cells; S/V of the
# host matrix 11.5 to 12 mm⁻¹, flat over strain; S/V of the band from about 12.5 mm⁻¹ at 0% to 10 mm⁻¹ at 12%
PAPER_EULER = (-500.0, -250.0)
PAPER_SV_HOST = (11.5e3, 12.0e3)  # 1/m
PAPER_SV_BAND = ((0.0, 12.5e3), (100 * PAPER_LAST_STRAIN, 10.0e3))  # (strain %, 1/m) at both ends


def paper_morphology(ax, col, scale):
    """The paper's Euler band and S/V values on the Fig. 12 panel of column `col` (drawn in the panel's units)."""
    if col == "euler_26":
        ax.axhspan(PAPER_EULER[0] * scale, PAPER_EULER[1] * scale, color="black", alpha=0.08, lw=0, zorder=0,
                   label=f"paper: around {PAPER_EULER[0]:g} to {PAPER_EULER[1]:g}".replace("-", "−"))
    elif col == "surface_to_pore_volume":
        lo, hi = (v * scale for v in PAPER_SV_HOST)
        ax.axhspan(lo, hi, color=ZONE_COLOR["host matrix"], alpha=0.15, lw=0, zorder=0,
                   label=f"paper host matrix: S/V ≈ {PAPER_SV_HOST[0] / 1e3:g}–{PAPER_SV_HOST[1] / 1e3:g} mm⁻¹")
        (x0, y0), (x1, y1) = PAPER_SV_BAND
        ax.plot([x0, x1], [y0 * scale, y1 * scale], ls="--", lw=1.5, marker="*", ms=9,
                label=f"paper shear band: S/V ≈ {y0 / 1e3:g} → {y1 / 1e3:g} mm⁻¹ ({x0:g}–{x1:g}%)", **PAPER)


def draw_fig12_cell_measures(c):
    t = c.cells
    t.need("zone", "strain", "axis", "k_darcy")
    strains, axes = strains_of(c), axes_of(c)
    morph = [(col, label, scale) for col, label, scale in MORPH_PANELS if col in t.header]
    n = len(morph) + len(axes) + 1
    ncols = 4
    fig, ax = new_fig(math.ceil(n / ncols), ncols, 16, 3.9 * math.ceil(n / ncols))
    panels = list(ax.flat)
    step = zone_step(strains)
    for a, (col, label, scale) in zip(panels, morph):
        draw_zone_stats(a, zone_stats(t, morph_rows(c), col, strains), scale, step)
        paper_morphology(a, col, scale)
        a.set_ylabel(label)
        if col == "porosity":
            for name, zone, marker in (("porosity_band_cells", "band", "*"), ("porosity_host_cells", "host", "D")):
                paper_point(a, 100 * PAPER_LAST_STRAIN, paper(c, name), label=f"paper {zone} cells, 12%",
                            marker=marker, tag=f"paper {zone}")
    for a, axis in zip(panels[len(morph):], axes):
        draw_zone_stats(a, zone_stats(t, t.where(axis=axis), "k_darcy", strains), 1.0, step)
        a.set_ylabel(f"k_{axis} (darcy; 1 D = 9.87e-13 m²)")
    draw_band_over_host(panels[len(morph) + len(axes)], c, strains)
    right = 100 * max(strains[-1] if strains else 0.0, PAPER_LAST_STRAIN) + 0.6
    for a in panels[:n]:
        strain_axis(a)
        a.set_xlim(-0.6, right)
    for a in panels[n:]:
        a.set_visible(False)
    handles, labels = unique_legend(panels[:n])
    fig.legend(handles, labels, loc="lower center", ncol=min(6, len(labels)), fontsize=8, bbox_to_anchor=(0.5, -0.06))
    return fig, ("Morphology and LBM permeability of the unit cells against shear strain, grouped by zone: the mean "
                 "of the zone's cells with min/max whiskers (zones offset slightly in strain for legibility). Last "
                 "panel: mean k_y of the band cells over the host cells'. Black markers: the paper's band porosity ≈0.40, "
                 "host ≈0.342 and k band/host along y of 2–2.5, all at 12% strain. Grey band (26-connected Euler "
                 "panel): the paper's Euler numbers of the pore space, around −500 to −250 over all cells (the paper "
                 "does not say which connectivity). S/V panel, in mm⁻¹: green band, the paper's host matrix "
                 "S/V ≈ 11.5–12 mm⁻¹, flat over strain; dashed, its band S/V falling from about 12.5 mm⁻¹ at 0% to "
                 "10 mm⁻¹ at 12%. The paper's values are read off its text on Fig. 12 (cells of its own size and "
                 "voxel).")


def zone_step(strains):
    """The strain offset (%) between zones' markers: a small fraction of the strain range."""
    return 0.06 * max(1.0, 100 * (strains[-1] - strains[0]) / 4) if strains else 0.0


def draw_band_over_host(ax, c, strains):
    t = c.cells
    axis = "y" if "y" in axes_of(c) else (axes_of(c) or ["?"])[0]
    xs, ratio = [], []
    for s in strains:
        rows = [r for r in t.where(axis=axis) if skey(r["strain"]) == s]
        band = t.column("k", [r for r in rows if r.get("zone") == "shear band"])
        host = t.column("k", [r for r in rows if r.get("zone") == "host matrix"])
        band, host = band[np.isfinite(band)], host[np.isfinite(host)]
        if band.size and host.size and host.mean() > 0:
            xs.append(100 * s), ratio.append(band.mean() / host.mean())
    ax.plot(xs, ratio, "o-", color="tab:purple", label=f"this run, k_{axis} band / host")
    ax.axhline(1.0, color="grey", lw=0.8)
    if axis == "y":
        paper_point(ax, 100 * PAPER_LAST_STRAIN, paper(c, "k_band_over_host_y"), label="paper k_y band/host, 12%",
                    marker="s")
    ax.set_ylabel(f"k_{axis} band / k_{axis} host (–)")


def unique_legend(axes, skip=()):
    handles, labels = [], []
    for a in axes:
        for h, lab in zip(*a.get_legend_handles_labels()):
            if lab not in labels and lab not in skip:
                handles.append(h), labels.append(lab)
    return handles, labels


def draw_fig14_kozeny_carman(c):
    t = c.cells
    t.need("porosity", "k_darcy", "axis", "zone")
    axes = [a for a in axes_of(c) if isinstance(c.kc.get(a), dict)]
    if not axes:
        raise NotRun("kc.json holds no fit for the axes of cells.csv")
    fig, ax = new_fig(1, len(axes), 6 * len(axes), 4.6, sharey=True)
    for a, axis in zip(ax[0], axes):
        draw_kc_axis(a, c, axis)
    ax[0][0].set_ylabel("k (darcy; 1 D = 9.87e-13 m²)")
    return fig, ("Kozeny-Carman: LBM permeability of every cell and strain against its porosity, per flow axis, "
                 "with the least-squares k = k0 φ³/(1−φ)² and its 95% band (kc.json); crosses: cells whose LBM solve "
                 "did not converge. Black dashed: the paper's fit along y, k0 = 5231 D (95% 5122–5340 D), "
                 "R² 0.939, d = √(180 k0) = 0.964 mm.")


def draw_kc_axis(a, c, axis):
    t, fit = c.cells, c.kc[axis]
    rows = t.where(axis=axis)
    phi_all = t.column("porosity", rows)
    for zone in ZONES:
        zr = [r for r in rows if r.get("zone") == zone]
        conv = t.column("converged", zr) if "converged" in t.header else np.ones(len(zr))
        x, y = t.column("porosity", zr), t.column("k_darcy", zr)
        a.plot(x[conv != 0], y[conv != 0], "o", ms=5, color=ZONE_COLOR[zone], label=zone)
        if (conv == 0).any():
            a.plot(x[conv == 0], y[conv == 0], "x", ms=7, color=ZONE_COLOR[zone])
    phi_ok = phi_all[np.isfinite(phi_all)]
    if not phi_ok.size:
        return
    grid = np.linspace(max(0.01, phi_ok.min() - 0.015), min(0.99, phi_ok.max() + 0.015), 100)
    f = kc_factor(grid)
    k0 = num(fit.get("k0_darcy"))
    ci = fit.get("ci95_darcy") if isinstance(fit.get("ci95_darcy"), list) else [None, None]
    if k0 is not None:
        a.plot(grid, k0 * f, "-", color="tab:purple", label=f"fit k0 = {k0:.0f} D, R² {fmt(fit.get('r2'), 3)}, "
                                                            f"d = {1e3 * (num(fit.get('d')) or float('nan')):.3f} mm")
    if len(ci) == 2 and num(ci[0]) is not None and num(ci[1]) is not None:
        a.fill_between(grid, ci[0] * f, ci[1] * f, color="tab:purple", alpha=0.2, lw=0, label="fit 95% band")
    if axis == "y":
        draw_paper_kc(a, c, grid, f)
    a.set_xlabel("porosity φ (–)")
    a.set_title(f"flow along {axis}", fontsize=10)
    a.grid(alpha=0.3)
    a.legend(fontsize=7)


def draw_paper_kc(a, c, grid, f):
    e = paper(c, "kc_k0_darcy")
    if not e or num(e.get("paper")) is None:
        return
    a.plot(grid, e["paper"] * f, "--", lw=1.2, label=f"paper k0 = {e['paper']:g} D", **PAPER)
    if num(e.get("low")) is not None and num(e.get("high")) is not None:
        a.fill_between(grid, e["low"] * f, e["high"] * f, color="black", alpha=0.1, lw=0, label="paper 95% band")


UPSCALE_LINES = [  # (column, label, style)
    ("k_fem", "FEM of the 3×3 block", dict(color="black", lw=2.2, marker="o")),
    ("k_arithmetic", "arithmetic mean", dict(color="tab:blue", ls="--", marker="^")),
    ("k_geometric", "geometric mean", dict(color="tab:green", ls="--", marker="s")),
    ("k_harmonic", "harmonic mean", dict(color="tab:orange", ls="--", marker="v")),
]


def draw_fig15_upscaling(c):
    u = c.upscale
    u.need("strain", "axis", "k_fem")
    axes = [a for a in u.values("axis") if isinstance(a, str)]
    if not axes:
        raise NotRun("upscale.csv has no rows")
    fig, ax = new_fig(2, len(axes), 6.2 * len(axes), 7.4, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    for j, axis in enumerate(axes):
        lines = upscale_lines(c, axis)
        fem = dict(zip(*lines["FEM of the 3×3 block"][:2])) if "FEM of the 3×3 block" in lines else {}
        for label, (x, k, style) in lines.items():
            ax[0][j].plot(x, k / DARCY, label=label, ms=5, **style)
            ratio = [kk / fem[xx] if fem.get(xx) else np.nan for xx, kk in zip(x, k)]
            ax[1][j].plot(x, ratio, ms=5, **style)
        ax[0][j].set_title(f"flow along {axis}", fontsize=10)
        ax[0][j].set_ylabel(f"k_{axis} (darcy)")
        ax[1][j].set_ylabel("k / k_FEM (–)")
        ax[1][j].axhline(1.0, color="grey", lw=0.8)
        strain_axis(ax[1][j])
        ax[0][j].grid(alpha=0.3)
    ax[0][0].legend(fontsize=7)
    note_closest(fig, c)
    block = ("the direct LBM solve of the whole block (block.csv)" if c.block.rows else
             "no direct LBM solve of the block (block.csv is empty: block = false)")
    return fig, ("Upscaled permeability of the 3×3 band block against strain: FEM of the cells' k (upscale.csv) beside "
                 f"the arithmetic, geometric and harmonic means, {block} and Kozeny-Carman at the mean porosity of the block's cells (kc.json's k0 of that axis). "
                 "Bottom: each over the FEM. The paper finds the FEM closest to the geometric average; the counts "
                 "of this run are written below the panels.")


def upscale_lines(c, axis):
    """label -> (strains %, k m², style) for the lines of Fig. 15 along one axis."""
    u, lines = c.upscale, {}
    rows = sorted(u.where(axis=axis), key=lambda r: num(r["strain"]) or 0)
    for col, label, style in UPSCALE_LINES:
        if col in u.header:
            lines[label] = (*finite_xy(pct(u.column("strain", rows)), u.column(col, rows)), style)
    b = c.block
    if {"strain", "axis", "k_block"} <= set(b.header) and b.where(axis=axis):
        br = sorted(b.where(axis=axis), key=lambda r: num(r["strain"]) or 0)
        lines["direct LBM of the block"] = (*finite_xy(pct(b.column("strain", br)), b.column("k_block", br)),
                                            dict(color="tab:red", lw=1.5, marker="D"))
    kc = kc_block_line(c, axis)
    if kc:
        lines["Kozeny-Carman at the block's mean φ"] = (*kc, dict(color="tab:purple", ls=":", marker="x"))
    return {k: v for k, v in lines.items() if len(v[0])}


def kc_block_line(c, axis):
    fit = c.kc.get(axis) if isinstance(c.kc.get(axis), dict) else {}
    k0 = num(fit.get("k0"))
    if k0 is None or "porosity" not in c.cells.header:
        return None
    ids, xs, ks = block_cell_ids(c), [], []
    for s in strains_of(c):
        phi = c.cells.column("porosity", [r for r in morph_rows(c) if skey(r["strain"]) == s and num(r["cell"]) in ids])
        phi = phi[np.isfinite(phi)]
        if phi.size:
            xs.append(100 * s), ks.append(k0 * float(kc_factor(phi.mean())))
    return np.array(xs), np.array(ks)


def note_closest(fig, c):
    lines = []
    for key, what in (("closest_average_to_fem", "FEM"), ("closest_average_to_block", "block LBM")):
        e = c.results.get(key)
        if isinstance(e, dict) and isinstance(e.get("counts"), dict):
            counts = ", ".join(f"{k[:4]}. {v}" for k, v in e["counts"].items())
            lines.append(f"closest to {what}: {counts} (paper: {e.get('paper', '–')})")
    if lines:
        fig.text(0.5, -0.01, "   |   ".join(lines), ha="center", va="top", fontsize=8)


def draw_fig16_anisotropy(c):
    an = c.anisotropy
    an.need("strain", "zone", "anisotropy_mean")
    fig, ax = new_fig(1, 1, 7, 4.4)
    a = ax[0][0]
    ranges, step = per_cell_anisotropy(c), zone_step(strains_of(c))
    for i, zone in enumerate(ZONES):
        rows = sorted(an.where(zone=zone), key=lambda r: num(r["strain"]) or 0)
        if not rows:
            continue
        x, y = finite_xy(pct(an.column("strain", rows)), an.column("anisotropy_mean", rows))
        a.plot(x + (i - 1.5) * step, y, "o-", color=ZONE_COLOR[zone], label=zone)
        if zone in ranges:
            rx, lo, hi = ranges[zone]
            a.vlines(rx + (i - 1.5) * step, lo, hi, color=ZONE_COLOR[zone], alpha=0.45, lw=3)
    a.axhline(1.0, color="grey", lw=0.8, ls="--", label="isotropic")
    a.set_ylabel("anisotropy k_y / k_x (–)")
    strain_axis(a)
    a.legend(fontsize=8)
    return fig, ("Permeability anisotropy k_y/k_x (flow normal to the band over flow along it) per zone against "
                 "strain: the zone's mean (anisotropy.csv) with the range over its cells (cells.csv). No paper value "
                 "is drawn: results.json states none for the anisotropy.")


def per_cell_anisotropy(c):
    t, out = c.cells, {}
    if not {"x", "y"} <= set(axes_of(c)):
        return out
    ky = {(r["cell"], skey(r["strain"])): num(r.get("k")) for r in t.where(axis="y")}
    kx = {(r["cell"], skey(r["strain"])): num(r.get("k")) for r in t.where(axis="x")}
    zone = {r["cell"]: r.get("zone") for r in t.rows}
    for z in ZONES:
        xs, lo, hi = [], [], []
        for s in strains_of(c):
            v = [ky[k] / kx[k] for k in ky if k[1] == s and zone.get(k[0]) == z and ky[k] and kx.get(k)]
            if v:
                xs.append(100 * s), lo.append(min(v)), hi.append(max(v))
        if xs:
            out[z] = (np.array(xs), np.array(lo), np.array(hi))
    return out


# ---------------------------------------------------------------- Fig. 13: velocity fields (.vti)

VTK_TYPES = {"Int8": "i1", "UInt8": "u1", "Int16": "i2", "UInt16": "u2", "Int32": "i4", "UInt32": "u4",
             "Int64": "i8", "UInt64": "u8", "Float32": "f4", "Float64": "f8"}


def xml_attrs(text):
    return {k.decode(): v.decode() for k, v in re.findall(rb'(\w+)="([^"]*)"', text)}


def read_vti(path):
    """A VTK XML ImageData file: (dims of its cells, spacing, origin, {name: array [z, y, x, comp]})."""
    raw = path.read_bytes()
    start = raw.find(b"<AppendedData")
    head = raw if start < 0 else raw[:start]
    root = xml_attrs(re.search(rb"<VTKFile\b([^>]*)>", head).group(1))
    if root.get("compressor"):
        raise NotRun(f"{path.name}: compressed VTK data is not read by this script")
    image = xml_attrs(re.search(rb"<ImageData\b([^>]*)>", head).group(1))
    ext = [int(v) for v in image["WholeExtent"].split()]
    cells = (ext[1] - ext[0], ext[3] - ext[2], ext[5] - ext[4])
    arrays = {}
    for kind, body in re.findall(rb"<(CellData|PointData)\b[^>]*>(.*?)</\1>", head, re.S):
        dims = cells if kind == b"CellData" else tuple(n + 1 for n in cells)
        for attrs, text in re.findall(rb"<DataArray\b([^>]*?)(?:/>|>(.*?)</DataArray>)", body, re.S):
            a = xml_attrs(attrs)
            values = vti_array(a, text, raw, start, root)
            comps = int(a.get("NumberOfComponents", 1))
            arrays[a.get("Name", f"array{len(arrays)}")] = values.reshape(dims[2], dims[1], dims[0], comps)
    spacing = [float(v) for v in image.get("Spacing", "1 1 1").split()]
    origin = [float(v) for v in image.get("Origin", "0 0 0").split()]
    return cells, spacing, origin, arrays


def vti_array(attrs, text, raw, appended_at, root):
    order = ">" if root.get("byte_order") == "BigEndian" else "<"
    dtype = np.dtype(order + VTK_TYPES[attrs.get("type", "Float32")])
    header = np.dtype(order + VTK_TYPES[root.get("header_type", "UInt32")])
    form = attrs.get("format", "ascii")
    if form == "ascii":
        return np.array(text.split(), dtype=float).astype(dtype)
    if form == "binary":
        blob = base64.b64decode(b"".join(text.split()))
        n = int(np.frombuffer(blob[:header.itemsize], header)[0])
        return np.frombuffer(blob[header.itemsize:header.itemsize + n], dtype)
    section = raw[appended_at:]
    tag_end = section.find(b">")
    encoding = xml_attrs(section[:tag_end]).get("encoding", "raw")
    base = appended_at + raw[appended_at:].find(b"_") + 1
    offset = int(attrs.get("offset", 0))
    if encoding == "base64":
        chunk = base64.b64decode(raw[base + offset:].split(b"<")[0].strip())
    else:
        chunk = raw[base + offset:]
    n = int(np.frombuffer(chunk[:header.itemsize], header)[0])
    return np.frombuffer(chunk[header.itemsize:header.itemsize + n], dtype)


def draw_fig13_velocity(c):
    if not c.fields:
        raise NotRun("no OUT/fields/*.vti velocity fields (the rev stage of a current shearperm writes them, for its percolating cells at its last strain)")
    files = c.fields[:4]
    fig, ax = new_fig(1, len(files), 4.8 * len(files), 4.8)
    names, images = [], []
    for a, path in zip(ax[0], files):
        who = field_name(c, path)
        images.append(draw_velocity_slice(a, path, who))
        names.append(f"{path.name}: {who}")
    top = max((float(im.get_array().max()) for im in images if im.get_array().count()), default=1.0)
    for im in images:
        im.set_clim(0.0, top)
    fig.colorbar(images[0], ax=list(ax[0]), shrink=0.85, label="|u| μ/|∇p| (m²), one scale for all panels")
    more = f" (the first 4 of {len(c.fields)} files)" if len(c.fields) > 4 else ""
    return fig, (f"LBM velocity magnitude on the middle z-slice of the velocity fields in OUT/fields/{more}: "
                 f"{'; '.join(names)}. Velocity per unit driving gradient, |u| μ/|∇p| (m²), on the cell's own "
                 "x–y coordinates, one colour scale; grey: solid. The paper's Fig. 13 shows such slices without values to draw.")


def field_name(c, path):
    """'cell 1 (shear band), γ = 4%, flow along y' from a field's name cCC_sSTRAIN_AXIS (the perm job key)."""
    m = re.fullmatch(r"c(\d+)_s([0-9.]+)_(\w+)", path.stem)
    if not m:
        return path.stem
    cell, strain, axis = int(m.group(1)), float(m.group(2)), m.group(3)
    zone = next((r.get("zone") for r in c.cells.rows if num(r.get("cell")) == cell), None)
    cells = c.cells_json.get("cells") if isinstance(c.cells_json, dict) else None
    for e in cells if isinstance(cells, list) else []:
        if isinstance(e, dict) and num(e.get("id")) == cell and isinstance(e.get("zone"), str):
            zone = e["zone"]
    return f"cell {cell} ({zone or 'zone unknown'}), γ = {100 * strain:g}%, flow along {axis}"


def draw_velocity_slice(ax, path, title):
    cells, spacing, origin, arrays = read_vti(path)
    vel = arrays.get("velocity")
    if vel is None:
        vel = next((v for v in arrays.values() if v.shape[-1] == 3), None)
    if vel is None:
        raise NotRun(f"{path.name} holds no 3-component array")
    k = vel.shape[0] // 2
    mag = np.sqrt((vel[k].astype(float) ** 2).sum(axis=-1))
    fluid = arrays["fluid"][k, :, :, 0] > 0 if "fluid" in arrays else mag > 0
    img = np.ma.masked_where(~fluid, mag)
    ny, nx = mag.shape
    extent = [origin[0] * 1e3, (origin[0] + nx * spacing[0]) * 1e3, origin[1] * 1e3, (origin[1] + ny * spacing[1]) * 1e3]
    cmap = plt.get_cmap("magma").copy()
    cmap.set_bad("0.75")
    im = ax.imshow(img, origin="lower", extent=extent, cmap=cmap, interpolation="nearest")
    z = (origin[2] + (k + 0.5) * spacing[2]) * 1e3
    ax.set_title(f"{title}\nmiddle slice {k + 1} of {vel.shape[0]}, z = {z:.2f} mm", fontsize=9)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return im


# ---------------------------------------------------------------- Speed against accuracy (calibrate.json)

COLLISION_COLOR = {"trt": "tab:blue", "bgk": "tab:red"}
LBM_STATUS = ["converged", "not converged", "diverged"]
DEM_STATUS = ["stable", "energy drift", "blow-up"]
DEM_STATUS_COLOR = {"stable": "tab:green", "energy drift": "tab:orange", "blow-up": "tab:red"}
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


def rev_voxel(c):
    """The campaign's voxel edge (m) as rev.csv's edge_m / edge_voxels, else None."""
    if not {"edge_m", "edge_voxels"} <= set(c.rev.header):
        return None
    vox = c.rev.column("edge_m") / c.rev.column("edge_voxels")
    vox = vox[np.isfinite(vox) & (vox > 0)]
    return float(np.median(vox)) if vox.size else None


def campaign_settings(c, cal):
    """The settings the campaign's own runs used: calibrate.json "campaign", else what other files tell (voxel
    from rev.csv, safety = dt / critical_step of shear/summary.json, collision, τ and gradient from the
    lbm_stability choice text). {voxel, tau, gradient, collision, safety, inferred: [what was inferred]}."""
    given = cal.get("campaign") if isinstance(cal.get("campaign"), dict) else {}
    s = {k: num(given.get(k)) for k in ("voxel", "tau", "gradient", "safety")}
    s["collision"] = str(given["collision"]).lower() if isinstance(given.get("collision"), str) else None
    inferred = []
    if s["voxel"] is None and rev_voxel(c) is not None:
        s["voxel"] = rev_voxel(c)
        inferred.append("voxel from rev.csv")
    dt, crit = num(c.summary.get("dt")), num(c.summary.get("critical_step"))
    if s["safety"] is None and dt and crit:
        s["safety"] = dt / crit
        inferred.append("safety from shear/summary.json dt / critical_step")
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


def cell_at(c, centre):
    """(id text, zone) of the cells.json cell centred at `centre` (m), else (None, None)."""
    cells = c.cells_json.get("cells") if isinstance(c.cells_json, dict) else None
    for e in cells if isinstance(cells, list) else []:
        ce = e.get("centre") if isinstance(e, dict) else None
        size = num(e.get("size")) if isinstance(e, dict) else None
        if isinstance(ce, list) and len(ce) == 3 and size and all(
                num(a) is not None and abs(num(a) - b) < 1e-3 * size for a, b in zip(ce, centre)):
            return fmt(e.get("id")), str(e.get("zone", "zone unknown"))
    return None, None


def bottom_legend(fig, handles, ncol=6):
    labels = [h.get_label() for h in handles]
    fig.legend(handles, labels, loc="upper center", ncol=min(ncol, len(labels)), fontsize=8, bbox_to_anchor=(0.5, -0.01))


def campaign_handle():
    return matplotlib.lines.Line2D([], [], label="campaign setting", **CAMPAIGN)


def draw_calib_voxel_measures(c, rows, cal, camp):
    rows = calib_rows(rows, "voxel")
    fig, ax = new_fig(1, 1, 7.5, 4.0)
    a = ax[0][0]
    v = np.array([fnan(r.get("voxel")) for r in rows]) * 1e3
    for key, label, marker in (("porosity_error", "porosity φ", "o"), ("euler_error", "Euler number χ (26-connected)", "s"),
                               ("sv_error", "surface / pore volume S/V", "^")):
        a.plot(*finite_xy(v, pct([fnan(r.get(key)) for r in rows])), marker=marker, ls="-", label=label)
    a.axhline(0, color="grey", lw=0.8)
    mark_campaign(a, 1e3 * camp["voxel"] if camp["voxel"] else None)
    finest = np.nanmin(v) if np.isfinite(v).any() else None
    a.set_xlabel("voxel edge (mm)")
    a.set_ylabel(f"change against the finest voxel{f' ({finest:g} mm)' if finest else ''} (%)")
    a.grid(alpha=0.3)
    a.legend(fontsize=8, loc="best")
    return fig, (f"Pore measures of {calib_cell_text(c, cal, flow=False, whole_cell=True)}: relative change "
                 "of the porosity, the Euler number (26-connected) and the surface to pore volume ratio against the "
                 "finest voxel, at each voxel edge. Dashed purple: the campaign's voxel.")


def draw_calib_lbm_voxel(c, rows, cal, camp):
    rows = calib_rows(rows, "voxel")
    fig, ax = new_fig(1, 2, 11, 4.0)
    a1, a2 = ax[0]
    v = [1e3 * fnan(r.get("voxel")) for r in rows]
    for a, values in ((a1, [100 * fnan(r.get("k_change")) for r in rows]), (a2, [fnan(r.get("wall_s")) for r in rows])):
        a.plot(*finite_xy(v, values), "-", color="tab:blue", lw=1, alpha=0.6)
        for status in LBM_STATUS:
            sub = [(x, y) for x, y, r in zip(v, values, rows) if str(r.get("status")) == status]
            if sub and status != "diverged":
                a.plot(*finite_xy(*zip(*sub)), **lbm_marker(status, "tab:blue"), label=status)
        plot_failed(a, [x for x, r in zip(v, rows) if str(r.get("status")) == "diverged"], color="tab:blue", label="diverged")
        a.set_xlabel("voxel edge (mm)")
        a.grid(alpha=0.3)
        mark_campaign(a, 1e3 * camp["voxel"] if camp["voxel"] else None)
    a1.axhline(0, color="grey", lw=0.8)
    finest = min((x for x in v if np.isfinite(x)), default=None)
    a1.set_ylabel(f"k change against the finest voxel{f' ({finest:g} mm)' if finest else ''} (%)")
    a2.set_ylabel("LBM wall time (s)")
    if any((num(r.get("wall_s")) or 0) > 0 for r in rows):
        a2.set_yscale("log")
    for a in (a1, a2):
        bottom_strip(a)
    handles, _ = unique_legend([a1, a2])
    bottom_legend(fig, handles)
    return fig, (f"LBM permeability of {calib_cell_text(c, cal)}, solved at each voxel edge: the change of k against "
                 "the finest voxel (left) and the solve's wall time (right, log scale). Open circles: solves that did "
                 "not converge; crosses at the bottom: diverged. Dashed purple: the campaign's voxel.")


def draw_calib_lbm_stability(c, rows, cal, camp):
    fig, ax = new_fig(1, 2, 12, 4.3, sharey=True)
    panels = (("tau", "tau", "τ sweep: relaxation time τ (lattice units, –)", False),
              ("gradient", "gradient", "gradient sweep: pressure gradient (lattice units, –)", True))
    collisions = sorted({str(r.get("collision")).lower() for r in rows})
    for a, (sweep, x, xlabel, logx) in zip(ax[0], panels):
        sub = [r for r in rows if str(r.get("sweep")) == sweep]
        for col in collisions:
            color = COLLISION_COLOR.get(col, "tab:grey")
            cr = calib_rows([r for r in sub if str(r.get("collision")).lower() == col], x)
            ok = [r for r in cr if str(r.get("status")) != "diverged"]
            a.plot(*finite_xy([fnan(r.get(x)) for r in ok], [100 * fnan(r.get("k_error")) for r in ok]), "-", color=color,
                   lw=1, alpha=0.6)
            for status in ("converged", "not converged"):
                sr = [r for r in ok if str(r.get("status")) == status]
                if sr:
                    a.plot(*finite_xy([fnan(r.get(x)) for r in sr], [100 * fnan(r.get("k_error")) for r in sr]),
                           **lbm_marker(status, color))
            plot_failed(a, [fnan(r.get(x)) for r in cr if str(r.get("status")) == "diverged"], color=color)
        if not sub:
            a.text(0.5, 0.5, f"no {sweep} sweep in calibrate.json", transform=a.transAxes, ha="center", color="grey")
        if logx and any((num(r.get(x)) or 0) > 0 for r in sub):
            a.set_xscale("log")
        a.axhline(0, color="grey", lw=0.8)
        mark_campaign(a, camp["tau"] if sweep == "tau" else camp["gradient"])
        a.set_xlabel(xlabel)
        a.grid(alpha=0.3, which="both" if not logx else "major")
    percent_symlog(ax[0][0])
    ax[0][0].set_ylabel("k error against the campaign's solve (%; log beyond ±1%)")
    failed = any(getattr(a, "failed_crosses", False) for a in ax[0])  # the panels share y
    pad_y(ax[0][0], below=0.05 + (0.1 if failed else 0.0), above=0.05)  # symlog autoscaling leaves no margin
    handles = [matplotlib.lines.Line2D([], [], color=COLLISION_COLOR.get(col, "tab:grey"), marker="o", label=col.upper())
               for col in collisions]
    handles += [matplotlib.lines.Line2D([], [], label=f"{s}{' (at the bottom)' if s == 'diverged' else ''}",
                                        **lbm_marker(s, "0.3")) for s in LBM_STATUS]
    bottom_legend(fig, handles + [campaign_handle()], ncol=7)
    camp_text = f" Dashed purple: the campaign's setting ({lbm_setting(camp)})." if camp["tau"] is not None or camp["gradient"] is not None else ""
    return fig, (f"LBM stability on {calib_cell_text(c, cal)}: error of k against the campaign's own solve of the "
                 "same cube, BGK and TRT, sweeping the relaxation time τ (left) and the pressure gradient (right, log "
                 "scale). Filled circles: converged; open: not converged within the step limit; crosses at the bottom: "
                 f"diverged (no k). The y axis is linear within ±1% and logarithmic beyond.{camp_text}")


def draw_calib_dem_timestep(c, rows, cal, camp):
    rows = calib_rows(rows, "safety")
    fig, ax = new_fig(1, 4, 17, 4.0)
    s = [fnan(r.get("safety")) for r in rows]
    status = [str(r.get("status")) for r in rows]
    failed = [x for x, st in zip(s, status) if st == "blow-up"]
    panels = ((("energy_error", "energy balance", 100.0),), "energy-balance error (%)"), \
             ((("peak_ratio", "peak", 1.0), ("residual_ratio", "residual", 1.0)), "stress ratio τ_xy / σ_yy (–)"), \
             ((("dilation", "dilation", 100.0),), "dilation, volumetric strain ε_v (%)"), \
             ((("wall_s", "wall time", 1.0),), "DEM wall time (s)")
    for a, (series, ylabel) in zip(ax[0], panels):
        for (key, label, scale), line in zip(series, ("-", "--")):
            y = [fnan(r.get(key)) * scale for r in rows]
            a.plot(*finite_xy(s, y), line, color="0.45", lw=1, label=f"{label}" if len(series) > 1 else None)
            for st in DEM_STATUS[:2] + sorted(set(status) - set(DEM_STATUS)):
                xs, ys = finite_xy([x for x, t in zip(s, status) if t == st], [v for v, t in zip(y, status) if t == st])
                if xs.size:
                    a.plot(xs, ys, "o" if line == "-" else "s", ms=6, color=DEM_STATUS_COLOR.get(st, "tab:grey"),
                           mfc=None if line == "-" else "none", mew=1.5, ls="none")
        plot_failed(a, failed, color=DEM_STATUS_COLOR["blow-up"])
        mark_campaign(a, camp["safety"])
        a.set_xlabel("time-step safety Δt / Δt_crit (–)")
        a.set_ylabel(ylabel)
        a.grid(alpha=0.3)
    wall = [num(r.get("wall_s")) for r in rows if num(r.get("wall_s")) is not None]
    if wall and max(wall) > 0:
        ax[0][3].set_ylim(0, 1.08 * max(wall))  # from zero: the cost ratio reads off the heights
    for a in ax[0]:
        bottom_strip(a)
    ax[0][1].legend(handles=[matplotlib.lines.Line2D([], [], color="0.45", marker=m, mfc=f, ls=ls, label=lab)
                             for m, f, ls, lab in (("o", "0.45", "-", "peak"), ("s", "none", "--", "residual"))],
                    fontsize=8, loc="best")
    handles = [matplotlib.lines.Line2D([], [], color=DEM_STATUS_COLOR[st], marker="x" if st == "blow-up" else "o",
                                       mew=2 if st == "blow-up" else 1, ls="none",
                                       label=st + (" (at the bottom)" if st == "blow-up" else "")) for st in DEM_STATUS]
    bottom_legend(fig, handles + [campaign_handle()])
    grains = {fmt(r.get("grains")) for r in rows if num(r.get("grains")) is not None}
    who = f" of {', '.join(sorted(grains))} grains" if grains else ""
    safety = f" ({camp['safety']:.3g})" if camp["safety"] is not None else ""
    return fig, (f"DEM time step: the same short shear{who} at each time-step safety factor (Δt over the critical "
                 "step): energy-balance error, peak and residual stress ratio, dilation and wall time. Marker colour: "
                 "the run's outcome; crosses at the bottom: blow-ups (no values). Dashed purple: the campaign's "
                 f"safety{safety}.")


def draw_calib_dem_stability(c, rows, cal, camp):
    rows = calib_rows(rows, "safety")
    statuses = DEM_STATUS + sorted({str(r.get("status")) for r in rows} - set(DEM_STATUS))
    fig, ax = new_fig(1, 1, 8, 2.6)
    a = ax[0][0]
    for st in statuses:
        xs = [fnan(r.get("safety")) for r in rows if str(r.get("status")) == st]
        if xs:
            a.plot(xs, [statuses.index(st)] * len(xs), "x" if st == "blow-up" else "o", ms=9, mew=2,
                   color=DEM_STATUS_COLOR.get(st, "tab:grey"), ls="none")
    a.set_yticks(range(len(statuses)), statuses)
    a.set_ylim(-0.5, len(statuses) - 0.5)
    mark_campaign(a, camp["safety"])
    a.set_xlabel("time-step safety Δt / Δt_crit (–)")
    a.set_ylabel("outcome")
    a.grid(alpha=0.3)
    return fig, ("DEM stability: the outcome of the shear at each time-step safety factor (stable, energy drift: "
                 "energy-balance error over 1%, blow-up: the run stopped). Dashed purple: the "
                 "campaign's safety.")


CALIBRATIONS = [("voxel_measures", "Voxel size: pore measures", draw_calib_voxel_measures),
                ("lbm_voxel", "Voxel size: LBM permeability", draw_calib_lbm_voxel),
                ("lbm_stability", "LBM stability: collision, τ and pressure gradient", draw_calib_lbm_stability),
                ("dem_timestep", "DEM time step", draw_calib_dem_timestep),
                ("dem_stability", "DEM stability", draw_calib_dem_stability)]

CALIB_COLUMNS = {  # study -> [(key, header, scale: None for text)]; keys not named follow, CALIB_HIDDEN left out
    "voxel_measures": [("voxel", "voxel (mm)", 1e3), ("porosity", "φ (–)", 1), ("porosity_error", "φ change (%)", 100),
                       ("euler_26", "χ 26-conn. (–)", 1), ("euler_error", "χ change (%)", 100),
                       ("surface_to_pore_volume", "S/V (1/mm)", 1e-3), ("sv_error", "S/V change (%)", 100)],
    "lbm_voxel": [("voxel", "voxel (mm)", 1e3), ("k", "k (m²)", 1), ("k_change", "k change (%)", 100),
                  ("status", "status", None), ("steps", "steps", 1), ("wall_s", "wall (s)", 1),
                  ("max_mach", "max Mach (–)", 1), ("collision", "collision", None), ("tau", "τ (–)", 1),
                  ("gradient", "gradient (–)", 1), ("cube_edge", "cube edge (mm)", 1e3), ("percolating", "percolating", None)],
    "lbm_stability": [("sweep", "sweep", None), ("collision", "collision", None), ("tau", "τ (–)", 1),
                      ("gradient", "gradient (–)", 1), ("status", "status", None), ("k", "k (m²)", 1),
                      ("k_error", "k error (%)", 100), ("steps", "steps", 1), ("wall_s", "wall (s)", 1),
                      ("max_mach", "max Mach (–)", 1), ("reason", "reason", None), ("voxel", "voxel (mm)", 1e3),
                      ("percolating", "percolating", None)],
    "dem_timestep": [("safety", "safety (–)", 1), ("dt", "Δt (s)", 1), ("status", "status", None),
                     ("energy_error", "energy error (%)", 100), ("peak_ratio", "peak τ/σ (–)", 1),
                     ("peak_strain", "peak strain (%)", 100), ("residual_ratio", "residual τ/σ (–)", 1),
                     ("dilation", "dilation (%)", 100), ("peak_ratio_change", "Δ peak (%)", 100),
                     ("residual_ratio_change", "Δ residual (%)", 100), ("dilation_change", "Δ dilation (%)", 100),
                     ("largest_change", "largest Δ (%)", 100), ("within_1pct", "within 1%", None),
                     ("steps", "steps", 1), ("wall_s", "wall (s)", 1), ("reason", "reason", None)],
    "dem_stability": [("safety", "safety (–)", 1), ("status", "status", None)],
}
CALIB_HIDDEN = {"voxels", "fluid_nodes", "grains"}  # sizes of the run, said in the captions or of no use here
CALIB_STATUS = {"converged": "ok", "stable": "ok", "diverged": "bad", "blow-up": "bad"}


def calib_cell(v, scale):
    """A table cell of a calibrate.json value: 4 significant digits, integers as written, status coloured."""
    if isinstance(v, str) and v in CALIB_STATUS:
        return (esc(v), CALIB_STATUS[v])
    if scale is None or isinstance(v, (bool, str)) or num(v) is None:
        return fmt(v)
    if isinstance(v, int) and scale == 1:
        return str(v)
    return f"{num(v) * scale:.4g}"


def plain(cell):
    """The text of a table cell (drops the css class of a (text, class) pair)."""
    return cell[0] if isinstance(cell, tuple) else cell


def calib_table(key, rows):
    """The study's rows as a table: the columns of CALIB_COLUMNS, then any other key; a column with one value in
    every row (of several rows) is written once below the table instead."""
    spec = list(CALIB_COLUMNS.get(key, []))
    named = {k for k, _, _ in spec}
    for r in rows:
        for k, v in r.items():
            if k not in named and k not in CALIB_HIDDEN:
                spec.append((k, k, 1 if num(v) is not None else None))
                named.add(k)
    spec = [s for s in spec if any(s[0] in r for r in rows)]
    constant = []
    if len(rows) > 1:
        for s in spec[1:]:
            values = {json.dumps(r.get(s[0])) for r in rows}
            if len(values) == 1 and s[0] not in ("status", "sweep", "collision"):
                constant.append(s)
    shown = [s for s in spec if s not in constant]
    body = [[calib_cell(r.get(k), scale) if k in r else "–" for k, _, scale in shown] for r in rows]
    numeric = {i for i, (_, _, scale) in enumerate(shown) if scale is not None}
    text = table_html([h for _, h, _ in shown], body, numeric)
    if constant:
        same = "; ".join(f"{esc(h)} {plain(calib_cell(rows[0].get(k), scale))}" for k, h, scale in constant)
        text += f"<p class=\"sub\">In every row: {same}.</p>"
    return text


# ---------------------------------------------------------------- HTML pieces

CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;max-width:1180px;margin:1.5em auto;padding:0 1em;color:#222;line-height:1.4}
h1{font-size:1.5em;margin-bottom:.2em}h2{border-bottom:2px solid #ccc;padding-bottom:.2em;margin-top:1.8em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}th,td{border:1px solid #ccc;padding:.25em .6em;text-align:left}
th{background:#f0f0f0}td.n{text-align:right;font-variant-numeric:tabular-nums}
.ok{background:#e3f4e3;color:#155d15;font-weight:600}.bad{background:#fbe3e3;color:#8b1515;font-weight:600}
.notrun{color:#777;font-style:italic}figure{margin:1.2em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9em;color:#333;margin-top:.3em}.sub{color:#555}ul.notes li{margin:.2em 0}
"""


def esc(v):
    return html.escape(str(v))


def table_html(header, rows, numeric=None):
    """rows: lists of already-escaped cell strings, or (text, css class) pairs."""
    numeric = numeric or set()
    out = ["<table><tr>" + "".join(f"<th>{esc(h)}</th>" for h in header) + "</tr>"]
    for row in rows:
        cells = []
        for i, cell in enumerate(row):
            text, cls = cell if isinstance(cell, tuple) else (cell, "n" if i in numeric else "")
            cells.append(f"<td class=\"{cls}\">{text}</td>" if cls else f"<td>{text}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    return "\n".join(out + ["</table>"])


def within_cell(w):
    if w is True:
        return ("within", "ok")
    if w is False:
        return ("outside", "bad")
    return "–"


def not_run(reason):
    return f"<p class=\"notrun\">not run: {esc(reason)}</p>"


def provenance_rows(c):
    p = c.provenance if isinstance(c.provenance, dict) else {}
    s = c.summary
    libs = p.get("libraries")
    if isinstance(libs, dict):
        libs = ", ".join(f"{k} {v}" for k, v in libs.items())
    rows = [("scene", s.get("scene") or p.get("scene")), ("grains", s.get("grains") or p.get("grains")),
            ("commit", p.get("commit")), ("compiler", p.get("compiler")), ("libraries", libs),
            ("machine", p.get("machine")), ("threads", p.get("threads") or s.get("threads")),
            ("date", p.get("date") or results_date(c))]
    rows += [(k, v) for k, v in p.items() if k not in {r[0] for r in rows} | {"libraries", "unreadable"}]
    rows += campaign_facts(c)
    return [(esc(k), fmt(v) if v not in (None, "") else "unknown") for k, v in rows]


def results_date(c):
    try:
        t = (c.out / "results.json").stat().st_mtime
    except OSError:
        return None
    return datetime.datetime.fromtimestamp(t).strftime("%Y-%m-%d %H:%M (results.json written)")


def campaign_facts(c):
    strains = strains_of(c)
    facts = [("strains", ", ".join(f"{100 * s:g}%" for s in strains) or None),
             ("unit cells", len({r["cell"] for r in c.cells.rows}) or None),
             ("flow axes", ", ".join(axes_of(c)) or None)]
    sizes = c.cells.column("size")
    if np.isfinite(sizes).any():
        facts.append(("cell edge", f"{1e3 * np.nanmedian(sizes):g} mm"))
    vox = rev_voxel(c)
    if vox:
        facts.append(("voxel edge (from rev.csv)", f"{1e3 * vox:.3g} mm"))
    d50 = d50_of(c)
    if d50:
        facts.append(("D50", f"{1e3 * d50:.3g} mm"))
    return facts


def headline_html(c):
    rows = []
    for e in c.results.get("headline", []) or []:
        if not isinstance(e, dict):
            continue
        tol = tolerance_text(e.get("low"), e.get("high"))
        rows.append([esc(e.get("name", "?")), esc(e.get("what", "")) or "–", fmt(e.get("value")), fmt(e.get("paper")),
                     tol, within_cell(e.get("within"))])
    text = table_html(["quantity", "what", "this run", "paper", "tolerance low – high", "verdict"], rows, {2, 3, 4})
    n_in = sum(1 for e in c.results.get("headline", []) if isinstance(e, dict) and e.get("within") is True)
    n_out = sum(1 for e in c.results.get("headline", []) if isinstance(e, dict) and e.get("within") is False)
    text = f"<p>{n_in} within the paper's tolerance, {n_out} outside; rows without a paper value are listed for reference.</p>" + text
    return text + closest_html(c) + tolerance_note(c)


def tolerance_text(lo, hi):
    lo, hi = num(lo), num(hi)
    if lo is not None and hi is not None:
        return f"{fmt(lo)} – {fmt(hi)}"
    if lo is not None:
        return f"≥ {fmt(lo)}"
    return f"≤ {fmt(hi)}" if hi is not None else "–"


def closest_html(c):
    rows = []
    for key, what in (("closest_average_to_fem", "FEM upscaling"), ("closest_average_to_block", "direct LBM of the block")):
        e = c.results.get(key)
        if not isinstance(e, dict):
            rows.append([esc(what), "–", "–", "–", "not run"])
            continue
        counts = e.get("counts") if isinstance(e.get("counts"), dict) else {}
        rows.append([esc(what), ", ".join(f"{esc(k)} {fmt(v)}" for k, v in counts.items()) or "–",
                     fmt(e.get("most_often")), fmt(e.get("paper")), within_cell(e.get("within"))])
    return "<h3>Which average is closest</h3>" + table_html(
        ["against", "times each average was closest", "most often", "paper", "verdict"], rows)


def tolerance_note(c):
    t = c.results.get("tolerances")
    last = num(c.results.get("last_strain"))
    parts = []
    if last is not None:
        parts.append(f"Band/host numbers are taken at this run's last strain, {100 * last:g}%"
                     + (" (the paper's are at 12%)." if abs(last - PAPER_LAST_STRAIN) > 1e-9 else "."))
    if t:
        parts.append(f"Tolerances: {esc(t)}.")
    return f"<p class=\"sub\">{' '.join(parts)}</p>" if parts else ""


def crosscheck_html(c):
    x = c.crosschecks
    parts = []
    for key, title, render in (("openvdb", "OpenVDB voxelizer against the seed fill", openvdb_table),
                               ("cgal", "CGAL surface area against the Crofton estimate", cgal_table),
                               ("openfoam", "OpenFOAM against the LBM", openfoam_table)):
        parts.append(f"<h3>{esc(title)}</h3>")
        e = x.get(key)
        if e is None:
            parts.append(not_run("not requested in the campaign's crosschecks list"))
        elif isinstance(e, dict) and "skipped" in e:
            parts.append(not_run(e["skipped"]))
        else:
            parts.append(render(e))
    return "\n".join(parts)


def openvdb_table(rows):
    rows = rows if isinstance(rows, list) else []
    out = []
    for r in rows:
        v, d = num(r.get("voxels")), num(r.get("voxels_differing"))
        out.append([fmt(r.get("cell")), f"{100 * num(r['strain']):g}%" if num(r.get("strain")) is not None else "–",
                    fmt(r.get("voxels")), fmt(r.get("voxels_differing")), fmt(d / v if v and d is not None else None)])
    return table_html(["cell", "strain", "voxels", "voxels differing", "fraction differing"], out, {2, 3, 4})


def cgal_table(rows):
    rows = rows if isinstance(rows, list) else []
    out = [[fmt(r.get("cell")), fmt(r.get("zone")), strain_text(r.get("strain")), fmt(r.get("area_cgal")),
            fmt(r.get("area_crofton")), fmt(r.get("crofton_over_cgal"))] for r in rows]
    return table_html(["cell", "zone", "strain", "area CGAL (m²)", "area Crofton (m²)", "Crofton / CGAL"], out, {3, 4, 5})


def openfoam_table(e):
    e = e if isinstance(e, dict) else {}
    cells = e.get("cells") if isinstance(e.get("cells"), list) else []
    out = [[fmt(r.get("cell")), fmt(r.get("zone")), strain_text(r.get("strain")), fmt(r.get("axis")),
            fmt(r.get("k_lbm")), fmt(r.get("k_openfoam")), fmt(r.get("lbm_over_openfoam")),
            fmt(r.get("converged")), fmt(r.get("wall_s"))] for r in cells]
    text = table_html(["cell", "zone", "strain", "axis", "k LBM (m²)", "k OpenFOAM (m²)", "LBM / OpenFOAM",
                       "OpenFOAM converged", "OpenFOAM wall (s)"], out, {4, 5, 6, 8})
    bh = e.get("band_over_host") if isinstance(e.get("band_over_host"), dict) else {}
    text += table_html(["k band / host", "LBM", "OpenFOAM", "paper (LBM, along y)"],
                       [["ratio", fmt(bh.get("lbm")), fmt(bh.get("openfoam")), "2 – 2.5"]], {1, 2})
    return text


def strain_text(v):
    return f"{100 * num(v):g}%" if num(v) is not None else "–"


def stage_names(stages):
    return [s for s in STAGE_ORDER if s in stages] + [s for s in stages if s not in STAGE_ORDER]


def stages_html(c):
    stages = c.stages.get("stages") if isinstance(c.stages.get("stages"), dict) else {}
    if not stages:
        return not_run("stages.json lists no stage")
    rows, total = [], 0.0
    for name in stage_names(stages):
        e = stages[name] if isinstance(stages[name], dict) else {}
        w = num(e.get("wall_s"))
        total += w or 0.0
        rows.append([esc(name), fmt(e.get("status")), fmt(e.get("done")), fmt(w), hms(w), fmt(e.get("jobs_run")),
                     fmt(e.get("jobs_reused")), fmt(e.get("fingerprint"))])
    rows.append([("<b>total</b>", ""), "", "", (f"<b>{fmt(total)}</b>", "n"), (f"<b>{hms(total)}</b>", "n"), "", "", ""])
    lbm = c.cells.column("lbm_wall_s") if "lbm_wall_s" in c.cells.header else np.array([])
    notes = []
    if lbm.size:
        notes.append(f"Summed single-core wall time of the cells' LBM solves (cells.csv lbm_wall_s): {fmt(np.nansum(lbm))} s.")
    if num(c.summary.get("wall_s")) is not None:
        notes.append(f"The shear run's own wall time (shear/summary.json): {fmt(c.summary['wall_s'])} s "
                     f"({hms(c.summary['wall_s'])}).")
    note = f"<p class=\"sub\">{' '.join(notes)}</p>" if notes else ""
    return table_html(["stage", "status (last invocation)", "done", "wall (s)", "h:mm:ss", "jobs run", "jobs reused",
                       "fingerprint"], rows, {3, 4, 5, 6}) + note


def hms(seconds):
    s = num(seconds)
    if s is None:
        return "–"
    s = int(round(s))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


# ---------------------------------------------------------------- the report

FIGURES = [  # (section, number, file, title, draw)
    ("DEM simple shear", 3, "fig03_stress_ratio.png", "Stress ratio and friction angle", draw_fig03_strength),
    ("DEM simple shear", 4, "fig04_mean_stress.png", "Mean stress", draw_fig04_mean_stress),
    ("DEM simple shear", 5, "fig05_porosity_dilation.png", "Porosity and dilation", draw_fig05_porosity_dilation),
    ("DEM simple shear", 6, "fig06_coordination_sliding.png", "Coordination and sliding", draw_fig06_coordination_sliding),
    ("DEM simple shear", 8, "fig08_profiles.png", "Height profiles and the located band", draw_fig08_profiles),
    ("DEM simple shear", 9, "fig09_fabric_rose.png", "Contact fabric", draw_fig09_fabric_rose),
    ("Unit cells", 11, "fig11_rev.png", "Representative volume", draw_fig11_rev),
    ("Unit cells", 12, "fig12_cell_measures.png", "Morphology and permeability per zone", draw_fig12_cell_measures),
    ("Unit cells", 13, "fig13_velocity.png", "Velocity field", draw_fig13_velocity),
    ("Permeability", 14, "fig14_kozeny_carman.png", "Kozeny-Carman", draw_fig14_kozeny_carman),
    ("Permeability", 15, "fig15_upscaling.png", "Upscaling of the band block", draw_fig15_upscaling),
    ("Permeability", 16, "fig16_anisotropy.png", "Anisotropy", draw_fig16_anisotropy),
]


def save(fig, folder, name):
    fig.savefig(folder / name, dpi=DPI, bbox_inches="tight")
    plt.close(fig)


def figure_html(folder, number, name, title, draw, c, log):
    """Draws one figure into `folder`; the HTML figure, or a 'not run' note with the reason."""
    head = f"<h3>Fig. {number}: {esc(title)}</h3>" if number else f"<h3>{esc(title)}</h3>"
    try:
        fig, caption = draw(c)
        save(fig, folder, name)
    except NotRun as e:
        plt.close("all")
        return head + not_run(str(e))
    except Exception as e:  # a figure the data cannot make does not stop the report
        plt.close("all")
        log(f"warning: {name}: {type(e).__name__}: {e}\n{traceback.format_exc(limit=3)}", always=True)
        (folder / name).unlink(missing_ok=True)
        return head + not_run(f"could not be drawn ({type(e).__name__}: {e})")
    log(f"wrote {name}")
    label = f"Fig. {number}" if number else title
    return (f"{head}<figure><img src=\"{esc(name)}\" alt=\"{esc(label)}: {esc(title)}\">"
            f"<figcaption><b>{esc(label)}.</b> {esc(caption)}</figcaption></figure>")


def calibration_html(c, folder, log):
    cal = c.calibrate
    if cal is None:
        return not_run("OUT/calibrate.json is absent (the calibrate stage did not run)")
    if not isinstance(cal, dict) or "unreadable" in cal:
        return not_run(f"OUT/calibrate.json unreadable: {cal.get('unreadable') if isinstance(cal, dict) else 'not an object'}")
    camp = campaign_settings(c, cal)
    choices = cal.get("choices") if isinstance(cal.get("choices"), dict) else {}
    parts = [campaign_settings_html(c, cal, camp)]
    for key, title, draw in CALIBRATIONS:
        rows = cal.get(key)
        if not isinstance(rows, list) or not rows:
            parts.append(f"<h3>{esc(title)}</h3>" + not_run(f"calibrate.json has no {key} list"))
            continue
        rows = [r for r in rows if isinstance(r, dict)]
        parts.append(figure_html(folder, None, f"calib_{key}.png", title,
                                 lambda _c, d=draw, r=rows: d(_c, r, cal, camp), c, log))
        if isinstance(choices.get(key), str) and choices[key]:
            parts.append(f"<p><b>Campaign's choice.</b> {esc(choices[key])}</p>")
        parts.append(calib_table(key, rows))
    return "\n".join(parts)


def lbm_setting(camp):
    """'TRT, τ = 1, gradient 1e-05' (the parts known)."""
    parts = [(camp["collision"] or "").upper(), f"τ = {camp['tau']:.4g}" if camp["tau"] is not None else "",
             f"gradient {camp['gradient']:.4g}" if camp["gradient"] is not None else ""]
    return ", ".join(p for p in parts if p) or "unknown"


def campaign_settings_html(c, cal, camp):
    """One line: the settings the campaign ran with (marked in the charts) and the cube the LBM studies solved."""
    vox = f"{1e3 * camp['voxel']:g} mm" if camp["voxel"] else "unknown"
    safety = f"{camp['safety']:.3g}" if camp["safety"] is not None else "unknown"
    given = "calibrate.json's campaign object" if isinstance(cal.get("campaign"), dict) else ""
    src = "; ".join(x for x in (given, "inferred: " + ", ".join(camp["inferred"]) if camp["inferred"] else "") if x)
    return (f"<p>The campaign's own settings (dashed purple in the charts): voxel {esc(vox)}, LBM {esc(lbm_setting(camp))}, "
            f"DEM time-step safety {esc(safety)} <span class=\"sub\">({esc(src or 'source unknown')})</span>. The voxel and LBM studies solve "
            f"{esc(calib_cell_text(c, cal))}.</p>")


def input_notes(c):
    """Observations on the inputs worth a reader's attention."""
    notes = list(c.notes)
    t = c.cells
    if "converged" in t.header:
        bad = [r for r in t.rows if num(r.get("converged")) == 0]
        if bad:
            notes.append(f"{len(bad)} of {len(t.rows)} LBM solves in cells.csv did not converge (crosses in Fig. 14).")
    if "percolating" in t.header:
        closed = [r for r in t.rows if num(r.get("percolating")) == 0]
        if closed:
            notes.append(f"{len(closed)} cell solves do not percolate (k = 0).")
    if not c.block.rows:
        notes.append("block.csv has no rows: the direct LBM solve of the band block was off (block = false).")
    strains = strains_of(c)
    if strains and strains[-1] < PAPER_LAST_STRAIN - 1e-9:
        notes.append(f"The campaign's last strain is {100 * strains[-1]:g}%; the paper's band/host values are at 12%, "
                     "so those comparisons are against a different strain.")
    stages = c.stages.get("stages") if isinstance(c.stages.get("stages"), dict) else {}
    zero = [s for s, e in stages.items() if isinstance(e, dict) and e.get("done") and not num(e.get("wall_s"))]
    if zero:
        notes.append(f"stages.json reports 0 s for {', '.join(zero)} (adopted or recorded before wall times were kept "
                     "for skipped stages): the total wall time undercounts.")
    for key in ("openvdb", "cgal", "openfoam"):
        e = c.crosschecks.get(key)
        if isinstance(e, dict) and "skipped" in e:
            notes.append(f"cross-check {key} skipped: {e['skipped']}.")
    return notes


def build_html(c, folder, log):
    sections, current = [], None
    for section, number, name, title, draw in FIGURES:
        if section != current:
            sections.append(f"<h2>{esc(section)}</h2>")
            current = section
        sections.append(figure_html(folder, number, name, title, draw, c, log))
    notes = input_notes(c)
    scene = c.summary.get("scene") or "unknown scene"
    now = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>shearperm report: {esc(scene)}</title>
<style>{CSS}</style></head><body>
<h1>shearperm method-validation report: {esc(scene)}</h1>
<p class="sub">Reproduction of “A multiscale DEM-LBM analysis on permeability evolutions inside a dilatant shear band”
from the files of {esc(c.out)}. Generated {esc(now)} by report/generate.py.</p>
{table_html(["run", "value"], [list(r) for r in provenance_rows(c)])}
<h2>Notes on the inputs</h2>
{"<ul class='notes'>" + "".join(f"<li>{esc(n)}</li>" for n in notes) + "</ul>" if notes else "<p>None.</p>"}
<h2>Headline numbers against the paper</h2>
{headline_html(c)}
{"".join(sections)}
<h2>Cross-checks against external codes</h2>
{crosscheck_html(c)}
<h2>Wall time per stage</h2>
{stages_html(c)}
<h2>Speed against accuracy</h2>
{calibration_html(c, folder, log)}
</body></html>
"""


def write_report(c, log):
    """Builds the report in a temporary folder inside OUT/ and renames it to OUT/report."""
    final = c.out / "report"
    tmp = Path(tempfile.mkdtemp(prefix=".report-", dir=c.out))
    try:
        (tmp / "index.html").write_text(build_html(c, tmp, log), encoding="utf-8")
        old = None
        if final.exists():
            old = Path(tempfile.mkdtemp(prefix=".report-old-", dir=c.out))
            final.rename(old / "report")
        tmp.rename(final)
        if old:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return final / "index.html"


def main(argv=None):
    ap = argparse.ArgumentParser(description="HTML method-validation report of a `shearperm reproduce` OUT/ folder")
    ap.add_argument("out", type=Path, help="the campaign's output folder")
    ap.add_argument("--quiet", action="store_true", help="print only the path of index.html (and warnings)")
    args = ap.parse_args(argv)

    def log(message, always=False):
        if always or not args.quiet:
            sys.stderr.write(message.rstrip() + "\n")

    try:
        if not args.out.is_dir():
            raise InputProblem(f"{args.out}: missing; run `shearperm reproduce SCENE -o {args.out}`")
        campaign = load_campaign(args.out)
    except InputProblem as e:
        sys.stderr.write(f"{e}\n")
        return 2
    print(write_report(campaign, log))
    return 0


if __name__ == "__main__":
    sys.exit(main())
