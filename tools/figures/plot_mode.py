#!/usr/bin/python3
"""Draws the softest mode of a stability certificate: the end shape displaced by −a and +a along
the mode (a = 0.15 of the cell's radius at the vertex that moves most), coloured by the mode's
normal component (red outwards, blue inwards), and the cross-sections of both beside the
undisplaced one. The title gives the normal part's share of the mode: a mode that is mostly
tangential (a twist, a shear) hardly shows in the outline.

Usage: tools/figures/plot_mode.py mode.vtp mode.png [eigenvalue]
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from shapes_lib import draw_3d, np, plt  # noqa: E402


def read_mode(path):
    text = open(path).read()
    arrays = {}
    for m in re.finditer(r'<DataArray[^>]*Name="([^"]+)"[^>]*>(.*?)</DataArray>', text, re.S):
        arrays[m.group(1)] = np.array(m.group(2).split(), dtype=float)
    x = arrays["Points"].reshape(-1, 3)
    return x, arrays["connectivity"].astype(int).reshape(-1, 3), arrays["softest_mode"].reshape(-1, 3)


def vertex_normals(x, faces):
    n = np.zeros_like(x)
    fn = np.cross(x[faces[:, 1]] - x[faces[:, 0]], x[faces[:, 2]] - x[faces[:, 0]])
    for k in range(3):
        np.add.at(n, faces[:, k], fn)
    return n / np.linalg.norm(n, axis=1)[:, None]


def main():
    x, faces, mode = read_mode(sys.argv[1])
    title = "softest mode"
    if len(sys.argv) > 3:
        title += f", λ = {float(sys.argv[3]):.4g} ε/µm²"
    c = x - x.mean(axis=0)
    w, v = np.linalg.eigh(c.T @ c)
    frame = v[:, [2, 1, 0]]  # x widest, z the axis of a disc
    radius = np.sqrt(w.max() / len(x)) * np.sqrt(2)
    amp = 0.15 * radius
    normal = np.sum(mode * vertex_normals(x, faces), axis=1)
    share = np.sum(normal**2) / np.sum(mode**2)
    title += f"; normal part {100 * share:.0f} % of |mode|², the rest tangential"
    fig = plt.figure(figsize=(14, 4.8))
    for k, sign in enumerate((-1, 1)):
        y = (c + sign * amp * mode) @ frame
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        draw_3d(ax, y, faces, sign * normal, 1.0, elev=20, azim=-90)
        ax.set_title(f"{'−' if sign < 0 else '+'}{amp:.2f} µm along the mode")
    ax = fig.add_subplot(1, 3, 3)
    for sign, colour in ((-1, "tab:blue"), (0, "k"), (1, "tab:red")):
        y = (c + sign * amp * mode) @ frame
        band = np.abs(y[:, 1]) < 0.15
        ax.scatter(y[band, 0], y[band, 2], s=4, color=colour, label={-1: "−", 0: "end state", 1: "+"}[sign])
    ax.set_aspect("equal")
    ax.set_xlabel("x (µm)"), ax.set_ylabel("z (µm)")
    ax.set_title("cross-section |y| < 0.15 µm")
    ax.legend(loc="upper right", fontsize=8)
    fig.suptitle(title + "\n(colour: the displacement's normal component, red outwards, blue inwards)")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
