"""Fig. 6: coordination number and sliding contacts against shear strain (shear/history.csv)."""
from ..data import paper_range
from .history_pair import history_pair

SECTION, NUMBER, FILE, TITLE = "DEM simple shear", 6, "fig06_coordination_sliding.png", "Coordination and sliding"


def draw(c):
    fig, _ = history_pair(c, ("coordination", "coordination number Z (contacts per grain, –)", 1.0),
                          ("sliding_fraction", "sliding contacts (% of contacts)", 100.0),
                          "compacted_coordination", "paper after compaction (±tolerance)")
    return fig, ("Coordination number (left) and the fraction of contacts at the Coulomb limit (right) against shear "
                 f"strain. Star: the paper's coordination {paper_range(c, 'compacted_coordination')} after compaction.")
