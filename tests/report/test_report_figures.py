"""Each figure module of the report package (report/shearperm_report/figures/) on the tiny campaign fixture.

Input: tests/report/tiny_campaign/ (regenerate it with scripts/make_report_fixture.sh). Checks:
- every module of figures.ALL draws on the fixture, with no note: a PNG that is not blank (over 2% of its
  pixels not white, several colours);
- what each figure plots is what the input files hold, one check per figure: the plotted line, bar or
  image data against the CSV columns (read here with the csv module), JSON values or VTI arrays;
- a NaN injected into a copy of the fixture, one per figure in a file that figure reads, gives a note under
  that figure naming the file and the stage that writes it (a missing input: the reason names them);
- a renamed required column (every column loading.COLUMNS declares) is refused: exit 2 and one line on stderr
  naming the file and the column; cells.csv's euler_26 and surface_to_pore_volume also through
  report/generate.py as a user runs it, which leaves no report folder;
- an old stages.json (no "graph") gives a one-line note and the rest of the report.
Exit 77 (ctest: skipped) when Debian's python3-matplotlib or python3-numpy is missing.
Run by ctest with the shearperm binary as argument (not used: the report reads only files)."""
import contextlib
import csv
import io
import json
import math
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

here = Path(__file__).resolve().parent
report_dir = here.parent.parent / "report"
fixture = here / "tiny_campaign"
sys.path.insert(0, str(report_dir))
try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image
    import matplotlib.pyplot as plt
except ImportError as e:
    print(f"python3-matplotlib / python3-numpy missing ({e}): figure tests skipped")
    sys.exit(77)

from shearperm_report import cli, figures, loading  # noqa: E402
from shearperm_report.html import draw_figure  # noqa: E402
from shearperm_report.vti import read_vti  # noqa: E402

failures = []
work = Path(tempfile.mkdtemp(prefix="shearperm-report-figures-"))


def fail(what):
    failures.append(what)


def rows_of(rel):
    """The data rows of a fixture CSV as dicts of text (comment lines left out)."""
    with open(fixture / rel, encoding="utf-8") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def col(rel, name, rows=None):
    return np.array([float(r[name]) for r in (rows_of(rel) if rows is None else rows)])


def same(a, b, what, rtol=1e-9):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or not np.allclose(a, b, rtol=rtol, atol=0, equal_nan=True):
        fail(f"{what}: plotted {a.ravel()[:6]}… ({a.size}) is not the input's {b.ravel()[:6]}… ({b.size})")


def line(ax, label):
    found = [ln for ln in ax.get_lines() if ln.get_label() == label]
    if not found:
        fail(f"no line labelled {label!r} in {ax.get_ylabel()!r}")
        return None
    return found[0]


def container(ax, label):
    found = [c for c in ax.containers if c.get_label() == label]
    return found[0] if found else None


def by(rows, **equal):
    return [r for r in rows if all(r[k] == v for k, v in equal.items())]


def strain_key(r):
    return round(float(r["strain"]), 6)


# ---------------------------------------------------------------- one data check per figure

def check_fig03(fig):
    a1, a2 = fig.axes[:2]
    same(line(a1, "this run").get_ydata(), col("shear/history.csv", "stress_ratio"), "Fig. 3 stress ratio")
    same(line(a2, "this run").get_ydata(), col("shear/history.csv", "friction_angle_deg"), "Fig. 3 friction angle")
    same(line(a2, "this run").get_xdata(), 100 * col("shear/history.csv", "strain"), "Fig. 3 strain")


def check_fig04(fig):
    same(line(fig.axes[0], "mean stress p").get_ydata(), col("shear/history.csv", "mean_stress") / 1e3, "Fig. 4 mean stress")


def check_fig05(fig):
    same(line(fig.axes[0], "this run").get_ydata(), col("shear/history.csv", "porosity"), "Fig. 5 porosity")
    same(line(fig.axes[1], "this run").get_ydata(), 100 * col("shear/history.csv", "volumetric_strain"), "Fig. 5 dilation")


def check_fig06(fig):
    same(line(fig.axes[0], "this run").get_ydata(), col("shear/history.csv", "coordination"), "Fig. 6 coordination")
    same(line(fig.axes[1], "this run").get_ydata(), 100 * col("shear/history.csv", "sliding_fraction"), "Fig. 6 sliding")


