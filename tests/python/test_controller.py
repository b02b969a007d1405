import formation
import numpy as np
import pytest


def test_a_python_controller_runs_on_the_same_physics(worlds):
    def pursue(view):
        return 0.8 * (view.slots - view.positions) - 1.5 * view.velocities + view.avoidance()

    class Pursuit:
        def reset(self, world):
            self.leader = world.leader

        def compute(self, view):
            u = 0.8 * (view.slots - view.positions) + 1.5 * (view.leader_velocity - view.velocities)
            u[self.leader] = 0.05 * (view.goal - view.positions[self.leader]) - 0.5 * view.velocities[self.leader]
            return u + view.avoidance()

    world = worlds / "compare" / "leader_follower.yaml"
    # At the world's obstacle_repulsion of 0.6 a follower grazes a disc (as
    # examples/custom_controller finds for the same law in C++).
    r = formation.run(world, controller=Pursuit(), set={"controller.obstacle_repulsion": 1.0})
    assert r.summary["controller"] == "Pursuit"
    assert r.summary["reached_goal"]
    assert r.summary["contacts"] == {"robot_robot": 0, "robot_obstacle": 0}
    assert formation.run(world, controller=pursue, set={"time.duration": 5}).summary["controller"] == "pursue"
    # The same physics: with the built-in leader_follower set to the same law (its leader
    # feedback off, gains 0.8 and 1.5), the two runs follow the same paths, to rounding (the
    # sums are taken in another order). A law with a gain 2% off strays by centimetres.
    same = {"controller.obstacle_repulsion": 1.0, "controller.leader_feedback": 0,
            "controller.formation_gain": 0.8, "controller.velocity_gain": 1.5}
    builtin = formation.run(world, set=same)
    for col in ("x", "y", "vx", "vy"):
        assert np.max(np.abs(r.trajectory[col] - builtin.trajectory[col])) < 1e-6, col

    class Off(Pursuit):
        def compute(self, view):
            u = Pursuit.compute(self, view)
            u[np.arange(len(u)) != self.leader] *= 1.02
            return u

    off = formation.run(world, controller=Off(), set={"controller.obstacle_repulsion": 1.0})
    assert np.max(np.abs(off.trajectory["x"] - builtin.trajectory["x"])) > 1e-2


def test_a_controller_that_drives_robots_together_is_caught(worlds):
    text = ("time: {dt: 0.01, duration: 5}\ngoal: {position: [10, 10]}\nrobots:\n"
            "  - {name: a, position: [5, 10], leader: true}\n  - {name: b, position: [15, 10]}\n"
            "expect: {collision_free: true}\n")
    into = formation.run(text, controller=lambda v: np.array([10.0, 10.0]) - v.positions)
    assert into.summary["contacts"]["robot_robot"] > 0
    assert not into.expect_passed
    assert len(into.contacts["step"]) > 0 and into.contacts["kind"][0] == 0
    # The negative control: the same pull with the built-in avoidance keeps them apart.
    apart = formation.run(text, controller=lambda v: 0.05 * (np.array([10.0, 10.0]) - v.positions) + v.avoidance())
    assert apart.summary["contacts"]["robot_robot"] == 0 and apart.expect_passed


def test_an_exception_in_the_controller_stops_the_run_with_its_traceback(worlds, tmp_path):
    def broken(view):
        if view.step == 7:
            raise KeyError("no such gain")
        return np.zeros((len(view.positions), 2))

    out = tmp_path / "never"
    with pytest.raises(KeyError, match="no such gain") as e:
        formation.run(worlds / "paper.yaml", out=out, controller=broken)
    assert e.traceback[-1].name == "broken"
    assert not out.exists()


def test_a_bad_result_is_a_controller_error(worlds):
    with pytest.raises(formation.ControllerError, match=r"\(N, 2\) array"):
        formation.run(worlds / "paper.yaml", controller=lambda v: np.zeros(3))
    with pytest.raises(formation.ControllerError, match="non-finite"):
        formation.run(worlds / "paper.yaml", controller=lambda v: np.full((4, 2), np.nan))


def test_a_view_kept_past_its_step_refuses_to_be_read(worlds):
    kept = []
    formation.run(worlds / "paper.yaml", set={"time.duration": 0.05},
                  controller=lambda v: (kept.append(v), np.zeros((4, 2)))[1])
    with pytest.raises(ValueError, match="step that is over"):
        kept[0].positions


def test_a_ragged_or_non_numeric_result_is_a_clear_error_not_a_crash(worlds):
    # Before: a segmentation fault in the error path (a null array handle asked for its shape).
    world = formation.load(worlds / "paper.yaml", set={"time.duration": 0.1})
    ragged = "not a rectangular array of numbers"
    with pytest.raises(formation.ControllerError, match=ragged):
        formation.run(world, controller=lambda v: [[0, 0], [0]])
    sim = formation.Simulation(world)
    with pytest.raises(ValueError, match=ragged):
        sim.step([[0, 0], [0]])
    with pytest.raises(ValueError, match=ragged):
        sim.step("ab")
    with pytest.raises(ValueError, match=r"got shape \(1, 2\)"):
        sim.step([[0, 0]])
    sim.step(np.zeros((4, 2)))  # the Simulation is still usable after the refusals
    assert sim.state.step == 1


def test_one_simulation_stepped_from_four_threads_at_once_is_serialised(worlds):
    # Before: step() released the GIL and nothing serialised the object, so two threads in
    # Box2D at once aborted the interpreter (b2StackAllocator's assertion).
    import threading
    world = formation.load(worlds / "paper.yaml")
    sim = formation.Simulation(world)
    errors = []

    def drive():
        try:
            for _ in range(300):
                sim.step()  # the world's own controller, at the state it steps
                sim.step(np.zeros((4, 2)))
                assert sim.state.positions.shape == (4, 2)
                sim.clearances
        except Exception as e:  # noqa: BLE001: any error fails the test below
            errors.append(e)

    threads = [threading.Thread(target=drive) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    assert sim.state.step == 4 * 300 * 2  # every step counted once: none lost, none doubled


def test_a_python_controller_runs_on_differential_drive_robots(worlds):
    # The same law on TurtleBots: it sees control points, and the view gives each robot's
    # heading, forward speed and yaw rate.
    seen = []

    def law(view):
        seen.append((view.headings.copy(), view.speeds.copy(), view.angular_velocities.copy()))
        return 0.8 * (view.slots - view.positions) - 1.5 * view.velocities + view.avoidance()

    r = formation.run(worlds / "robots" / "turtlebot_gap.yaml", controller=law, set={"time.duration": 10})
    assert r.summary["models"]["differential_drive"]["robots"] == 4
    headings = np.array([h for h, _, _ in seen])
    speeds = np.array([v for _, v, _ in seen])
    omegas = np.array([w for _, _, w in seen])
    assert headings.shape == (len(seen), 4)
    assert np.ptp(headings[:, 3]) > 0.05         # tb3 starts 20 degrees off and turns
    assert np.all(np.abs(speeds) <= 0.22 + 1e-9)  # the preset's max_speed
    assert np.any(np.abs(omegas) > 0)
