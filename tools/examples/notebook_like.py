#!/usr/bin/python3
"""What a notebook session with rbcshape looks like: load the discocyte scene, relax it, plot
the area difference ΔA against the iteration from the returned history, and, if SciPy is
installed, relax the same energy with scipy.optimize's L-BFGS-B for comparison.

    PYTHONPATH=build/python tools/examples/notebook_like.py [--level 4] [--out discocyte_da.png]

(an installed package: PYTHONPATH=<prefix>/lib/python3/dist-packages). Units: µm, ε."""
import argparse
import os
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import rbcshape  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
ap.add_argument("--scene", default=os.path.join(here, "..", "..", "configs", "discocyte.toml"))
ap.add_argument("--level", type=int, default=4)
ap.add_argument("--out", default="discocyte_da.png")
args = ap.parse_args()

scene = rbcshape.load_scene(args.scene, set={"mesh.level": args.level})
v, f = scene.mesh()
print(f"rbcshape {rbcshape.__version__}: {len(v)} vertices, {len(f)} faces")
u0 = scene.energy()[0]
r = rbcshape.run(scene)
h = r["history"]
print(f"lbfgs: {r['stop_reason']} after {r['evaluations']} evaluations, {r['wall_time_s']:.2f} s; "
      f"U {u0:.1f} → {r['energy']['total']:.3f} ε, ΔA = {r['measures']['delta_a']:.4f} µm²")

fig, ax = plt.subplots(figsize=(5, 3.2))
ax.plot(h["iteration"], h["delta_a"], label="rbcshape lbfgs")
ax.axhline(scene.measures(r["vertices"])["delta_a"], color="0.6", lw=0.8, ls=":")
ax.set_xlabel("iteration")
ax.set_ylabel("ΔA [µm²]")

try:
    from scipy.optimize import minimize
except ImportError:
    print("scipy not installed: no comparison with scipy.optimize")
else:
    # The continued laws are finite everywhere, so an unconstrained method may step anywhere.
    das = []

    def fun(x):
        u, g, _ = scene.energy(x.reshape(-1, 3), continued=True)
        return u, g.ravel()

    t = time.perf_counter()
    s = minimize(fun, v.ravel(), jac=True, method="L-BFGS-B", options={"maxiter": 20000, "gtol": 1e-6},
                 callback=lambda x: das.append(scene.measures(x.reshape(-1, 3))["delta_a"]))
    print(f"scipy L-BFGS-B: {s.message} after {s.nfev} evaluations, {time.perf_counter() - t:.2f} s; "
          f"U {s.fun:.3f} ε, ΔA = {das[-1]:.4f} µm²")
    ax.plot(range(1, len(das) + 1), das, label="scipy L-BFGS-B")

ax.legend()
fig.tight_layout()
fig.savefig(args.out, dpi=150)
print(f"picture: {args.out}")