def check_fig08(fig):
    rows = rows_of("shear/profiles.csv")
    y = 1e3 * col("shear/profiles.csv", "y", rows)
    drawn = [(ln.get_xdata(), ln.get_ydata()) for a in fig.axes for ln in a.get_lines() if len(ln.get_xdata()) == len(rows)]
    for name in rows[0]:
        if name == "y":
            continue
        v = col("shear/profiles.csv", name, rows)
        if not any(np.allclose(y, yd) and any(np.allclose(xd, v * s) for s in (1.0, 100.0, 1e-3)) for xd, yd in drawn):
            fail(f"Fig. 8: no profile of column {name} against y")


def check_fig09(fig):
    rows = rows_of("shear/fabric.csv")
    for a, name in zip(fig.axes, ("initial", "band", "host")):
        heights = [p.get_height() for p in a.patches]
        same(heights, np.concatenate([col("shear/fabric.csv", name, rows)] * 2), f"Fig. 9 rose {name}")


def check_fig11(fig):
    rows = rows_of("rev.csv")
    groups = list(dict.fromkeys((r["cell"], r["axis"]) for r in rows))
    for a, (cell, axis) in zip(fig.axes, groups):
        for s in sorted({strain_key(r) for r in by(rows, cell=cell, axis=axis)}):
            sub = [r for r in by(rows, cell=cell, axis=axis) if strain_key(r) == s]
            ln = line(a, f"γ = {100 * s:g}%")
            if ln is not None:
                same(ln.get_ydata(), col("rev.csv", "normalized_dissipation", sub), f"Fig. 11 cell {cell} γ {s}")
                same(ln.get_xdata(), 1e3 * col("rev.csv", "edge_m", sub), f"Fig. 11 cell {cell} edges")


def zone_means(rows, quantity, zone):
    strains = sorted({strain_key(r) for r in rows})
    return [np.mean([float(r[quantity]) for r in rows if r["zone"] == zone and strain_key(r) == s]) for s in strains]


def check_fig12(fig):
    rows = rows_of("cells.csv")
    first_axis = rows[0]["axis"]
    panels = {a.get_ylabel().split(" (")[0]: a for a in fig.axes if a.get_visible()}
    for label, quantity, sub, scale in (("porosity φ", "porosity", by(rows, axis=first_axis), 1.0),
                                        ("Euler number χ of the pores, 26-connected", "euler_26", by(rows, axis=first_axis), 1.0),
                                        ("surface / pore volume S/V_p", "surface_to_pore_volume", by(rows, axis=first_axis), 1e-3),
                                        ("k_y", "k_darcy", by(rows, axis="y"), 1.0)):
        for zone in ("shear band", "host matrix"):
            c = container(panels[label], zone) if label in panels else None
            if c is None:
                fail(f"Fig. 12: no {zone} series on the {label} panel")
                continue
            same(c.lines[0].get_ydata(), np.array(zone_means(sub, quantity, zone)) * scale, f"Fig. 12 {quantity} {zone}",
                 rtol=1e-12)
            if quantity in ("porosity", "surface_to_pore_volume") and label in panels:
                exact = line(panels[label], f"{zone}, exact (spheres)")
                if exact is not None:
                    same(exact.get_ydata(), np.array(zone_means(sub, "exact_" + quantity, zone)) * scale,
                         f"Fig. 12 exact {quantity} {zone}", rtol=1e-12)


