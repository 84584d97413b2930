#!/usr/bin/python3
"""Golden summaries: small scenes (levels 2-3, seconds each) whose summary.json observables must
match the committed tests/golden/NAME.json within the tolerances stated there, so that any change
in behaviour shows up as a failing test and, once accepted, as a visible diff of those files.

Each golden file: {"args": [...rbcshape run arguments...], "tolerance": {"relative": r,
"absolute": a}, "exit_code": c, "stop_reason": s, "observables": {key: value}} where the
observables are energy.* and measures.* of summary.json. The values were produced by the code at
the commit that wrote them and checked against the paper's discocyte where they overlap
(docs/model.md §11: ΔA 0.172, ΔA' 0.254, V 93.48 within 1-2 %); what the test guards is that
they do not move.

Usage: check_golden.py RBCSHAPE CONFIGS_DIR [--regenerate]
"""
import json
import os
import subprocess
import sys
import tempfile

exe, configs = sys.argv[1], sys.argv[2]
regenerate = "--regenerate" in sys.argv
here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "golden")
failures = checked = 0
for name in sorted(f[:-5] for f in os.listdir(here) if f.endswith(".json")):
    path = os.path.join(here, name + ".json")
    g = json.load(open(path))
    with tempfile.TemporaryDirectory() as out:
        args = [a.replace("{configs}", configs) for a in g["args"]]
        rc = subprocess.run([exe, "run", *args, "--out", out, "--quiet", "--no-plot"]).returncode
        s = json.load(open(os.path.join(out, "summary.json")))
    now = {f"energy.{k}": v for k, v in s["energy"].items()}
    now.update({f"measures.{k}": v for k, v in s["measures"].items() if isinstance(v, (int, float))})
    if regenerate:
        g.update(exit_code=rc, stop_reason=s["stop_reason"], observables=now)
        with open(path, "w") as f:
            json.dump(g, f, indent=2)
            f.write("\n")
        print(f"{name}: regenerated")
        continue
    bad = []
    if rc != g["exit_code"] or s["stop_reason"] != g["stop_reason"]:
        bad.append(f"exit {rc} ({s['stop_reason']}), expected {g['exit_code']} ({g['stop_reason']})")
    rel, ab = g["tolerance"]["relative"], g["tolerance"]["absolute"]
    # An energy term is compared relative to the total energy, not to itself: the penalties on A, V
    # and ΔA are small residues of the stop point, and the last bits of libm (its FMA and non-FMA
    # paths differ between CPUs) moved the level-3 discocyte's volume energy by 4.6e-6 of itself,
    # 5e-9 of the total, between two machines of this kind building and running the same commit.
    total = abs(g["observables"].get("energy.total", 0))
    # The mirror asymmetry (a distance over the diameter) of a symmetric end state is zero but for
    # the stop point's residue, and that residue is all a relative comparison would guard: the
    # level-2 deflated sphere's moved from 2.2e-8 to 3.3e-9 when Φ's series became a table, every
    # other observable within 1e-6. It is compared in units of the diameter: a millionth is symmetric.
    for k, want in g["observables"].items():
        got = now.get(k)
        scale = max(abs(want), total) if k.startswith("energy.") else abs(want)
        if k == "measures.mirror_asymmetry":
            scale = 1.0
        if got is None or abs(got - want) > ab + rel * scale:
            bad.append(f"{k}: {got} against {want}")
    checked += 1
    failures += bool(bad)
    print(f"{name}: {'ok' if not bad else 'CHANGED'} ({len(g['observables'])} observables)")
    for b in bad:
        print("   ", b)
if not regenerate:
    print(f"golden: {checked - failures} passed, {failures} failed")
    sys.exit(1 if failures else 0)
