"""Two shear/history.csv columns against strain side by side (Figs. 5 and 6)."""
import numpy as np

from ..common import pct
from ..data import paper
from ..style import new_fig, paper_point, strain_axis


def history_pair(c, left, right, paper_name, paper_label):
    """`left` and `right` are (column, y label, scale); the paper's value of `paper_name` (results.json) is
    drawn at 0% on the left panel."""
    h = c.history
    h.need_rows()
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
