"""The page: figures with their captions and notes, the sections, and the write into OUT/report/."""
import datetime
import shutil
import tempfile
import traceback
from pathlib import Path

import matplotlib.pyplot as plt

from . import figures
from .calib_tables import calib_table
from .common import DPI, PAPER_LAST_STRAIN, NotRun, esc, num
from .data import strains_of
from .figures.calib_common import calib_cell_text, campaign_settings, lbm_setting
from .tables import crosscheck_html, headline_html, not_run, provenance_rows, specimen_html, stages_html, table_html
from .tracking import rows_text, watch

CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;max-width:1180px;margin:1.5em auto;padding:0 1em;color:#222;line-height:1.4}
h1{font-size:1.5em;margin-bottom:.2em}h2{border-bottom:2px solid #ccc;padding-bottom:.2em;margin-top:1.8em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}th,td{border:1px solid #ccc;padding:.25em .6em;text-align:left}
th{background:#f0f0f0}td.n{text-align:right;font-variant-numeric:tabular-nums}
.ok{background:#e3f4e3;color:#155d15;font-weight:600}.bad{background:#fbe3e3;color:#8b1515;font-weight:600}
.notrun{color:#777;font-style:italic}figure{margin:1.2em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9em;color:#333;margin-top:.3em}p.note{font-size:.9em;color:#8b4a00;margin:.2em 0}.sub{color:#555}ul.notes li{margin:.2em 0}
"""


class Drawn:
    """One figure drawn from a campaign: the matplotlib figure and caption, or the reason it was not drawn
    (NotRun), and the notes on its inputs (NaN or missing values, each naming its file and stage)."""

    def __init__(self, module, fig=None, caption=None, reason=None, notes=()):
        self.module, self.fig, self.caption, self.reason, self.notes = module, fig, caption, reason, list(notes)


def input_problems(c, w):
    """The notes of a Watch: every NaN or missing value a figure read, with its file and the stage that writes it."""
    notes = []
    for (rel, place), rows in w.bad.items():
        if rows:
            notes.append(f"{c.source(rel)}: {place} holds NaN or no value in {rows_text(rows)}; those points are left out.")
        else:
            notes.append(f"{c.source(rel)}: {place} is NaN or null; what it gives is not drawn.")
    notes += [f"{c.source(rel)}: {text}." for rel, text in w.missing]
    return notes


def draw_figure(c, module):
    """Draws one figure module on campaign c (nothing saved); see Drawn."""
    with watch() as w:
        try:
            fig, caption = module.draw(c)
        except NotRun as e:
            plt.close("all")
            return Drawn(module, reason=str(e), notes=input_problems(c, w))
    return Drawn(module, fig, caption, notes=input_problems(c, w))


def figure_html(c, module, folder, log):
    """Draws one figure into `folder`: the HTML figure with its notes, or a 'not run' note with the reason."""
    number, name, title = module.NUMBER, module.FILE, module.TITLE
    head = f"<h3>Fig. {number}: {esc(title)}</h3>" if number else f"<h3>{esc(title)}</h3>"
    try:
        d = draw_figure(c, module)
        if d.fig is not None:
            d.fig.savefig(folder / name, dpi=DPI, bbox_inches="tight")
            plt.close(d.fig)
    except Exception as e:  # a figure the data cannot make does not stop the report
        plt.close("all")
        log(f"warning: {name}: {type(e).__name__}: {e}\n{traceback.format_exc(limit=3)}", always=True)
        (folder / name).unlink(missing_ok=True)
        return head + not_run(f"could not be drawn ({type(e).__name__}: {e})")
    notes = "".join(f"<p class=\"note\">Note: {esc(n)}</p>" for n in d.notes)
    if d.fig is None:
        return head + not_run(d.reason) + notes
    log(f"wrote {name}")
    label = f"Fig. {number}" if number else title
    return (f"{head}<figure><img src=\"{esc(name)}\" alt=\"{esc(label)}: {esc(title)}\">"
            f"<figcaption><b>{esc(label)}.</b> {esc(d.caption)}</figcaption></figure>{notes}")


def calibration_html(c, folder, log):
    cal = c.calibrate
    if cal is None:
        return not_run(f"OUT/calibrate.json is absent: {c.source('calibrate.json')} did not run")
    if not isinstance(cal, dict) or "unreadable" in cal:
        return not_run(f"OUT/calibrate.json unreadable: {cal.get('unreadable') if isinstance(cal, dict) else 'not an object'}")
    camp = campaign_settings(c, cal)
    choices = cal.get("choices") if isinstance(cal.get("choices"), dict) else {}
    parts = [campaign_settings_html(c, cal, camp)]
    for module in figures.CALIBRATIONS:
        key = module.STUDY
        parts.append(figure_html(c, module, folder, log))
        rows = cal.get(key)
        if not isinstance(rows, list) or not rows:
            continue
        if isinstance(choices.get(key), str) and choices[key]:
            parts.append(f"<p><b>Campaign's choice.</b> {esc(choices[key])}</p>")
        parts.append(calib_table(key, [r for r in rows if isinstance(r, dict)]))
    return "\n".join(parts)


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
        notes.append(f"The campaign's last strain is {100 * strains[-1]:g}%; the paper's band/host values are at "
                     f"{100 * PAPER_LAST_STRAIN:g}%, "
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
    for module in figures.PAPER_FIGURES:
        if module.SECTION != current:
            sections.append(f"<h2>{esc(module.SECTION)}</h2>")
            current = module.SECTION
        sections.append(figure_html(c, module, folder, log))
    stage_figures = "".join(figure_html(c, m, folder, log) for m in figures.STAGES)
    notes = input_notes(c)
    scene = c.summary.get("scene") or "unknown scene"
    now = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>shearperm report: {esc(scene)}</title>
<link rel="icon" href="data:,">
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
<h2>The whole specimen against its upscaling</h2>
{specimen_html(c)}
<h2>Cross-checks against external codes</h2>
{crosscheck_html(c)}
<h2>Wall time per stage</h2>
{stage_figures}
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
