#!/usr/bin/env python3
"""Plans Plan A, replays it in Bullet, validates it and plots the planned and the simulated path.

    PYTHONPATH=build/python examples/plan_and_plot.py [SCENE] [--seed N] [--out FIGURE.png]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

import graspless  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", default=str(ROOT / "assets" / "scenes" / "plan_a.json"))
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", default="plan_and_replay.png")
    args = parser.parse_args()

    scene = graspless.load_scene(args.scene)
    plan = graspless.plan(scene, seed=args.seed)
    if not plan.reached:
        raise SystemExit(f"no plan: {plan.reason}")
    trace = graspless.replay(plan)
    validation = graspless.validate(plan, trace)

    figure, (path_axes, force_axes) = plt.subplots(1, 2, figsize=(11, 4.5))
    path_axes.plot(plan.poses[:, 0], plan.poses[:, 1], label="plan (waypoints)")
    path_axes.plot(trace.simulated[:, 0], trace.simulated[:, 1], "--", label="replay (Bullet)")
    path_axes.set_aspect("equal")
    path_axes.set_xlabel("x")
    path_axes.set_ylabel("y")
    path_axes.legend()
    path_axes.set_title("validation " + ("passed" if validation.passed else "FAILED"))
    for finger in range(trace.normal_forces.shape[1]):
        force_axes.plot(trace.times, trace.normal_forces[:, finger], label=f"finger {finger}")
    force_axes.set_xlabel("t (s)")
    force_axes.set_ylabel("normal force")
    force_axes.legend()
    figure.tight_layout()
    figure.savefig(args.out, dpi=120)
    print(f"{len(plan)} waypoints, validation {'passed' if validation.passed else 'FAILED'}; "
          f"wrote {args.out}")
    if not validation.passed:
        print(validation.failures)
    return 0 if validation.passed else 1


if __name__ == "__main__":
    raise SystemExit(main())
