"""Fig. 5: whole-sample porosity and volumetric strain against shear strain (shear/history.csv)."""
from ..data import paper_range
from .history_pair import history_pair

SECTION, NUMBER, FILE, TITLE = "DEM simple shear", 5, "fig05_porosity_dilation.png", "Porosity and dilation"


def draw(c):
    fig, (_, a2) = history_pair(c, ("porosity", "porosity φ (–)", 1.0),
                                ("volumetric_strain", "volumetric strain ε_v (%, dilation > 0)", 100.0),
                                "compacted_porosity", "paper after compaction (±tolerance)")
    a2.axhline(0, color="grey", lw=0.8)
    return fig, ("Porosity of the whole sample (left) and volumetric strain (right, positive = dilation) against shear "
                 f"strain. Star: the paper's compacted porosity {paper_range(c, 'compacted_porosity')} at the start of "
                 "shear; the paper gives no whole-sample porosity or dilation value during shear to draw.")
