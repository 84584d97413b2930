#!/usr/bin/python3
"""The Python module against the command line: the same energy and gradient as `rbcshape
energy --json`, the same run as `rbcshape run`, and errors as Python exceptions carrying the
command line's file:line:key message. Usage: test_module.py RBCSHAPE_EXE SOURCE_DIR
(PYTHONPATH must hold the module: BUILD/python)."""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

import rbcshape

exe, src = sys.argv[1], sys.argv[2]
scene_file = os.path.join(src, "configs", "discocyte.toml")
failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


def cli_json(*args):
    p = subprocess.run([exe, *args], capture_output=True, text=True)
    assert p.returncode == 0, (args, p.returncode, p.stderr)
    return json.loads(p.stdout)


# Energy, gradient and terms at the start shape, pure laws (the CLI's default) and continued.
scene = rbcshape.load_scene(scene_file, set={"mesh.level": 3})
v, f = scene.mesh()
check(v.shape == (642, 3) and f.shape == (1280, 3) and f.min() == 0 and f.max() == 641,
      f"mesh(): {v.shape} vertices, {f.shape} faces")
for continued in (False, True):
    extra = ["--continued"] if continued else []
    ref = cli_json("energy", scene_file, "--set", "mesh.level=3", "--json", *extra)
    u, g, terms = scene.energy(continued=continued)
    check(g.shape == (642, 3), "gradient is N×3")
    worst = max(rel(u, ref["total"]), rel(np.abs(g).max(), ref["gradient_inf_norm"]),
                rel(np.linalg.norm(g), ref["gradient_2_norm"]),
                *(rel(terms[t["term"]], t["energy"]) for t in ref["terms"]))
    check(worst <= 1e-12 and len(terms) == len(ref["terms"]),
          f"energy(continued={continued}) equals `rbcshape energy --json`: worst {worst:.1e} (limit 1e-12)")
m = scene.measures()
worst = max(rel(m[k], ref["measures"][k]) for k in ref["measures"])
check(worst <= 1e-12, f"measures() equal the CLI's: worst {worst:.1e}")
# The gradient is the energy's: a central difference along a random direction.
rng = np.random.default_rng(1)
d = rng.standard_normal(v.shape)
h = 1e-6
fd = (scene.energy(v + h * d)[0] - scene.energy(v - h * d)[0]) / (2 * h)
check(rel(fd, float(np.sum(scene.energy(v)[1] * d))) < 1e-6, "gradient matches a central difference")

# A run: the same summary as the CLI's run folder (same code, one thread: the same bits).
with tempfile.TemporaryDirectory() as tmp:
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run([exe, "run", scene_file, "--set", "mesh.level=3", "--no-plot", "--quiet", "--out",
                        os.path.join(tmp, "cli")], env=env)
    check(p.returncode == 0, f"CLI run exits 0 (got {p.returncode})")
    cli = json.load(open(os.path.join(tmp, "cli", "summary.json")))
    py = rbcshape.run(rbcshape.load_scene(scene_file, set={"mesh.level": 3}), solver="lbfgs",
                      out=os.path.join(tmp, "py"))
    check(py["converged"] and py["evaluations"] == cli["evaluations"],
          f"run converges in the CLI's {cli['evaluations']} evaluations (got {py['evaluations']})")
    worst = max([rel(py["energy"]["total"], cli["energy"]["total"])] +
                [rel(py["measures"][k], cli["measures"][k]) for k in cli["measures"]])
    check(worst <= 1e-10, f"run's energy and measures equal the CLI's: worst {worst:.1e}")
    check(set(cli) <= set(py), f"run returns every summary.json key (missing {set(cli) - set(py)})")
    check(py["vertices"].shape == (642, 3) and len(py["history"]["delta_a"]) == len(py["history"]["iteration"]) > 2,
          "run returns the final vertices and the history columns")
    check(os.path.exists(os.path.join(tmp, "py", "summary.json")) and py.get("picture") == "shape.png",
          f"out=DIR writes the run folder with its picture (picture: {py.get('picture')})")

# Errors: the CLI's message, as rbcshape.InputError (a ValueError); bad values as TypeError.
try:
    rbcshape.load_scene(os.path.join(src, "tests", "data", "bad_unknown_key.toml"))
    check(False, "a bad config raises")
except rbcshape.InputError as e:
    check("bad_unknown_key.toml:4: key 'moduli.kss': unknown key" in str(e) and isinstance(e, ValueError),
          f"InputError carries file:line:key: {e}")
try:
    rbcshape.load_scene(scene_file, set={"moduli.kb": -1.0})
    check(False, "a negative modulus raises")
except rbcshape.InputError as e:
    check("moduli.kb" in str(e), f"--set errors name the key: {e}")
try:
    rbcshape.load_scene(scene_file, set={"mesh.level": {"a": 1}})
    check(False, "a dict value raises")
except TypeError as e:
    check("set: values must be" in str(e), f"bad value types raise TypeError: {e}")
try:
    scene.energy(np.zeros((3, 3)))
    check(False, "wrong-sized coordinates raise")
except ValueError as e:
    check("642×3" in str(e), f"wrong-sized coordinates raise ValueError: {e}")

print(f"{len(failures)} failures" if failures else "python module: all checks pass")
sys.exit(1 if failures else 0)