def check_fig13(fig):
    path = sorted((fixture / "fields").glob("*.vti"))[0]
    ext = [int(v) for v in re.search(rb'WholeExtent="([^"]*)"', path.read_bytes()).group(1).split()]
    image = fig.axes[0].get_images()[0].get_array()
    if image.shape != (ext[3] - ext[2], ext[1] - ext[0]):
        fail(f"Fig. 13: image {image.shape} is not the y, x cells of {path.name} {ext}")
        return
    _, _, _, arrays = read_vti(path)
    vel = arrays["velocity"]
    mag = np.sqrt((vel[vel.shape[0] // 2].astype(float) ** 2).sum(axis=-1))
    same(np.ma.filled(image, np.nan)[~np.ma.getmaskarray(image)], mag[~np.ma.getmaskarray(image)], "Fig. 13 |u|")


def check_fig14(fig):
    rows, kc = rows_of("cells.csv"), json.loads((fixture / "kc.json").read_text())
    for a, axis in zip(fig.axes, [x for x in dict.fromkeys(r["axis"] for r in rows) if x in kc]):
        band = by(rows, axis=axis, zone="shear band")
        ln = line(a, "shear band")
        if ln is not None:
            same(ln.get_xdata(), col("cells.csv", "porosity", band), f"Fig. 14 {axis} porosity")
            same(ln.get_ydata(), col("cells.csv", "k_darcy", band), f"Fig. 14 {axis} k")
        fit = [ln for ln in a.get_lines() if ln.get_label().startswith("fit k0")]
        if not fit:
            fail(f"Fig. 14 {axis}: no fit line")
            continue
        phi = np.asarray(fit[0].get_xdata())
        same(fit[0].get_ydata(), kc[axis]["k0_darcy"] * phi ** 3 / (1 - phi) ** 2, f"Fig. 14 {axis} fit")


def check_fig15(fig):
    rows = sorted(by(rows_of("upscale.csv"), axis="y"), key=lambda r: float(r["strain"]))
    same(line(fig.axes[0], "FEM of the 3×3 block").get_ydata(), col("upscale.csv", "k_fem", rows) / 9.869233e-13,
         "Fig. 15 FEM k_y")
    same(line(fig.axes[0], "geometric mean").get_ydata(), col("upscale.csv", "k_geometric", rows) / 9.869233e-13,
         "Fig. 15 geometric k_y")


def check_fig16(fig):
    rows = rows_of("anisotropy.csv")
    for zone in ("shear band", "host matrix"):
        sub = sorted(by(rows, zone=zone), key=lambda r: float(r["strain"]))
        same(line(fig.axes[0], zone).get_ydata(), col("anisotropy.csv", "anisotropy_mean", sub), f"Fig. 16 {zone}")


def check_speci(fig):
    spec = json.loads((fixture / "specimen.json").read_text())
    for j, axis in enumerate(("y", "x")):
        speed = np.loadtxt(fixture / f"specimen_speed_{axis}.csv", delimiter=",", comments="#")
        shown = fig.axes[j].images[0].get_array()  # the two maps, then the bars (the colour bars come after)
        same(np.ma.filled(shown, 0.0).ravel(), (speed / speed[speed > 0].mean()).ravel(), f"specimen map k_{axis}")
    rows = {r["axis"]: r for r in spec["rows"]}
    bars = [p.get_height() for p in fig.axes[2].patches]
    keys = ["k_fem", "k_arithmetic", "k_geometric", "k_harmonic", "k_layers_kc", "k_rows"]
    same(bars, [rows[a][k] / rows[a]["k_direct"] for a in ("y", "x") for k in keys], "specimen bars")


def check_stage_graph(fig):
    st = json.loads((fixture / "stages.json").read_text())
    a = fig.axes[0]
    names = [t.get_text() for t in a.texts if t.get_fontweight() == "bold"]
    if names != [n["name"] for n in st["graph"]]:
        fail(f"stage graph: boxes {names} are not the graph's stages")
    arrows = [t for t in a.texts if isinstance(t, matplotlib.text.Annotation)]
    if len(arrows) != sum(len(n["inputs"]) for n in st["graph"]):
        fail(f"stage graph: {len(arrows)} arrows for {sum(len(n['inputs']) for n in st['graph'])} inputs")
    details = [t.get_text() for t in a.texts if t.get_fontweight() != "bold" and not isinstance(t, matplotlib.text.Annotation)]
    for name, detail in zip(names, details):
        e = st["stages"].get(name)
        want = "not recorded" if e is None else e["status"]
        if not detail.startswith(want):
            fail(f"stage graph: {name} reads {detail!r}, stages.json says {want}")


def calib(key, x):
    rows = json.loads((fixture / "calibrate.json").read_text())[key]
    return sorted(rows, key=lambda r: (x not in r, r.get(x, 0)))


def check_calib_voxel_measures(fig):
    rows = calib("voxel_measures", "voxel")
    same(line(fig.axes[0], "porosity φ").get_ydata(), [100 * r["porosity_error"] for r in rows], "voxel measures φ change")
    same(line(fig.axes[0], "porosity φ").get_xdata(), [1e3 * r["voxel"] for r in rows], "voxel measures voxel")


def check_calib_lbm_voxel(fig):
    rows = calib("lbm_voxel", "voxel")
    same(fig.axes[0].get_lines()[0].get_ydata(), [100 * r["k_change"] for r in rows], "LBM voxel k change")
    same(fig.axes[1].get_lines()[0].get_ydata(), [r["wall_s"] for r in rows], "LBM voxel wall time")


def check_calib_lbm_stability(fig):
    rows = json.loads((fixture / "calibrate.json").read_text())["lbm_stability"]
    for a, sweep, x in zip(fig.axes, ("tau", "gradient"), ("tau", "gradient")):
        pts = {(round(float(px), 12), round(float(py), 9)) for ln in a.get_lines() for px, py in zip(ln.get_xdata(), ln.get_ydata())
               if np.isfinite(px) and np.isfinite(py)}
        for r in rows:
            if r["sweep"] == sweep and r["status"] != "diverged" and (round(r[x], 12), round(100 * r["k_error"], 9)) not in pts:
                fail(f"LBM stability: {r['collision']} {sweep} {r[x]} k error {100 * r['k_error']:.4g}% is not plotted")


def check_calib_dem_timestep(fig):
    rows = calib("dem_timestep", "safety")
    same(fig.axes[0].get_lines()[0].get_ydata(), [100 * r["energy_error"] for r in rows], "DEM time step energy error")
    same(fig.axes[2].get_lines()[0].get_ydata(), [100 * r["dilation"] for r in rows], "DEM time step dilation")


def check_shear(fig):
    """shear_waves: the right panel's amplitude is each slab's σ_yy std over the second half of the strain, / σ*,
    recomputed here from the fixture's CSV."""
    with open(fixture / "shear" / "profile_history.csv") as f:
        rows = list(csv.DictReader(f))
    slabs = 1 + max(int(r["slab"]) for r in rows)
    strain = np.array([float(r["strain"]) for r in rows]).reshape(-1, slabs)[:, 0]
    sigma = np.array([float(r["sigma_yy"]) for r in rows]).reshape(-1, slabs)
    target = float(next(l for l in open(fixture / "shear" / "history.csv") if l.startswith("# vertical_stress:")).split(":")[1])
    keep = strain >= 0.5 * strain.max()
    same(fig.axes[1].get_lines()[0].get_xdata(), sigma[keep].std(axis=0) / target, "shear waves: slab amplitude")


def check_calib_dem_rate(fig):
    rows = calib("dem_rate", "inertial_number")
    same(fig.axes[0].get_lines()[0].get_ydata(), [100 * r["energy_error"] for r in rows], "DEM rate energy error")
    same(fig.axes[1].get_lines()[0].get_ydata(), [r["peak_ratio"] for r in rows], "DEM rate peak ratio")
    same(fig.axes[2].get_lines()[0].get_ydata(), [100 * r["dilation"] for r in rows], "DEM rate dilation")
    # the seeds' scatter as error bars: the peak ratio's bar spans mean ± its std
    bars = [c for c in fig.axes[1].collections if len(c.get_segments()) == len(rows)]
    if not bars:
        fail("DEM rate: no error bars of the seeds' scatter")
    else:
        spans = sorted(float(seg[1][1] - seg[0][1]) for seg in bars[0].get_segments())
        same(spans, sorted(2 * r["peak_ratio_std"] for r in rows), "DEM rate peak ratio scatter")


def check_calib_dem_stability(fig):
    rows = calib("dem_stability", "safety")
    points = sorted((float(x), float(y)) for ln in fig.axes[0].get_lines() if ln.get_marker() in ("o", "x")
                    for x, y in zip(ln.get_xdata(), ln.get_ydata()))
    same([p[0] for p in points], sorted(r["safety"] for r in rows), "DEM stability safeties")
    same(sorted(p[1] for p in points), sorted(r["inertial_number"] for r in rows), "DEM stability inertial numbers")


CHECKS = {}  # figure module -> its check_ function above (fig03_strength -> check_fig03)
for m in figures.ALL:
    short = m.__name__.rsplit(".", 1)[1]
    key = short if short.startswith(("calib_", "stage_")) else short[:5]
    CHECKS[m] = globals().get(f"check_{key}")


def blank(png):
    img = matplotlib.image.imread(png)[..., :3]
    ink = (img < 0.95).any(axis=-1).mean()
    colours = len(np.unique((img.reshape(-1, 3) * 255).astype(int), axis=0))
    return ink < 0.02 or colours < 8, ink, colours


campaign = loading.load_campaign(fixture)
# the fixture's results.json predates some of the paper's values: the figures say so, and only that
no_paper = {e["name"] for e in json.loads((fixture / "results.json").read_text())["headline"] if e.get("paper") is None}
for m in figures.ALL:
    name = m.__name__.rsplit(".", 1)[1]
    if CHECKS[m] is None:
        fail(f"{name}: no data check in this test (add check_ for it)")
    d = draw_figure(campaign, m)
    if d.fig is None:
        fail(f"{name}: not drawn on the fixture: {d.reason}")
        continue
    unexplained = [n for n in d.notes if not any(f"headline {e} has no paper value" in n for e in no_paper)]
    if unexplained:
        fail(f"{name}: notes on the complete fixture: {unexplained}")
    png = work / m.FILE
    d.fig.savefig(png, dpi=60)
    is_blank, ink, colours = blank(png)
    if is_blank:
        fail(f"{name}: blank PNG ({100 * ink:.1f}% ink, {colours} colours)")
    if CHECKS[m]:
        n = len(failures)
        CHECKS[m](d.fig)
        print(f"{name}: drawn, {'data as in the inputs' if len(failures) == n else 'DATA DIFFER'}")
    plt.close(d.fig)


# ---------------------------------------------------------------- the paper's values come from the files

TYPED = ["33.6", "4.4%", "22.2", "0.337", "5.52", "13–16", "0.40", "0.342", "2–2.5", "5231", "5122", "5340",
         "0.939", "0.964", "416 kPa", "−500", "−250", "11.5", "12.5", "geometric average"]
moved = work / "paper_values"
shutil.copytree(fixture, moved)
doc = json.loads((moved / "results.json").read_text())
# the two ranges (their ends must differ whatever the fixture holds); every other paper value
# replaced by one no caption types: 7.77 times a power of ten
RANGES = {"euler_26_min": -7.77, "euler_26_max": -3.33, "surface_to_pore_volume_min": 3.33e3, "surface_to_pore_volume_max": 7.77e3}
for e in doc["headline"]:
    if e["name"] in RANGES:
        v = RANGES[e["name"]]
        e.update(paper=v, low=v - abs(v) / 10, high=v + abs(v) / 10)
        continue
    for k in ("paper", "low", "high"):
        if e.get(k) is not None:
            e[k] = float(f"{7.77 * 10 ** math.floor(math.log10(abs(e[k]))) * (1 if e[k] > 0 else -1):.3g}")
        elif k == "paper":  # an entry the fixture's results.json has no paper value for
            e.update(paper=7.77, low=7.0, high=8.5)
doc["closest_average_to_fem"]["paper"] = "harmonic"
(moved / "results.json").write_text(json.dumps(doc))
summary = json.loads((moved / "shear/summary.json").read_text())
summary["compaction"]["paper"]["mean_stress"] = 777e3
(moved / "shear/summary.json").write_text(json.dumps(summary))
c_moved = loading.load_campaign(moved)
captions = {}
for m in figures.PAPER_FIGURES:
    d = draw_figure(c_moved, m)
    name = m.__name__.rsplit(".", 1)[1]
    captions[name] = d.caption or ""
    typed = [t for t in TYPED if t in captions[name]]
    if typed:
        fail(f"{name}: the caption types the paper's {typed} although results.json says otherwise: {captions[name]}")
    if d.fig is not None:
        if name == "fig12_cell_measures":  # the paper's Euler range, from euler_26_min/max, shaded on its panel
            a = [a for a in d.fig.axes if a.get_ylabel().startswith("Euler number χ of the pores, 26")][0]
            spans = [sorted(set(np.round(np.asarray(p.get_xy())[:, 1], 9))) for p in a.patches if hasattr(p, "get_xy")]
            if [-7.77, -3.33] not in spans:
                fail(f"Fig. 12: the paper's Euler range of results.json (-7.77 to -3.33) is not shaded: {spans}")
        plt.close(d.fig)
for name, want in (("fig03_strength", "77.7° at 7.77%"), ("fig05_porosity_dilation", "0.777"), ("fig06_coordination_sliding", "7.77"),
                   ("fig04_mean_stress", "777 kPa"), ("fig14_kozeny_carman", "7770 D"), ("fig15_upscaling", "harmonic average"),
                   ("fig12_cell_measures", "−7.77 to −3.33")):
    if want not in captions.get(name, ""):
        fail(f"{name}: the caption lacks results.json's paper value {want}: {captions.get(name)}")
print("captions: the paper's values follow results.json and shear/summary.json")


# ---------------------------------------------------------------- a NaN or a missing input -> the figure's note

def set_csv(rel, column, value, row=1):
    def mutate(out):
        lines = (out / rel).read_text().splitlines()
        data = [i for i, s in enumerate(lines) if s and not s.startswith("#")]
        header = lines[data[0]].split(",")
        fields = lines[data[row]].split(",")
        fields[header.index(column)] = value
        lines[data[row]] = ",".join(fields)
        (out / rel).write_text("\n".join(lines) + "\n")
    return mutate


def set_json(rel, path, value):
    def mutate(out):
        doc = json.loads((out / rel).read_text())
        obj = doc
        for k in path[:-1]:
            obj = obj[k]
        obj[path[-1]] = value
        (out / rel).write_text(json.dumps(doc))
    return mutate


def remove(rel):
    def mutate(out):
        shutil.rmtree(out / rel) if (out / rel).is_dir() else (out / rel).unlink()
    return mutate


INJECT = {  # figure -> (mutation, file, stage the note must name)
    "fig03_strength": (set_csv("shear/history.csv", "stress_ratio", "nan", 5), "shear/history.csv", "shear"),
    "fig04_mean_stress": (set_csv("shear/history.csv", "mean_stress", "nan", 3), "shear/history.csv", "shear"),
    "fig05_porosity_dilation": (set_csv("shear/history.csv", "porosity", "", 4), "shear/history.csv", "shear"),
    "fig06_coordination_sliding": (set_csv("shear/history.csv", "sliding_fraction", "nan", 2), "shear/history.csv", "shear"),
    "fig08_profiles": (set_csv("shear/profiles.csv", "void_ratio", "nan", 2), "shear/profiles.csv", "shear"),
    "fig09_fabric_rose": (set_csv("shear/fabric.csv", "band", "nan", 3), "shear/fabric.csv", "shear"),
    "fig11_rev": (set_csv("rev.csv", "normalized_dissipation", "nan", 2), "rev.csv", "rev"),
    "fig12_cell_measures": (set_csv("cells.csv", "euler_26", "nan", 1), "cells.csv", "cells"),
    "fig13_velocity": (remove("fields"), "fields/*.vti", "rev"),
    "fig14_kozeny_carman": (set_json("kc.json", ["y", "k0_darcy"], float("nan")), "kc.json", "kc"),
    "fig15_upscaling": (set_csv("upscale.csv", "k_fem", "nan", 1), "upscale.csv", "upscale"),
    "fig16_anisotropy": (set_csv("anisotropy.csv", "anisotropy_mean", "nan", 1), "anisotropy.csv", "upscale"),
    "specimen": (remove("specimen.json"), "specimen.json", "specimen"),
    "stage_graph": (set_json("stages.json", ["stages", "voxelize", "wall_s"], float("nan")), "stages.json", None),
    "calib_voxel_measures": (set_json("calibrate.json", ["voxel_measures", 0, "sv_error"], None), "calibrate.json", "calibrate"),
    "calib_lbm_voxel": (set_json("calibrate.json", ["lbm_voxel", 1, "k_change"], float("nan")), "calibrate.json", "calibrate"),
    "calib_lbm_stability": (set_json("calibrate.json", ["lbm_stability", 0, "k_error"], float("nan")), "calibrate.json", "calibrate"),
    "calib_dem_timestep": (set_json("calibrate.json", ["dem_timestep", 1, "energy_error"], None), "calibrate.json", "calibrate"),
    "shear_waves": (set_csv("shear/profile_history.csv", "sigma_yy", "nan", 3), "shear/profile_history.csv", "shear"),
    "calib_dem_rate": (set_json("calibrate.json", ["dem_rate", 1, "energy_error"], None), "calibrate.json", "calibrate"),
    "calib_dem_stability": (remove("calibrate.json"), "calibrate.json", "calibrate"),
}
for m in figures.ALL:
    name = m.__name__.rsplit(".", 1)[1]
    if name not in INJECT:
        fail(f"{name}: no NaN injection in this test")
        continue
    mutate, rel, stage = INJECT[name]
    out = work / f"nan_{name}"
    shutil.copytree(fixture, out)
    mutate(out)
    d = draw_figure(loading.load_campaign(out), m)
    said = d.notes + ([d.reason] if d.reason else [])
    want = [rel] + ([f"{stage} stage"] if stage else [])
    if not any(all(w in s for w in want) for s in said):
        fail(f"{name}: with a NaN in {rel}, no note names {' and '.join(want)}: {said}")
    else:
        print(f"{name}: NaN / missing input in {rel} noted")
    if d.fig is not None:
        plt.close(d.fig)


# ---------------------------------------------------------------- a renamed column -> exit 2, one line

def run_main(out):
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            rc = cli.main([str(out), "--quiet"])
        except Exception as e:  # a crash, not a refusal
            return f"a crash ({type(e).__name__}: {e})", err.getvalue()
    return rc, err.getvalue()


renamed = work / "renamed"
for rel, columns in loading.COLUMNS.items():
    for column in columns:
        shutil.rmtree(renamed, ignore_errors=True)
        shutil.copytree(fixture, renamed)
        text = (renamed / rel).read_text()
        lines = text.splitlines()
        i = next(i for i, s in enumerate(lines) if s and not s.startswith("#"))
        lines[i] = ",".join(f"{h}_renamed" if h == column else h for h in lines[i].split(","))
        (renamed / rel).write_text("\n".join(lines) + "\n")
        rc, err = run_main(renamed)
        if rc != 2 or err.count("\n") != 1 or rel not in err or column not in err or (renamed / "report").exists():
            fail(f"{rel} without column {column}: exit {rc}, stderr {err!r}")
            if sum(1 for f in failures if " without column " in f) >= 3:  # broken for all: each builds a whole report
                break
    else:
        continue
    break
print(f"renamed columns: {sum(len(c) for c in loading.COLUMNS.values())} refused with exit 2 and one line")

for column in ("euler_26", "surface_to_pore_volume"):
    out = work / f"renamed_{column}"
    shutil.copytree(fixture, out)
    text = (out / "cells.csv").read_text().split("\n", 1)
    (out / "cells.csv").write_text(re.sub(rf"(^|,){column}(,|$)", rf"\g<1>{column}_x\g<2>", text[0]) + "\n" + text[1])
    res = subprocess.run(["/usr/bin/python3", str(report_dir / "generate.py"), str(out), "--quiet"],
                         capture_output=True, text=True, timeout=300)
    lines = res.stderr.splitlines()
    if res.returncode != 2 or len(lines) != 1 or "cells.csv" not in lines[0] or column not in lines[0] or res.stdout:
        fail(f"generate.py on cells.csv without {column}: exit {res.returncode}, stderr {res.stderr!r}")
    elif (out / "report").exists():
        fail(f"generate.py on cells.csv without {column} left a report folder")
    else:
        print(f"generate.py, cells.csv without {column}: {lines[0]}")


# ---------------------------------------------------------------- an old stages.json: a note, no crash

old = work / "old_stages"
shutil.copytree(fixture, old)
doc = json.loads((old / "stages.json").read_text())
(old / "stages.json").write_text(json.dumps({"stages": {k: v for k, v in doc["stages"].items() if k != "cells"}}))
rc, err = run_main(old)
page = (old / "report" / "index.html").read_text() if (old / "report" / "index.html").exists() else ""
notes = re.findall(r'<p class="notrun">([^<]*)</p>', page)
if rc != 0 or not page:
    fail(f"old stages.json: exit {rc}, {err!r}")
elif len([n for n in notes if "graph" in n]) != 1 or len(re.findall(r"<img ", page)) != len(figures.ALL) - 1:
    fail(f"old stages.json: notes {notes}, {len(re.findall(r'<img ', page))} figures")
else:
    print("old stages.json: one note, the other figures drawn")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("\n".join(["FAILED:"] + failures))
    sys.exit(1)
print(f"{len(figures.ALL)} figures: drawn, data as in the inputs, NaN noted; renamed columns refused")
