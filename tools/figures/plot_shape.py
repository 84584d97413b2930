#!/usr/bin/python3
"""Draws a final shape coloured by curvature (side and top views; blue negative, red positive,
like the paper's Fig. 8) from a run's final.vtp.

Usage: tools/figures/plot_shape.py final.vtp shape.png
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from shapes_lib import draw_3d, np, plt, principal_frame, read_vtp  # noqa: E402


def main():
    x, faces, curv = read_vtp(sys.argv[1])
    x = principal_frame(x)
    lim = max(np.percentile(np.abs(curv[faces].mean(axis=1)), 98), 1e-12)
    fig = plt.figure(figsize=(14, 4.8))
    for k, (title, elev) in enumerate([("side view (tilted 20°)", 20), ("top view", 90)]):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        draw_3d(ax, x, faces, curv, lim, elev=elev, azim=-90)
        ax.set_title(title)
    # Cross-section through the axis: the outline that shows dimples and cups.
    ax = fig.add_subplot(1, 3, 3)
    band = np.abs(x[:, 1]) < 0.15
    ax.scatter(x[band, 0], x[band, 2], c=curv[band], cmap="bwr", vmin=-lim, vmax=lim, s=6)
    ax.set_aspect("equal")
    ax.set_xlabel("x (µm)"), ax.set_ylabel("z (µm)")
    ax.set_title("cross-section |y| < 0.15 µm")
    sm = plt.cm.ScalarMappable(cmap="bwr", norm=plt.Normalize(-lim, lim))
    fig.colorbar(sm, ax=fig.axes, shrink=0.6, label="mean edge curvature m = 2H (1/µm)")
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
