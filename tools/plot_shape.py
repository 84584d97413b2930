#!/usr/bin/python3
"""Draws a final shape coloured by curvature (side and top views; blue negative, red positive,
like the paper's Fig. 8) from a run's final.vtp.

Usage: tools/plot_shape.py final.vtp shape.png
"""
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402


def read_vtp(path):
    text = open(path).read()
    arrays = {}
    for m in re.finditer(r'<DataArray[^>]*Name="([^"]+)"[^>]*>(.*?)</DataArray>', text, re.S):
        arrays[m.group(1)] = np.array(m.group(2).split(), dtype=float)
    return arrays["Points"].reshape(-1, 3), arrays["connectivity"].astype(int).reshape(-1, 3), arrays["curvature"]


def principal_frame(x):
    c = x - x.mean(axis=0)
    w, v = np.linalg.eigh(c.T @ c)
    return c @ v[:, [2, 1, 0]]  # x: widest, z: the symmetry axis (least spread)


def main():
    x, faces, curv = read_vtp(sys.argv[1])
    x = principal_frame(x)
    face_curv = curv[faces].mean(axis=1)
    lim = max(np.percentile(np.abs(face_curv), 98), 1e-12)
    colours = plt.cm.bwr((np.clip(face_curv / lim, -1, 1) + 1) / 2)
    fig = plt.figure(figsize=(14, 4.8))
    r = 0.62 * np.abs(x).max()
    for k, (title, elev, azim) in enumerate([("side view (tilted 20°)", 20, -90), ("top view", 90, -90)]):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        ax.add_collection3d(Poly3DCollection(x[faces], facecolors=colours, edgecolor="none"))
        ax.set_xlim(-r, r), ax.set_ylim(-r, r), ax.set_zlim(-r, r)
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=elev, azim=azim)
        ax.set_axis_off()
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
