"""Figures of logged signals over time, with the tree's active node shaded behind them.

Like the thesis' force plots with the HMM state as background colour (Figs.
5.9, 6.5, 8.5, 8.8): one panel per signal on a shared time axis, and behind
every panel a band per interval during which a leaf was the active one (the
first running skill, planner or condition, depth first), coloured per node
and named in the legend.
"""

from __future__ import annotations

import difflib
from pathlib import Path

from tactree.errors import TactreeError
from tactree.trees.record import RunRecord

__all__ = ["plot_signals", "check_signals"]


def check_signals(record: RunRecord, signals: list[str]) -> None:
    """Raise a :class:`TactreeError` naming each unknown signal, with the closest known names."""
    known = record.signal_names()
    for name in signals:
        if name not in known:
            close = difflib.get_close_matches(name, known, n=3, cutoff=0.4)
            hint = f"; did you mean {', '.join(close)}?" if close else "; `tactree plot LOG --list` lists them"
            raise TactreeError(f"{record.source}: no signal `{name}` in this log{hint}")


def plot_signals(record: RunRecord, signals: list[str], output: Path, shade: bool = True, title: str | None = None) -> None:
    """Draw ``signals`` of ``record`` into ``output`` (PNG, SVG or PDF by suffix)."""
    if not signals:
        raise TactreeError("no signal to plot: give --signal NAME (tactree plot LOG --list lists them)")
    check_signals(record, signals)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    fig, axes = plt.subplots(len(signals), 1, sharex=True, figsize=(10, 2.0 * len(signals) + 0.8), squeeze=False)
    spans = record.active_spans() if shade else []
    palette = plt.get_cmap("tab20").colors
    colours: dict[int, tuple[float, ...]] = {}
    for node in dict.fromkeys(n for _, _, n in spans):
        colours[node] = palette[len(colours) % len(palette)]
    for ax, name in zip(axes[:, 0], signals, strict=True):
        for start, end, node in spans:
            ax.axvspan(start, end, color=colours[node], alpha=0.25, lw=0)
        ts, vs = record.series(name)
        ax.plot(ts, vs, color="black", lw=1.0)
        ax.set_title(name, fontsize=8, loc="left")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("run time [s]")
    right = 1.0
    if colours:
        handles = [Patch(color=c, alpha=0.4, label=record.nodes[n]["label"]) for n, c in colours.items()]
        fig.legend(handles=handles, loc="center right", fontsize=7, frameon=False, title="active node", title_fontsize=8)
        right = 0.78
    fig.suptitle(title or f"{record.tree.get('name', '')} — {Path(record.source).name}", fontsize=9)
    fig.tight_layout(rect=(0, 0, right, 1))
    try:
        fig.savefig(output, dpi=130)
    except (OSError, ValueError) as exc:
        raise TactreeError(f"{output}: cannot write the figure: {exc}") from None
    finally:
        plt.close(fig)
