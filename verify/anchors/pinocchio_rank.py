# The rank of Pinocchio's joint-torque regressor, stacked over 60 random states, for each robot
# of the reference data (the independent count the base parameters are checked against in
# generated/tests/base_parameters.rs). The model is built from the DH table as the Pinocchio
# anchor benchmark builds it.
#   python3 -m venv /tmp/pinenv && /tmp/pinenv/bin/pip install pin
#   /tmp/pinenv/bin/python verify/anchors/pinocchio_rank.py model/tests/data/rtb_reference.json
# Pinocchio 4.1.0 (pip `pin`), 2026-12-16: TwoLink 4, Puma560 36, Stanford 33, Panda 43.
import json, sys, numpy as np, pinocchio as pin
ref = json.load(open(sys.argv[1]))
def Rz(t): return pin.SE3(pin.utils.rotate('z', t), np.zeros(3))
def Rx(t): return pin.SE3(pin.utils.rotate('x', t), np.zeros(3))
def Tz(d): return pin.SE3(np.eye(3), np.array([0, 0, d]))
def Tx(a): return pin.SE3(np.eye(3), np.array([a, 0, 0]))
for name, r in ref.items():
    m = pin.Model(); m.gravity = pin.Motion(np.array(r["gravity"]), np.zeros(3))
    parent = 0; carry = pin.SE3.Identity(); mdh = r["convention"] == "modified"
    for i, l in enumerate(r["links"]):
        rev = l["joint"] == "revolute"; th = l["theta"] or 0.0
        if mdh:
            place = carry * Rx(l["alpha"]) * Tx(l["a"])
            place = place * Rz(l["offset"]) if rev else place * Rz(th) * Tz(l["offset"])
            after = Tz(l["d"]) if rev else pin.SE3.Identity()
        else:
            place = carry * Rz(l["offset"]) if rev else carry * Rz(th) * Tz(l["offset"])
            after = (Tz(l["d"]) if rev else pin.SE3.Identity()) * Tx(l["a"]) * Rx(l["alpha"])
        j = m.addJoint(parent, pin.JointModelRZ() if rev else pin.JointModelPZ(), place, "j%d" % i)
        I = np.array(l["inertia"])
        m.appendBodyToJoint(j, after.act(pin.Inertia(l["mass"], np.array(l["com"]), I)), pin.SE3.Identity())
        parent = j; carry = after
    d = m.createData(); rng = np.random.default_rng(7)
    rows = []
    for k in range(60):
        q, v, a = (rng.uniform(-2, 2, m.nv) for _ in range(3))
        rows.append(pin.computeJointTorqueRegressor(m, d, q, v, a).copy())
    W = np.vstack(rows)
    norms = np.linalg.norm(W, axis=0)
    # A column of rounding noise (cos(pi/2) = 6e-17 in a placement) is a zero column.
    W = np.where(norms > 1e-8 * norms.max(), W / np.maximum(norms, 1e-300), 0.0)
    s = np.linalg.svd(W, compute_uv=False)
    print(name, "n=%d" % m.nv, "columns=%d" % W.shape[1], "rank=%d" % int((s > 1e-8 * s[0]).sum()))
