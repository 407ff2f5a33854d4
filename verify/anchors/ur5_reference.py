"""A UR5 for the two anchor benchmarks: its DH table, and reference states from Pinocchio's own
URDF parser.

Both anchors (Pinocchio, CasADi's generated C) build their robots from a reference file in the
format of rtb_reference.json: a DH table per robot and states to check each function against.
That file has no UR5. This script adds one: the DH table is `verify/benches/ur5.toml` (what
`dh-verify import` writes from `urdf/tests/data/ur5_robot.urdf`), and the states come from
Pinocchio's model of the URDF itself, not from the table, so the anchors' check of their UR5
is also a check of the import.

The table leaves out the spec's `[base]` and `[tool]`, which the anchors' builders do not read:
the base turns about the vertical only (gravity is the same in it), so the joint-space dynamics
are the URDF's; the forward kinematics and the Jacobian are of the last DH frame's origin in
the DH base frame, and the states' `T` and `J0` are computed for that point and frame.

usage: python ur5_reference.py REFERENCE.json OUT.json [SPEC.toml URDF]
  (run from the project root with the Pinocchio anchor's venv, /tmp/pinenv/bin/python; writes
  REFERENCE's robots and the UR5 to OUT)
"""
import json
import sys
import tomllib

import numpy as np
import pinocchio as pin


def inertia_matrix(v):
    """[ixx, iyy, izz, ixy, ixz, iyz] (the spec's order) as a symmetric 3×3 list."""
    xx, yy, zz, xy, xz, yz = v
    return [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]


def placement(table):
    """The SE3 of a spec's `xyz` and `rpy` (URDF's fixed-axis roll, pitch, yaw)."""
    return pin.SE3(pin.rpy.rpyToMatrix(*table.get("rpy", [0.0, 0.0, 0.0])), np.array(table.get("xyz", [0.0, 0.0, 0.0])))


def dh_robot(spec):
    """The spec's DH table in the reference file's format."""
    if spec.get("convention") != "modified":
        sys.exit("ur5_reference.py: expected the modified convention dh-verify import writes")
    links = []
    for l in spec["link"]:
        if l.get("joint", "revolute") != "revolute" or "motor" in l or "friction" in l:
            sys.exit("ur5_reference.py: expected revolute rigid links only")
        links.append({
            "a": l.get("a", 0.0), "alpha": l.get("alpha", 0.0), "d": l.get("d", 0.0),
            "offset": l.get("offset", 0.0), "joint": "revolute", "theta": None,
            "mass": l.get("mass", 0.0), "com": l.get("com", [0.0, 0.0, 0.0]),
            "inertia": inertia_matrix(l.get("inertia", [0.0] * 6)),
            "qlim": l.get("limits", [-np.pi, np.pi]),
        })
    return {"convention": "modified", "gravity": spec.get("gravity", [0.0, 0.0, -9.81]), "links": links, "states": []}


def states(urdf, spec, count=8, seed=11):
    """Reference states of the URDF's model: torques, M, C, G, and the pose and Jacobian of the
    DH chain's last frame in the DH base frame."""
    model = pin.buildModelFromUrdf(urdf)
    if model.nq != len(spec["link"]):
        sys.exit(f"ur5_reference.py: the URDF has {model.nq} joints, the spec {len(spec['link'])}")
    data = model.createData()
    base, tool = placement(spec.get("base", {})), placement(spec.get("tool", {}))
    if abs(base.rotation[2, 2] - 1.0) > 1e-12:
        sys.exit("ur5_reference.py: the base must turn about the vertical only (gravity unchanged)")
    tip = model.getFrameId("tool0")
    # The last DH frame rides on tool0's joint, at tool0's placement less the spec's tool.
    frame = model.frames[tip]
    dh_tip = model.addFrame(pin.Frame("dh_tip", frame.parentJoint, tip, frame.placement * tool.inverse(), pin.FrameType.OP_FRAME))
    data = model.createData()
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        q, qd, qdd = (rng.uniform(-2.0, 2.0, model.nq) for _ in range(3))
        tau = pin.rnea(model, data, q, qd, qdd).copy()
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        c = pin.computeCoriolisMatrix(model, data, q, qd).copy()
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        pin.framesForwardKinematics(model, data, q)
        pose = base.inverse() * data.oMf[dh_tip]
        j = pin.computeFrameJacobian(model, data, q, dh_tip, pin.LOCAL_WORLD_ALIGNED)
        r0 = base.rotation.T
        j0 = np.vstack([r0 @ j[:3], r0 @ j[3:]])
        out.append({"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "T": pose.homogeneous.tolist(),
                    "J0": j0.tolist(), "M": m.tolist(), "C": c.tolist(), "G": g.tolist(), "tau": tau.tolist()})
    return out


def main():
    if len(sys.argv) not in (3, 5):
        sys.exit(__doc__)
    reference, out = sys.argv[1], sys.argv[2]
    spec_path, urdf = (sys.argv[3], sys.argv[4]) if len(sys.argv) == 5 else ("verify/benches/ur5.toml", "urdf/tests/data/ur5_robot.urdf")
    robots = json.load(open(reference))
    spec = tomllib.load(open(spec_path, "rb"))
    ur5 = dh_robot(spec)
    ur5["states"] = states(urdf, spec)
    robots["UR5"] = ur5
    json.dump(robots, open(out, "w"))
    print(f"wrote {out}: {', '.join(robots)}", file=sys.stderr)


if __name__ == "__main__":
    main()
