"""Shared by the plot scripts of ibond run (plot_force_displacement.py, plot_snapshots.py)."""
import os


def save_atomically(fig, target, dpi=120):
    """Writes the figure to a temporary file next to target, then renames it over target (no half-written PNG)."""
    tmp = target + ".tmp.png"
    fig.savefig(tmp, dpi=dpi)
    os.replace(tmp, target)
