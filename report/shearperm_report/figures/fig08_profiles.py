"""Fig. 8: height profiles over the last strain interval (shear/profiles.csv) with the located band (band.json)."""
import math

from ..common import PAPER, PAPER_LAST_STRAIN, NotRun, num
from ..data import d50_of, paper, paper_bounds_text, paper_range, paper_value
from ..style import new_fig, unique_legend

SECTION, NUMBER, FILE, TITLE = "DEM simple shear", 8, "fig08_profiles.png", "Height profiles and the located band"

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


def draw(c):
    p = c.profiles
    p.need_rows()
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
    for name, style, label in (("porosity_band_cells", "--", f"paper band, {100 * PAPER_LAST_STRAIN:g}%"),
                               ("porosity_host_cells", ":", f"paper host, {100 * PAPER_LAST_STRAIN:g}%")):
        v = paper_value(c, name)
        if v is not None:
            ax.axvline(v, ls=style, lw=1.2, label=label, **PAPER)


def profile_caption(c):
    m = c.profiles.meta
    s0, s1 = num(m.get("strain_from")), num(m.get("strain_to"))
    span = f" over the strain interval {100 * s0:.1f}–{100 * s1:.1f}%" if s0 is not None and s1 is not None else ""
    t = num(c.band.get("thickness_d50"))
    located = f" The located band is {t:.1f} D50 thick." if t is not None else ""
    last = f"{100 * PAPER_LAST_STRAIN:g}%"
    return (f"Height profiles{span}: every column of shear/profiles.csv against the height y. Shaded: the band "
            f"located in band.json, dashed red its centre, grey the platens' inner faces.{located} Purple dashes "
            f"(strain increment): the paper's thickness of {paper_bounds_text(c, 'band_thickness_d50', unit=' D50')} "
            f"about the located centre; black lines (porosity): the paper's band ≈{paper_range(c, 'porosity_band_cells')} "
            f"and host ≈{paper_range(c, 'porosity_host_cells')} at {last}; dash-dot: the paper's band centre height "
            "(band.json paper.centre_height_fraction, measured from the bottom platen face).")
