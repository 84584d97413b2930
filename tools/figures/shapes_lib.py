"""Shared by the figure scripts in tools/: reading run folders and sweep results, and drawing a
shape coloured by curvature (blue negative, red positive, as in the paper's figures)."""
import csv
import json
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported for the scripts)
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402


def read_vtp(path):
    """Points (N×3), faces (M×3) and per-vertex curvature m = 2H of a run's final.vtp."""
    text = open(path).read()
    arrays = {}
    for m in re.finditer(r'<DataArray[^>]*Name="([^"]+)"[^>]*>(.*?)</DataArray>', text, re.S):
        arrays[m.group(1)] = np.array(m.group(2).split(), dtype=float)
    return arrays["Points"].reshape(-1, 3), arrays["connectivity"].astype(int).reshape(-1, 3), arrays["curvature"]


def principal_frame(x):
    """Coordinates about the centroid in the principal frame: x widest, z the least spread (the
    axis of a disc or cup), with z flipped so that a cup opens upwards."""
    c = x - x.mean(axis=0)
    w, v = np.linalg.eigh(c.T @ c)
    p = c @ v[:, [2, 1, 0]]
    if np.mean(p[:, 2] ** 3) > 0:  # the heavier tail (a cup's bottom) goes down
        p[:, 2] *= -1
        p[:, 1] *= -1  # keep the frame right-handed
    return p


def read_results(path):
    """Rows of a sweep's results.csv as dicts (comment lines skipped)."""
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def read_summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def curvature_colours(curv, faces, lim):
    face = curv[faces].mean(axis=1)
    return plt.cm.bwr((np.clip(face / lim, -1, 1) + 1) / 2)


def draw_3d(ax, x, faces, curv, lim=1.5, elev=20, azim=-60, r=None):
    """The surface on a 3D axis, equal scaling, no axes."""
    ax.add_collection3d(Poly3DCollection(x[faces], facecolors=curvature_colours(curv, faces, lim), edgecolor="none"))
    r = r or 0.62 * np.abs(x).max()
    ax.set_xlim(-r, r), ax.set_ylim(-r, r), ax.set_zlim(-r, r)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=elev, azim=azim)
    ax.set_axis_off()


def draw_section(ax, x, curv, lim=1.5, band=0.15, r=None):
    """The y = 0 cross-section (|y| < band), coloured by curvature."""
    sel = np.abs(x[:, 1]) < band
    # A thin dark edge keeps the nearly flat (white) parts of the outline visible.
    ax.scatter(x[sel, 0], x[sel, 2], c=curv[sel], cmap="bwr", vmin=-lim, vmax=lim, s=5, edgecolors="#444444",
               linewidths=0.2)
    ax.set_aspect("equal")
    if r:
        ax.set_xlim(-r, r), ax.set_ylim(-r, r)
    ax.set_xticks([]), ax.set_yticks([])


def load_shape(run_dir):
    x, faces, curv = read_vtp(os.path.join(run_dir, "final.vtp"))
    return principal_frame(x), faces, curv


# One colour per shape class, from the deepest stomatocyte (blue) through the discocyte (green)
# to the most crenated echinocyte (red); shapes outside the S-D-E series are grey.
CLASS_ORDER = ["S IV", "S III", "S II", "S I", "D", "E I", "E II", "E III", "E IV", "sphere", "convex",
               "double invagination", "polygonal plate", "crumpled"]
CLASS_COLOURS = {"S IV": "#08306b", "S III": "#2171b5", "S II": "#6baed6", "S I": "#c6dbef", "D": "#41ab5d",
                 "E I": "#fee391", "E II": "#fdae6b", "E III": "#e6550d", "E IV": "#a63603", "sphere": "#bdbdbd",
                 "convex": "#969696", "double invagination": "#636363", "polygonal plate": "#d9d9d9",
                 "crumpled": "#000000"}
