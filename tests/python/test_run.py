import json
import threading
import time
from pathlib import Path

import formation
import numpy as np
import pytest


def csv_columns(path):
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    return data


def test_arrays_equal_the_csv_outputs(worlds, tmp_path):
    out = tmp_path / "paper"
    r = formation.run(worlds / "paper.yaml", out=out)
    traj = csv_columns(out / "trajectory.csv")
    t = r.trajectory
    names = np.array(r.robots)
    assert np.array_equal(traj["step"], t["step"])
    assert np.array_equal(traj["robot"], names[t["robot"]])
    for col in ("t", "x", "y", "vx", "vy", "ux", "uy"):
        assert np.array_equal(traj[col], t[col]), col  # bit for bit: the CSV prints round-trip numbers
    assert np.array_equal(r.positions[:, :, 0].ravel(), traj["x"])
    clear = csv_columns(out / "clearances.csv")
    assert np.array_equal(clear["robot_robot"], r.clearances["robot_robot"])
    assert np.array_equal(clear["robot_obstacle"], r.clearances["robot_obstacle"])
    summary = json.loads((out / "summary.json").read_text())
    for k in ("wall_seconds", "steps_per_second"):
        summary.pop(k)
        r.summary.pop(k)
    assert summary == r.summary


def test_formation_and_contacts_arrays(worlds, tmp_path):
    out = tmp_path / "collide"
    r = formation.run(worlds / "collide.yaml", out=out)
    contacts = np.genfromtxt(out / "contacts.csv", delimiter=",", names=True, dtype=None, encoding="utf-8", ndmin=1)
    assert len(contacts) == len(r.contacts["step"]) > 0
    assert np.array_equal(contacts["step"], r.contacts["step"])
    assert r.summary["contacts"]["robot_obstacle"] == int(np.sum(r.contacts["kind"] == 1))
    lf = formation.run(worlds / "compare" / "leader_follower.yaml", set={"time.duration": 20})
    assert lf.formation is not None and lf.formation["shape_error"].shape == lf.step.shape
    assert formation.run(worlds / "collide.yaml").formation is None


def test_the_gil_is_released_while_cpp_runs(worlds):
    world = formation.load(worlds / "crowd.yaml")
    done = threading.Event()

    def work():
        formation.run(world)
        done.set()

    th = threading.Thread(target=work)
    start = last = time.perf_counter()
    longest = 0.0
    th.start()
    while not done.is_set():  # Python here keeps running while C++ runs there
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
    th.join()
    elapsed = time.perf_counter() - start
    assert elapsed > 0.3, "the run was too short to tell"
    # Holding the GIL, the run would stop this loop for as long as it runs.
    assert longest < 0.5 * elapsed, "this thread stood still for %.3f s of %.3f s" % (longest, elapsed)


def test_simulation_steps_by_hand(worlds):
    sim = formation.Simulation(worlds / "paper.yaml")
    s0 = sim.state
    assert s0.positions.shape == (4, 2) and s0.step == 0
    sim.step(np.zeros((4, 2)))
    assert sim.state.step == 1
    assert np.array_equal(sim.state.positions, s0.positions)  # at rest, no force: no motion
    u = sim.compute()
    assert u.shape == (4, 2) and np.all(np.isfinite(u))
    sim.step(u)
    # compute(state): apf keeps no state of its own, so another simulation's controller
    # asked about this state agrees with this one's (and not with its own state's).
    other = formation.Simulation(worlds / "paper.yaml")
    here = sim.compute()
    assert np.array_equal(other.compute(sim.state), here)
    assert not np.array_equal(other.compute(), here)
    assert not np.array_equal(sim.state.positions, s0.positions)
    assert sim.clearances["robot_obstacle"] > 0
    with pytest.raises(ValueError, match=r"\(N, 2\) array"):
        sim.step(np.zeros((3, 2)))
    with pytest.raises(formation.SimulationError):
        sim.step(np.full((4, 2), np.inf))


def test_ctrl_c_stops_a_sweep_at_once(worlds, tmp_path):
    # Before: formation.sweep ignored SIGINT until every run had finished. Forty runs of the
    # 1,001-robot crowd take about half a minute; Ctrl-C after 1.5 s must end it within a
    # few seconds with KeyboardInterrupt, the runs recorded so far kept for resume=True.
    import signal
    import subprocess
    import sys
    import time
    sweep = tmp_path / "crowd.yaml"
    sweep.write_text(f"base: {worlds / 'crowd.yaml'}\nvary:\n  controller.damping: [0.5]\ntrials: 40\n")
    code = ("import formation, sys\n"
            "formation.sweep(sys.argv[1], out=sys.argv[2], jobs=2)\n")
    p = subprocess.Popen([sys.executable, "-c", code, str(sweep), str(tmp_path / "out")],
                         stderr=subprocess.PIPE, text=True)
    time.sleep(1.5)
    start = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=15)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        pytest.fail("the sweep went on for 15 s after Ctrl-C")
    assert time.monotonic() - start < 10
    assert p.returncode != 0
    assert "KeyboardInterrupt" in err, err


