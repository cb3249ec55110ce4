"""Figures in the style of the dissertation's, readable at a glance."""

from __future__ import annotations

import itertools

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"air": "tab:blue", "vacuum": "tab:green", "linear": "tab:blue",
          "quadratic": "tab:green"}
LINESTYLES = {"air": "-", "vacuum": "--", "linear": "-", "quadratic": "--"}


def figure(rows: int, columns: int = 1, *, width: float = 6.4, height: float = 2.6,
           sharex: bool = True):
    fig, axes = plt.subplots(rows, columns, figsize=(width, height * rows), sharex=sharex,
                             squeeze=False)
    return fig, axes.ravel()


def cycle():
    """An endless iterator of distinct line colours."""
    return itertools.cycle(["tab:blue", "tab:green", "tab:red", "tab:purple", "tab:orange",
                            "tab:brown"])


def finish(fig, title: str) -> None:
    fig.suptitle(title, fontsize=11)
    for ax in fig.axes:
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    fig.tight_layout()


def close(fig) -> None:
    plt.close(fig)
