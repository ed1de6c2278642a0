import subprocess

import gaitdesign

# A sweep of the walking force, solved in memory: no file is written.
library = {
    "library": "sweep",
    "ocp": {"intervals": 40},
    "analysis": {"resonance": {"points": 0}, "floquet": False, "margins": False},
    "animation": {"cycles": 0},
    "gaits": [{"name": "walk", "type": "walking", "alpha": 0.4,
               "sweep": {"F_w": [50, 75, 100, 125, 150]}}],
}
res = gaitdesign.run(library)
force = res.column("F_max")  # N, one per gait
omega = {k: res.column(k) for k in ("omega_lin", "omega_ql", "omega_nl", "omega_opt")}
print(res.units["omega_opt"], omega["omega_opt"])

# The four frequencies against the force, drawn by gnuplot from the arrays.
script = "set terminal dumb 79 24\nset xlabel 'F_w (N)'\nset key left\nplot "
script += ", ".join("'-' with linespoints title '%s'" % k for k in omega) + "\n"
for w in omega.values():
    script += "".join("%g %g\n" % p for p in zip(force, w)) + "e\n"
print(subprocess.run(["gnuplot"], input=script, capture_output=True, text=True).stdout)
