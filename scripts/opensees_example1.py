"""Example-1 in OpenSees, for scripts/bench-opensees.sh (issue 14): the same beam, mesh, step
and Newmark parameters as scenarios/example1-continuous.toml, the 70 kg mass crossing the
10 m span in 3 s as a moving FORCE (OpenSees has no moving mass): each node carries the weight
-m g times its linear hat function at the load's position, one Path time series per node, so
that OpenSees steps the whole run inside one analyze() call. Prints the wall times (model
building, static self-weight, transient analysis, whole process) and the minimum mid-span
deflection, as JSON on one line.
"""

import json
import sys
import time

t_process = time.perf_counter()
import openseespy.opensees as ops  # noqa: E402

L, N = 10.0, int(sys.argv[1]) if len(sys.argv) > 1 else 200
E, RHO, A, I = 206.8e9, 7820.0, 9.0024e-4, 1.04e-6
M, G, TM, DT = 70.0, 9.81, 3.0, 1e-3
GAMMA = 0.005  # the paper's amplitude decay: Newmark delta = 1/2 + gamma, alpha = (1+gamma)^2/4
h = L / N

t0 = time.perf_counter()
ops.wipe()
ops.model("basic", "-ndm", 2, "-ndf", 3)
for i in range(N + 1):
    ops.node(i, i * h, 0.0)
ops.fix(0, 1, 1, 0)  # pin at A
ops.fix(N, 0, 1, 0)  # roller at B
ops.geomTransf("Linear", 1)
for e in range(N):
    ops.element("elasticBeamColumn", e, e, e + 1, A, E, I, 1, "-mass", RHO * A, "-cMass")

# self-weight as element loads, applied statically first (solver.initial = "static")
ops.timeSeries("Constant", 1)
ops.pattern("Plain", 1, 1)
ops.eleLoad("-ele", *range(N), "-type", "-beamUniform", -RHO * A * G)
ops.system("BandGeneral")
ops.numberer("RCM")
ops.constraints("Plain")
ops.integrator("LoadControl", 1.0)
ops.algorithm("Linear")
ops.analysis("Static")
t1 = time.perf_counter()
ops.analyze(1)
ops.loadConst("-time", 0.0)
t2 = time.perf_counter()

# the moving weight: node j's share is a hat in time around t_j = x_j / v
v = L / TM
for j in range(N + 1):
    tj = j * h / v
    pts_t = [max(tj - h / v, 0.0), tj, min(tj + h / v, TM)]
    pts_v = [0.0 if j > 0 else 1.0, 1.0, 0.0 if j < N else 1.0]
    if j == 0:
        pts_t, pts_v = [0.0, h / v], [1.0, 0.0]
    elif j == N:
        pts_t, pts_v = [TM - h / v, TM], [0.0, 1.0]
    ops.timeSeries("Path", 100 + j, "-time", *pts_t, "-values", *pts_v)
    ops.pattern("Plain", 100 + j, 100 + j)
    ops.load(j, 0.0, -M * G, 0.0)

ops.wipeAnalysis()
ops.system("BandGeneral")
ops.numberer("RCM")
ops.constraints("Plain")
ops.integrator("Newmark", 0.5 + GAMMA, 0.25 * (1.0 + GAMMA) ** 2)
ops.algorithm("Linear", "-factorOnce")
ops.analysis("Transient")
mid = N // 2
steps = int(round(TM / DT))
w_min = ops.nodeDisp(mid, 2)
t3 = time.perf_counter()
# one analyze() call per step, to read the mid-span deflection as the run goes (as moving-mass
# does at every step)
for _ in range(steps):
    if ops.analyze(1, DT) != 0:
        sys.exit("OpenSees analysis failed")
    w_min = min(w_min, ops.nodeDisp(mid, 2))
t4 = time.perf_counter()
print(
    json.dumps(
        {
            "elements": N,
            "steps": steps,
            "build_s": t1 - t0,
            "static_s": t2 - t1,
            "transient_s": t4 - t3,
            "process_s": t4 - t_process,
            "min_midspan_deflection_m": w_min,
        }
    )
)
