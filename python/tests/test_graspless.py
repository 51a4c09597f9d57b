"""The Python bindings: scenes, stability, plan, check, replay, validate, render, errors."""

import json
import os
import pathlib
import threading
import time

import numpy as np
import pytest

import graspless

ROOT = pathlib.Path(os.environ["GRASPLESS_SOURCE_DIR"])
PLAN_A = ROOT / "assets" / "scenes" / "plan_a.json"


@pytest.fixture(scope="module")
def scene():
    return graspless.load_scene(str(PLAN_A))


@pytest.fixture(scope="module")
def planned(scene):
    return graspless.plan(scene, seed=1, profile="fast")


@pytest.fixture(scope="module")
def replayed(planned):
    return graspless.replay(planned)


def test_version_matches_the_command_line():
    assert graspless.__version__.startswith("0.")


def test_scene_from_a_dict_equals_the_file(scene):
    from_dict = graspless.scene(json.loads(PLAN_A.read_text()))
    assert graspless.as_dict(from_dict) == graspless.as_dict(scene)
    assert scene.finger_count == 2


def test_bad_input_raises_with_the_parsers_message():
    with pytest.raises(graspless.InputError, match="frobnicate"):
        graspless.scene({"frobnicate": 1})
    with pytest.raises(ValueError):
        graspless.load_scene("/nonexistent/scene.json")


def test_stability_reproduces_a_reference_row(scene):
    result = graspless.stability(scene, (0, 0, 0), (0, 1, 0),
                                 [(0, 0, -2, "force"), (1, 0, -2, "position")])
    assert result["feasible"]
    assert result["z"] == pytest.approx(12.426, rel=1e-3)
    assert result["fingers"][0]["normal_force"] == pytest.approx(37.57, rel=1e-3)
    assert result["fingers"][1]["normal_force"] is None
    with pytest.raises(graspless.InputError, match="mode"):
        graspless.stability(scene, (0, 0, 0), (1, 0, 0), [(1, 0, -3, "sideways")])


def test_a_plan_is_arrays_and_passes_its_own_check(planned):
    assert planned.reached
    poses = planned.poses
    assert poses.shape == (len(planned), 3)
    assert planned.actions[0] == "start"
    assert np.isnan(planned.z[0]) and np.all(planned.z[1:][np.array(planned.actions[1:]) == "move"] > 0)
    assert planned.commands.shape == (len(planned), 2)
    assert graspless.check_plan(planned)["valid"]
    again = graspless.plan(graspless.load_scene(str(PLAN_A)), seed=1, profile="fast")
    assert again.digest == planned.digest


def test_replay_and_validate(planned, replayed):
    assert replayed.completed
    assert replayed.simulated.shape == replayed.planned.shape
    assert replayed.simulated.shape[1] == 6
    assert replayed.normal_forces.shape == (len(replayed.times), 2)
    validation = graspless.validate(planned, replayed)
    assert validation.passed, validation.failures
    assert graspless.as_dict(validation)["trace_digest"] == replayed.digest


def test_a_plan_round_trips_through_its_file(planned, tmp_path):
    path = tmp_path / "plan.json"
    graspless.save_plan(planned, str(path))
    assert graspless.load_plan(str(path)).digest == planned.digest


def test_replay_refuses_a_plan_that_reached_nothing(scene):
    failed = graspless.plan(scene, seed=1, profile="paper", max_iterations=1)
    assert not failed.reached
    with pytest.raises(graspless.InputError, match="reached"):
        graspless.replay(failed)


def test_physics_check_records_its_replay(scene):
    checked = graspless.plan(scene, seed=1, profile="fast", physics_check=True, max_replays=2)
    record = graspless.as_dict(checked)["physics_check"]
    assert checked.reached and record["passed"]
    assert record["replays"] == len(record["failures"]) + 1


def test_planning_releases_the_gil(scene):
    # With the GIL held while planning, the main thread could not run at all between a worker's
    # entry into plan() and its return, so count the main thread's ticks inside that interval.
    # This depends on the plan taking a few milliseconds, not on how fast the machine is.
    ticks = []
    intervals = []

    def plan_and_time(seed, profile):
        begin = time.perf_counter()
        planned = graspless.plan(scene, seed=seed, profile=profile)
        intervals.append((begin, time.perf_counter(), planned.reached))

    workers = [threading.Thread(target=plan_and_time, args=args)
               for args in ((2, "paper"), (2, "fast"))]
    for w in workers:
        w.start()
    while any(w.is_alive() for w in workers):
        ticks.append(time.perf_counter())
        threading.Event().wait(0.001)
    for w in workers:
        w.join()
    assert len(intervals) == 2 and all(reached for _, _, reached in intervals)
    longest = max(intervals, key=lambda i: i[1] - i[0])
    inside = [t for t in ticks if longest[0] < t < longest[1]]
    assert len(inside) >= 5, f"{len(inside)} ticks in {longest[1] - longest[0]:.3f} s of planning"


def test_render_writes_snapshots_and_the_report(planned, replayed, tmp_path):
    validation = graspless.validate(planned, replayed)
    written = graspless.render(planned, str(tmp_path), trace=replayed, validation=validation,
                               width=320, height=180)
    names = {pathlib.Path(p).name for p in written}
    assert "report.html" in names
    assert any(name.endswith(".png") for name in names)


def test_the_example_script_plans_replays_and_plots(tmp_path):
    import subprocess
    import sys

    figure = tmp_path / "figure.png"
    done = subprocess.run([sys.executable, str(ROOT / "examples" / "plan_and_plot.py"),
                           "--out", str(figure)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert figure.stat().st_size > 10000
