"""graspless: plans for sliding an object with fingertips, checked in a physics replay.

    import graspless
    scene = graspless.load_scene("assets/scenes/plan_a.json")    # or graspless.scene(dict)
    plan = graspless.plan(scene, seed=1)                          # GMRRT, fast profile
    trace = graspless.replay(plan)                                # Bullet
    validation = graspless.validate(plan, trace)
    print(validation.passed, plan.poses.shape, trace.simulated.shape)

Bad input raises graspless.InputError (a ValueError) with the message the command line prints.
The file formats are described in docs/formats.md, the model in docs/mechanics.md.
"""

import json as _json

from ._graspless import (  # noqa: F401  (the public API)
    InputError,
    Plan,
    Scene,
    Trace,
    Validation,
    __version__,
    check_plan,
    load_plan,
    load_scene,
    load_trace,
    plan,
    render,
    replay,
    save_plan,
    save_trace,
    validate,
)
from . import _graspless


def scene(description, source="<dict>"):
    """A scene from a dict with the keys of a scene file (missing keys take their defaults)."""
    return _graspless.scene_from_json(_json.dumps(description), source)


def stability(scene, pose, step, fingers):
    """z of one quasi-static step, as `graspless stability --json` reports it.

    fingers: (face, u, v) or (face, u, v, mode) with mode "position", "force" or None (the
    control-mode rules choose). Returns {"z", "feasible", "fingers": [{"mode", "normal_force"}]}.
    """
    normalized = [tuple(f) + (None,) * (4 - len(f)) for f in fingers]
    return _json.loads(_graspless.stability(scene, tuple(pose), tuple(step), normalized))


def as_dict(document):
    """A Scene, Plan, Trace or Validation as the dict its file holds."""
    return _json.loads(document.to_json())
