"""Paths (docs/paths.md) from Python: the Result's path, paths and carrots, checked against
path.csv and carrot.csv, and the planned path against the obstacles with NumPy, apart from
the planner."""
import csv
import json

import numpy as np
import formation


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_result_has_the_path_and_carrots_the_files_have(worlds, tmp_path):
    r = formation.run(worlds / "paths" / "u_trap.yaml", out=tmp_path / "o")
    written = np.array([[float(q["x"]), float(q["y"])] for q in rows(tmp_path / "o" / "path.csv")])
    assert np.array_equal(r.path, written)
    assert len(r.paths) == 1
    world = json.loads((tmp_path / "o" / "world.json").read_text())
    leader = next(b for b in world["robots"] if b.get("leader"))
    assert r.path[0].tolist() == leader["position"] and r.path[-1].tolist() == world["goal"]["position"]
    # carrot.csv: a row per recorded state with a carrot; the Result's NaN elsewhere.
    carrots = {int(q["step"]): (float(q["x"]), float(q["y"])) for q in rows(tmp_path / "o" / "carrot.csv")}
    assert 0 in carrots
    for k, step in enumerate(r.step):
        if int(step) in carrots:
            assert tuple(r.carrots[k]) == carrots[int(step)]
        else:
            assert np.isnan(r.carrots[k]).all()
    # At the goal the term is the plain one: no carrot at the end.
    assert np.isnan(r.carrots[-1]).all()
    assert r.summary["plan"]["type"] == "grid_astar" and r.summary["plan"]["replans"] == 0


def test_the_planned_path_keeps_its_clearance(worlds):
    # Every leg of the plan keeps the clearance from every disc of the trap, less half a
    # cell's diagonal (a cell is free when its centre is).
    r = formation.run(worlds / "paths" / "u_trap.yaml", set={"time.duration": 1})
    world = json.loads(formation.load(worlds / "paths" / "u_trap.yaml").json())
    clearance, res = r.summary["plan"]["clearance"], world["plan"]["resolution"]
    def segment_distance(a, b, p):
        e = b - a
        t = np.clip(np.dot(p - a, e) / np.dot(e, e), 0, 1)
        return np.linalg.norm(a + t * e - p)

    gap = min(segment_distance(r.path[k], r.path[k + 1], np.array(o["position"])) - o["radius"]
              for k in range(len(r.path) - 1) for o in world["obstacles"])
    assert gap >= clearance - res * np.sqrt(2) / 2 - 1e-3, gap
    # And it is longer than the straight line through the cup, and not by much.
    straight = np.linalg.norm(r.path[-1] - r.path[0])
    length = sum(np.linalg.norm(r.path[k + 1] - r.path[k]) for k in range(len(r.path) - 1))
    assert straight < length < 1.5 * straight


def test_worlds_without_a_path_have_none(worlds):
    r = formation.run(worlds / "paper.yaml", set={"time.duration": 1})
    assert r.path is None and r.paths == [] and r.carrots is None and "plan" not in r.summary


def test_a_python_law_sees_the_carrot_and_can_follow_it(worlds):
    # A leader-only law pulling at view.carrot (at the goal on the last lookahead) gets
    # round the U trap; the same law pulling at view.goal stalls in the cup.
    seen = []

    def law(pull_carrot):
        def compute(view):
            u = -0.5 * view.velocities
            target = view.carrot if (pull_carrot and view.carrot is not None) else view.goal
            seen.append(view.carrot is not None)
            d = target - view.positions[view.leader]
            u[view.leader] += 0.1 * 25 * d / max(np.linalg.norm(d), 1e-9) if pull_carrot and view.carrot is not None else 0.1 * d
            u += view.avoidance()
            for i in range(len(u)):
                if i != view.leader:
                    u[i] += 0.05 * (view.positions[view.leader] - view.positions[i])
            return u
        return compute

    following = formation.run(worlds / "paths" / "u_trap.yaml", controller=law(True), set={"time.duration": 200})
    assert any(seen) and following.summary["reached_goal"], following.summary["final_goal_distance"]
    straight = formation.run(worlds / "paths" / "u_trap.yaml", controller=law(False), set={"time.duration": 200})
    assert not straight.summary["reached_goal"]
