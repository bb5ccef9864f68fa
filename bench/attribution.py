"""Attribution of the campaign's misses: one row per headline number, one column per cause, each
cell the change of the seed mean when that cause alone is changed, with its seed scatter.

Each cause is a pair of seed ensembles (`shearperm reproduce SCENE --seeds 1-5 -o ENS`) that differ
in that cause only: the campaign's reference (its defaults) and the alternative. For each headline
row the change is mean(alternative) - mean(reference), its standard error
sqrt(s_a^2/n_a + s_r^2/n_r) (the two ensembles' seeds are independent packings), and Welch's t test
says whether the change stands out of the seed scatter (p < 0.05: marked *). A cause that does not
touch a row (e.g. the voxel for the compaction's porosity) gives the same value seed by seed when the
two ensembles share that stage; it is shown as a dash.

Usage: /usr/bin/python3 bench/attribution.py REFERENCE_ENS --cause "gradation: log-normal=ENS"
       [--cause "voxel: 0.05 mm=ENS" ...] [--json REFERENCE_ENS/attribution.json] [--overlap]
REFERENCE_ENS and each ENS are ensemble directories holding ensemble.json. Prints the Markdown table
of docs/validation.md ("Attribution of the misses"); each row also says whether the reference
ensemble's 95% interval holds the paper's value. --json REFERENCE_ENS/attribution.json puts the table
in the ensemble's report too (`shearperm ensemble REFERENCE_ENS --seeds ...` or report/ensemble.py).
Each cause's entry in the JSON also says whether each ensemble's mean lies in the other's 95%
interval (`means_within_each_others_ci95`, the test of "the same statistics" for a change that
should not move them, such as another contact kernel); --overlap marks those cells ≈ in the table.
"""
import argparse
import json
import math
import pathlib
import sys

from scipy import stats

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from ensemble_table import load, num as fmt  # noqa: E402  one reader and one number format for both tables


def rows_of(ens):
    return {r["name"]: r for r in load(ens)["rows"]}


def change(ref, alt):
    """(delta, standard error, Welch p) of alt's mean minus ref's; None where either lacks it."""
    if ref is None or alt is None or ref.get("mean") is None or alt.get("mean") is None:
        return None
    delta = alt["mean"] - ref["mean"]
    na, nr = alt["n"], ref["n"]
    sa, sr = alt.get("std") or 0.0, ref.get("std") or 0.0
    se = math.sqrt(sa * sa / na + sr * sr / nr) if na > 0 and nr > 0 else float("nan")
    if alt["values"] == ref["values"]:
        return 0.0, 0.0, 1.0  # the same values seed by seed: the cause does not reach this row
    a = [v for v in alt["values"] if v is not None]
    r = [v for v in ref["values"] if v is not None]
    p = stats.ttest_ind(a, r, equal_var=False).pvalue if len(a) > 1 and len(r) > 1 else float("nan")
    return delta, se, p


def within_each_others_ci95(ref, alt):
    """Whether alt's mean lies in ref's 95% interval and ref's in alt's (None where one lacks it)."""
    if ref is None or alt is None or not ref.get("ci95") or not alt.get("ci95") or ref.get("mean") is None or alt.get("mean") is None:
        return None
    return ref["ci95"][0] <= alt["mean"] <= ref["ci95"][1] and alt["ci95"][0] <= ref["mean"] <= alt["ci95"][1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("reference")
    ap.add_argument("--cause", action="append", default=[], help='"LABEL=ENS": an ensemble that differs from the reference in that cause alone')
    ap.add_argument("--json")
    ap.add_argument("--overlap", action="store_true", help="mark ≈ where each mean lies in the other's 95%% interval")
    args = ap.parse_args()
    ref = rows_of(args.reference)
    causes = []
    for c in args.cause:
        label, sep, ens = c.rpartition("=")
        if not sep or not label:
            sys.exit(f"--cause {c!r}: expected LABEL=ENSEMBLE_DIR")
        causes.append((label, rows_of(ens)))
    header = "| quantity | paper | reference: mean ± sd (n) | paper in its 95% interval | " + " | ".join(label for label, _ in causes) + " |"
    lines = [header, "|" + "---|" * (4 + len(causes))]
    out = []
    for name, r in ref.items():
        if r.get("mean") is None:
            continue
        cells, row = [], {"name": name, "what": r.get("what"), "paper": r.get("paper"), "mean": r["mean"], "std": r.get("std"), "n": r["n"],
                          "paper_in_ci95": r.get("paper_in_ci95"), "causes": {}}
        for label, alt in causes:
            ch = change(r, alt.get(name))
            if ch is None:
                cells.append("n/a")
                continue
            delta, se, p = ch
            overlap = within_each_others_ci95(r, alt.get(name))
            row["causes"][label] = {"delta": delta, "se": se, "p": p, "means_within_each_others_ci95": overlap}
            mark = " ≈" if args.overlap and overlap else ""
            cells.append("—" if delta == 0 and se == 0 else f"{fmt(delta)} ± {fmt(se)}{' *' if p < 0.05 else ''}{mark}")
        inside = {True: "yes", False: "no"}.get(r.get("paper_in_ci95"), "–")
        paper = fmt(r["paper"]) if r.get("paper") is not None else "–"
        lines.append(f"| {r.get('what') or name} | {paper} | {fmt(r['mean'])} ± {fmt(r.get('std') or 0)} ({r['n']}) | {inside} | " + " | ".join(cells) + " |")
        out.append(row)
    print("\n".join(lines))
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps({"reference": args.reference, "causes": [label for label, _ in causes],
                                                       "ensembles": {label: c.rpartition("=")[2] for (label, _), c in zip(causes, args.cause)},
                                                       "rows": out}, indent=1) + "\n")


if __name__ == "__main__":
    main()
