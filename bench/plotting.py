"""The figures and Markdown tables of the generated docs pages, in one place:
bench/report.py (docs/performance.md) and bench/accuracy/plot.py
(docs/accuracy.md) draw with these, through matplotlib (python3-matplotlib,
or the project venv's libtofu[plot]).

A series is (label, color, linestyle, [(x, y), ...]); its points are joined
in the order given (the callers sort them), with a dot at each.
"""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402

# The same figure from the same numbers gives the same file: fixed ids, no
# date, text kept as text (searchable, small).
matplotlib.rcParams.update(
    {
        "svg.hashsalt": "libtofu",
        "svg.fonttype": "none",
        "font.family": "sans-serif",
        "font.size": 9,
        "axes.titlesize": 10,
    }
)

SOLID, DASHED, DOTTED = "-", (0, (6, 3)), (0, (2, 3))
MARKER_LINE = "#b07000"  # vertical reference lines (real time, a budget)


def markdown_table(header, rows):
    """A Markdown table: one header row, then each row's cells as str()."""
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(" --- " for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def figure(width_px, height_px, title, panels=1):
    """A figure of about width_px x height_px (at 100 dpi) with `panels` axes side by side."""
    fig, axes = plt.subplots(1, panels, figsize=(width_px / 100.0, height_px / 100.0), squeeze=False)
    fig.suptitle(title, fontsize=11)
    return fig, list(axes[0])


def loglog_panel(ax, title, series, xlabel, ylabel, vlines=(), legend=True):
    """One log-log panel: series as lines with dots, vlines = [(x, label)] dashed."""
    for label, color, style, pts in series:
        if not pts:
            continue
        xs, ys = zip(*pts)
        ax.plot(xs, ys, color=color, linestyle=style, linewidth=1.6, marker="o", markersize=3, label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    for n, (x, label) in enumerate(vlines):
        ax.axvline(x, color=MARKER_LINE, linestyle=(0, (4, 3)), linewidth=1.2)
        # labels alternate bottom and top, so two close lines stay readable
        y, va = (0.02, "bottom") if n % 2 == 0 else (0.98, "top")
        ax.text(x, y, " " + label, transform=ax.get_xaxis_transform(), color=MARKER_LINE, fontsize=8,
                ha="left", va=va)
    for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        if hi / lo < 100:  # under two decades: plain numbers, 1 2 5 of each decade labelled
            axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
            axis.set_minor_formatter(FuncFormatter(_one_two_five))
    ax.grid(True, which="major", color="#cccccc", linewidth=0.8)
    ax.grid(True, which="minor", color="#eeeeee", linewidth=0.5)
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if legend and any(pts for *_, pts in series):
        ax.legend(fontsize=8, loc="best", frameon=False)


def _one_two_five(v, _):
    lead = v / 10 ** math.floor(math.log10(v))
    return f"{v:g}" if abs(lead - 2) < 1e-6 or abs(lead - 5) < 1e-6 else ""


def save(fig, path, note=None):
    """Writes the figure (its format from the file name: .svg, .png) and closes it;
    note: a line of text under the panels."""
    if note:
        fig.text(0.5, 0.01, note, ha="center", va="bottom", fontsize=8, color="#555555")
    fig.tight_layout(rect=(0, 0.04 if note else 0, 1, 1))
    fig.savefig(path, metadata={"Date": None} if str(path).endswith(".svg") else None)
    plt.close(fig)
