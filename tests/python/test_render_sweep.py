import json
import formation
import numpy as np
import pytest

pytestmark = pytest.mark.skipif(not formation.has_renderer, reason="built without the renderer")


def test_render_gives_an_rgb_array(worlds):
    img = formation.render(worlds / "paper.yaml", size=(320, 200))
    assert img.shape == (200, 320, 3) and img.dtype == np.uint8
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 10  # a picture, not a blank


def test_heat_map_is_the_potential_at_each_cell(worlds):
    w = formation.load(worlds / "paper.yaml")
    values, (x0, x1, y0, y1) = formation.heat_map(w, "leader", size=(320, 200))
    assert values.dtype == np.float32 and values.ndim == 2
    rows, cols = values.shape
    assert 10 < rows < 50 and 10 < cols < 80  # 4 px cells of the plot, inside the picture
    # An independent check of one term: far from every obstacle and robot only the
    # attractions remain, 0.5 alpha_g |p - g|^2 + sum 0.5 alpha_r |p - p_j|^2.
    s = formation.Simulation(w).state
    cfg = json.loads(w.json())["controller"]
    col, row = 1, rows - 2  # top left: far from the obstacles
    p = np.array([x0 + (col + 0.5) / cols * (x1 - x0), y0 + (row + 0.5) / rows * (y1 - y0)])
    others = np.delete(s.positions, w.leader, axis=0)
    u = 0.5 * cfg["goal_gain"] * np.sum((p - w.goal) ** 2) + 0.5 * cfg["robot_attraction"] * np.sum((p - others) ** 2)
    assert values[row, col] == pytest.approx(np.log1p(u), rel=1e-5)
    assert values[row, col] != pytest.approx(np.log1p(1.1 * u), rel=1e-5)
    # Where a goal event moved the goal, the leader's goal term follows it.
    moved = np.array([10.0, 40.0])
    at_goal, _ = formation.heat_map(w, "leader", size=(320, 200), goal=moved)
    u = 0.5 * cfg["goal_gain"] * np.sum((p - moved) ** 2) + 0.5 * cfg["robot_attraction"] * np.sum((p - others) ** 2)
    assert at_goal[row, col] == pytest.approx(np.log1p(u), rel=1e-5)
    assert at_goal[row, col] != pytest.approx(values[row, col], rel=1e-3)
    with pytest.raises(ValueError, match="no robot named 'nobody'"):
        formation.heat_map(w, "nobody")


def test_heat_map_follows_the_team_and_escape_discs_a_run_left(worlds):
    w = formation.load(worlds / "paper.yaml")
    s = formation.Simulation(w).state
    cfg = json.loads(w.json())["controller"]
    alpha, goal_gain = cfg["robot_attraction"], cfg["goal_gain"]
    plain, (x0, x1, y0, y1) = formation.heat_map(w, "follower1", size=(320, 200))
    rows, cols = plain.shape
    col, row = 1, rows - 2  # top left: far from every body
    p = np.array([x0 + (col + 0.5) / cols * (x1 - x0), y0 + (row + 0.5) / rows * (y1 - y0)])

    def pull(at, bodies):
        return 0.5 * alpha * np.sum((at - np.asarray(bodies)) ** 2)

    pos = s.positions
    assert plain[row, col] == pytest.approx(np.log1p(pull(p, pos[[0, 2, 3]])), rel=1e-5)
    # follower3 failed: it attracts no one; follower1 now leads and feels the goal.
    got, _ = formation.heat_map(w, "follower1", size=(320, 200), members=["leader", "follower1", "follower2"],
                                leader="follower1")
    u = pull(p, pos[[0, 2]]) + 0.5 * goal_gain * np.sum((p - w.goal) ** 2)
    assert got[row, col] == pytest.approx(np.log1p(u), rel=1e-5)
    assert got[row, col] != pytest.approx(plain[row, col], rel=1e-3)
    # The leader failed and a virtual leader leads from v: it attracts as a robot would.
    v = np.array([30.0, 26.0])
    got, _ = formation.heat_map(w, 1, size=(320, 200), members=[1, 2, 3], virtual_leader=v)
    assert got[row, col] == pytest.approx(np.log1p(pull(p, [pos[2], pos[3], v])), rel=1e-5)
    # An escape disc beside the cell adds its barrier 0.5 beta_v (1/s - 1/rho0_v)^2 (eq 0.10).
    st = formation.load(worlds / "paper.yaml", set={"stall.escape": "virtual_obstacle"})
    stall = json.loads(st.json())["stall"]
    beta, rho0 = stall["obstacle_repulsion"], stall["obstacle_range"]
    centre, radius = p + np.array([2.0, 0.0]), 0.5
    got, _ = formation.heat_map(st, "follower1", size=(320, 200), escapes=[(centre[0], centre[1], radius)])
    gap = 2.0 - radius - 0.5  # follower1's radius is 0.5
    u = pull(p, pos[[0, 2, 3]]) + 0.5 * beta * (1 / gap - 1 / rho0) ** 2
    assert got[row, col] == pytest.approx(np.log1p(u), rel=1e-4)
    assert got[row, col] != pytest.approx(plain[row, col], rel=1e-3)
    for bad, match in [({"members": ["follower1", "ghost"]}, "no robot named 'ghost'"),
                       ({"members": [1, 2]}, "world's leader 'leader' is not among the members"),
                       ({"members": [0, 1], "leader": 2}, "'follower2' is not among the members"),
                       ({"leader": 1, "virtual_leader": (0, 0)}, "not both"),
                       ({"escapes": [(0, 0, 0)]}, "radius must be > 0"),
                       ({"members": [7]}, "member 7 is not a robot")]:
        with pytest.raises(ValueError, match=match):
            formation.heat_map(w, "follower1", size=(64, 64), **bad)