def test_heading_columns_equal_the_csv(worlds, tmp_path):
    # With a heading model, trajectory.csv's theta, omega and wheel columns are the
    # Result's, bit for bit; a world of double integrators has none.
    out = tmp_path / "tb"
    r = formation.run(worlds / "robots" / "turtlebot_gap.yaml", out=out, set={"time.duration": 5})
    traj = csv_columns(out / "trajectory.csv")
    t = r.trajectory
    for col in ("theta", "omega", "wheel_left", "wheel_right"):
        assert np.array_equal(traj[col], t[col]), col
    assert r.headings.shape == (len(r.step), 4)
    assert np.array_equal(r.headings.ravel(), traj["theta"])
    plain = formation.run(worlds / "paper.yaml", set={"time.duration": 1})
    assert plain.headings is None and "theta" not in plain.trajectory


def test_simulation_step_applies_the_worlds_safety_filter():
    """docs/safety.md: Simulation.step filters any command under a safety: block. Two
    robots driven head-on at each other touch without it and not with it."""
    def run(safety):
        w = formation.load({"time": {"dt": 0.02, "duration": 10}, "goal": {"position": [20, 0]},
                            "controller": {"max_accel": 2, "max_speed": 1},
                            "robots": [{"name": "a", "position": [0, 0], "leader": True}, {"name": "b", "position": [6, 0.1]}],
                            "safety": {"type": safety}})
        sim = formation.Simulation(w)
        for _ in range(400):
            p, v = sim.state.positions, sim.state.velocities
            # Each drives at the other up to 1 m/s (the filter's range, 2 m of clearance,
            # covers the braking of a 2 m/s closing speed).
            u = np.array([[2.0, 0.0], [-2.0, 0.0]]) if p[0][0] < p[1][0] else np.zeros((2, 2))
            u[np.abs(v[:, 0]) >= 1.0] = 0.0
            sim.step(u)
        return len(sim.contacts["step"])
    assert run("none") > 0
    assert run("cbf") == 0
    assert run("orca") == 0


def test_a_python_controller_runs_under_the_worlds_safety_filter():
    """docs/safety.md: the filter sits under every controller, a Python one too. Two robots
    that a Python law drives head-on touch without a filter and not with either."""
    def rush(view):
        p = view.positions
        u = np.zeros_like(p)
        if p[0][0] < p[1][0]:
            u[0], u[1] = [2.0, 0.0], [-2.0, 0.0]
        u[np.abs(view.velocities[:, 0]) >= 1.0] = 0.0
        return u

    def contacts(safety):
        w = formation.load({"time": {"dt": 0.02, "duration": 8}, "goal": {"position": [20, 0]},
                            "controller": {"max_accel": 2, "max_speed": 1},
                            "robots": [{"name": "a", "position": [0, 0], "leader": True},
                                       {"name": "b", "position": [6, 0.1]}],
                            "safety": {"type": safety}})
        r = formation.run(w, controller=rush)
        assert (r.summary["safety"] is None) == (safety == "none")
        return r.summary["contacts"]["robot_robot"]
    assert contacts("none") > 0
    assert contacts("cbf") == 0
    assert contacts("orca") == 0


WORLDS = Path(__file__).resolve().parents[2] / "worlds"
ROBOT_WORLDS = sorted(p.relative_to(WORLDS).as_posix()
                      for p in [*(WORLDS / "robots").glob("*.yaml"), *(WORLDS / "compare" / "robots").glob("*.yaml")])


@pytest.mark.parametrize("name", ROBOT_WORLDS)
def test_simulation_stepped_by_its_own_law_equals_the_run_to_the_bit(worlds, name):
    """Simulation.step() with the world's own law drives heading robots through their
    control points, as formation run does: every shipped robot world's last state equals
    the run's, bit for bit. (Before, Simulation built its law on the bodies' centres: the
    leader of compare/robots/apf.yaml ended 0.87 m from the run's.) The control: the
    trajectory moved, so a law that did nothing would not pass."""
    r = formation.run(worlds / name)
    n = len(r.robots)
    steps = int(r.step[-1])
    sim = formation.Simulation(worlds / name)
    start = sim.state.positions.copy()
    for _ in range(steps):
        sim.step()
    t = r.trajectory
    end = np.stack([t["x"][-n:], t["y"][-n:]], axis=1)
    vel = np.stack([t["vx"][-n:], t["vy"][-n:]], axis=1)
    assert sim.state.step == steps
    assert np.array_equal(sim.state.positions, end), np.abs(sim.state.positions - end).max()
    assert np.array_equal(sim.state.velocities, vel)
    assert np.abs(end - start).max() > 0.1


@pytest.mark.parametrize("safety", ["none", "cbf", "orca"])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_command_that_is_not_finite_is_refused_under_every_filter(safety, bad):
    """NaN and inf commands raise SimulationError before any filter sees them (a filter
    would have made them finite, and the robots moved), and the state is unchanged."""
    w = formation.load({"time": {"dt": 0.02, "duration": 1}, "goal": {"position": [20, 0]},
                        "robots": [{"name": "a", "position": [0, 0], "leader": True}, {"name": "b", "position": [2, 0]}],
                        "safety": {"type": safety}})
    sim = formation.Simulation(w)
    before = sim.state.positions.copy()
    u = np.zeros((2, 2))
    u[1, 0] = bad
    with pytest.raises(formation.SimulationError, match="non-finite command for robot 'b'"):
        sim.step(u)
    assert sim.state.step == 0 and np.array_equal(sim.state.positions, before)
    sim.step(np.zeros((2, 2)))  # the control: a finite command steps
    assert sim.state.step == 1
