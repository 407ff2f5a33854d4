"""The Robotics Toolbox's numeric inverse kinematics on the joint values `cargo bench -p dh-verify
--bench ik` used: `robot.ets().ik_LM(T)` (its C++ Levenberg-Marquardt, with its defaults and then with
`tol=1e-10`) on the pose of
each, as the toolbox's own model computes it; prints the share solved (by the toolbox's flag,
and to 1e-9 m / 1e-9 rad by its own forward kinematics) and the median time per call, Python
call included.

    python3 -m venv /tmp/rtbenv && /tmp/rtbenv/bin/pip install roboticstoolbox-python
    cargo bench -p dh-verify --bench ik
    /tmp/rtbenv/bin/python3 verify/anchors/rtb_ik.py target/dh-ik-poses.json

The Puma 560 and the Panda are the toolbox's DH models (the bundled ones are made from them). The
UR5 is the toolbox's DH model (`models.DH.UR5`: the same lengths as the URDF imported for our
side, its own zero and frames; the URDF model needs a download), so its poses are those of the
same joint values in its own model.
"""

import json
import sys
import time

import numpy as np
import roboticstoolbox as rtb


def rotation_angle(r):
    c = (np.trace(r) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def run(name, robot, qs, **kwargs):
    ets = robot.ets()
    times, flagged, exact = [], 0, 0
    for q in qs:
        q = np.array(q[: ets.n])
        want = ets.eval(q)
        start = time.perf_counter()
        sol = ets.ik_LM(want, **kwargs)
        times.append((time.perf_counter() - start) * 1e6)
        if sol.success:
            flagged += 1
            got = ets.eval(sol.q)
            dp = np.linalg.norm(got[:3, 3] - want[:3, 3])
            da = rotation_angle(want[:3, :3] @ got[:3, :3].T)
            if dp <= 1e-9 and da <= 1e-9:
                exact += 1
    times.sort()
    n = len(qs)
    label = f"{name} {kwargs}" if kwargs else name
    print(
        f"rtb/{label:<24} solved (its flag) {100 * flagged / n:6.2f}%  to 1e-9 {100 * exact / n:6.2f}%"
        f"  median {times[n // 2]:7.2f} µs  p90 {times[n * 9 // 10]:7.2f} µs"
    )


def main():
    poses = json.load(open(sys.argv[1] if len(sys.argv) > 1 else "target/dh-ik-poses.json"))
    # The toolbox's defaults (tolerance 1e-6), then at the tolerance our side solves to.
    for kwargs in [{}, {"tol": 1e-10}]:
        run("puma560", rtb.models.DH.Puma560(), poses["puma560"], **kwargs)
        run("ur5", rtb.models.DH.UR5(), poses["ur5"], **kwargs)
        run("panda", rtb.models.DH.Panda(), poses["panda"], **kwargs)


if __name__ == "__main__":
    main()