def test_figure_writes_the_png_it_returns(worlds, tmp_path):
    from PIL import Image
    out = tmp_path / "fig.png"
    img = formation.figure(formation.load(worlds / "paper.yaml", set={"time.duration": 20}), out=out, at=[0, 10, 20],
                           size=(400, 300))
    assert np.array_equal(np.asarray(Image.open(out).convert("RGB")), img)


def test_sweep_returns_the_runs_table(worlds, tmp_path):
    sweep = tmp_path / "s.yaml"
    sweep.write_text("base: %s\nvary:\n  controller.beta: [0.5, 2]\ntrials: 2\n" % (worlds / "sweeps" / "random_field.yaml"))
    runs = formation.sweep(sweep, out=tmp_path / "out", jobs=2)
    assert list(runs["run"]) == [0, 1, 2, 3]
    assert list(runs["controller.beta"]) == [0.5, 0.5, 2, 2]
    assert len(runs["stats"]["point"]) == 2
    assert (tmp_path / "out" / "runs.csv").exists()
    # The measured columns are the runs' own: each row as its world, run alone with the
    # row's overrides, reports it (and the trials differ, their obstacle fields too).
    for k in range(4):
        alone = formation.run(worlds / "sweeps" / "random_field.yaml",
                              set={"controller.beta": runs["controller.beta"][k], "seed": int(runs["seed"][k])})
        assert runs["path_length_total"][k] == alone.summary["path_length_total"], k
        assert runs["control_effort"][k] == alone.summary["control_effort"], k
    assert runs["path_length_total"][0] != runs["path_length_total"][1]


def test_import_maps_no_gl_until_something_is_drawn(worlds):
    import subprocess
    import sys
    code = ("import formation\n"
            "before = 'libOSMesa' in open('/proc/self/maps').read()\n"
            "formation.render(%r, size=(64, 64))\n"
            "after = 'libOSMesa' in open('/proc/self/maps').read()\n"
            "print(before, after)\n" % str(worlds / "paper.yaml"))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["False", "True"]  # the second shows the check sees OSMesa when it is there


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_heat_map_refuses_numbers_that_are_not_finite(worlds, bad):
    """A NaN escape disc crashed the renderer (a segfault in evaluate_heat); now every
    number the picture is drawn from is checked. The control: the same call with finite
    numbers draws."""
    w = formation.load(worlds / "paper.yaml")
    for kw in ({"escapes": [(bad, 0, 1)]}, {"escapes": [(0, 0, bad)]}, {"goal": (bad, 0)}, {"virtual_leader": (0, bad)}):
        with pytest.raises(ValueError, match="finite"):
            formation.heat_map(w, "leader", size=(64, 48), **kw)
    values, _ = formation.heat_map(w, "leader", size=(64, 48), escapes=[(30, 20, 1)], goal=(70, 25))
    assert np.isfinite(values).any()
