"""The campaign's stage graph (stages.json layout 2, "graph"), each stage coloured by its status ("stages")."""
from matplotlib.patches import FancyBboxPatch

from ..common import NotRun, fmt, num
from ..style import new_fig

SECTION, NUMBER, FILE, TITLE = "Wall time per stage", None, "stage_graph.png", "Stage graph"
STATUS_COLOR = {"run": "#9fd89f", "skipped": "#cfe0f3", "not done": "#f3d0d0", "not recorded": "#eeeeee"}


def graph_nodes(c):
    """[(name, inputs)] of stages.json's graph, or NotRun for the old layout without one."""
    graph = c.stages.get("graph")
    if not isinstance(graph, list) or not graph:
        raise NotRun("stages.json has no \"graph\" (written before layout 2): the stage graph is not drawn; "
                     "the table below lists the stages")
    nodes = []
    for node in graph:
        if isinstance(node, dict) and isinstance(node.get("name"), str):
            inputs = [i for i in node.get("inputs") or [] if isinstance(i, str)]
            nodes.append((node["name"], inputs))
    if not nodes:
        raise NotRun("stages.json's graph names no stage")
    return nodes


def status_of(c, name):
    stages = c.stages.get("stages") if isinstance(c.stages.get("stages"), dict) else {}
    e = stages.get(name)
    if not isinstance(e, dict):
        return "not recorded", e
    if not e.get("done"):
        return "not done", e
    return (e.get("status") if e.get("status") in ("run", "skipped") else "not done"), e


def layers(nodes):
    """name -> column: the longest chain of inputs leading to the stage (inputs outside the graph ignored)."""
    inputs = dict(nodes)
    depth = {}

    def of(name, seen=()):
        if name not in depth:
            if name in seen:  # a cycle: drawn, not followed
                return 0
            depth[name] = 1 + max((of(i, seen + (name,)) for i in inputs.get(name, []) if i in inputs), default=-1)
        return depth[name]

    for name, _ in nodes:
        of(name)
    return depth


def draw(c):
    nodes = graph_nodes(c)
    depth = layers(nodes)
    columns = max(depth.values()) + 1
    rows_in = {}
    pos = {}
    for name, _ in nodes:
        col = depth[name]
        pos[name] = (col, rows_in.get(col, 0))
        rows_in[col] = rows_in.get(col, 0) + 1
    height = max(rows_in.values())
    fig, ax = new_fig(1, 1, max(8.0, 1.45 * columns), 0.95 * height + 0.9)
    a = ax[0][0]
    w, h = 0.78, 0.62
    centre = {n: (col, (height - 1) / 2 - (row - (rows_in[col] - 1) / 2)) for n, (col, row) in pos.items()}
    for name, inputs in nodes:
        for i in inputs:
            if i not in centre:
                continue
            (x0, y0), (x1, y1) = centre[i], centre[name]
            span = x1 - x0
            near = span <= 1  # a stage of the next column: dark and straight; a longer reach: light and bowed
            a.annotate("", xy=(x1 - w / 2, y1), xytext=(x0 + w / 2, y0),
                       arrowprops=dict(arrowstyle="-|>", color="0.3" if near else "0.65", lw=0.9 if near else 0.7,
                                       shrinkA=1, shrinkB=1, connectionstyle=f"arc3,rad={0.0 if near else -0.2}"))
    why = []
    for name, _ in nodes:
        status, e = status_of(c, name)
        x, y = centre[name]
        a.add_patch(FancyBboxPatch((x - w / 2, y - h / 2), w, h, boxstyle="round,pad=0.02,rounding_size=0.08",
                                   fc=STATUS_COLOR[status], ec="0.3", lw=0.8, zorder=3))
        wall = num(e.get("wall_s")) if isinstance(e, dict) else None
        detail = status + (f", {wall:.3g} s" if wall is not None and status != "not recorded" else "")
        a.text(x, y + 0.1, name, ha="center", va="center", fontsize=9, weight="bold", zorder=4)
        a.text(x, y - 0.14, detail, ha="center", va="center", fontsize=6.5, zorder=4)
        if isinstance(e, dict) and isinstance(e.get("why"), str) and e.get("why"):
            why.append(f"{name}: {e['why']}")
    for status, color in STATUS_COLOR.items():
        a.plot([], [], "s", ms=9, mfc=color, mec="0.3", ls="none", label=status)
    a.legend(fontsize=7, loc="upper center", ncol=4, bbox_to_anchor=(0.5, 0.0), frameon=False)
    a.set_xlim(-0.5, columns - 0.5)
    a.set_ylim(-0.5 - 0.05, height - 0.5 + 0.05)
    a.set_aspect("auto")
    a.axis("off")
    reasons = f" Why each stage ran (stages.json): {'; '.join(why)}." if why else ""
    return fig, ("The campaign's stages as stages.json's graph: an arrow from each stage a stage reads, left to right "
                 "in the order they can run; colour: the status of the last invocation (run, skipped: up to date, not "
                 f"done, or not recorded in the stages table), with its wall time; light bowed arrows reach past the next column.{reasons}"
                 f" {len(nodes)} stages, {sum(len(i) for _, i in nodes)} dependencies. Layout {fmt(c.stages.get('layout'))}.")
