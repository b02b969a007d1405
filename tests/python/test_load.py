import formation
import numpy as np
import pytest


def test_a_path_text_and_dict_give_the_same_world(worlds):
    path = worlds / "paper.yaml"
    from_path = formation.load(path)
    from_str_path = formation.load(str(path))
    from_text = formation.load(path.read_text(), name="paper.yaml")
    assert from_path.json() == from_str_path.json()
    assert from_text.robots == from_path.robots == ["leader", "follower1", "follower2", "follower3"]
    w = formation.load({"goal": {"position": [10, 0]},
                        "robots": [{"name": "a", "position": [0, 0], "leader": True}, {"name": "b", "position": [0, 3]}]})
    assert len(w) == 2 and w.controller == "apf" and w.dt == 0.01
    assert list(w.goal) == [10.0, 0.0]


def test_set_takes_python_values_as_yaml(worlds):
    w = formation.load(worlds / "paper.yaml", set={"controller.beta": 2, "goal.position": [60, 25], "time.duration": 10})
    assert w.steps == 1000
    assert list(w.goal) == [60.0, 25.0]
    assert '"robot_repulsion": 2' in w.json()


def test_errors_carry_file_line_and_column():
    text = "goal: {position: [10, 0]}\nrobots:\n  - {name: a, position: [0, 0], leader: true, radius: -1}\n"
    with pytest.raises(formation.LoadError) as e:
        formation.load(text, name="w.yaml")
    err = e.value
    assert (err.file, err.line, err.column) == ("w.yaml", 3, 55)
    assert "radius" in err.message
    assert str(err).startswith("w.yaml:3:55: error: ")
    assert isinstance(err, ValueError)


def test_dict_errors_name_the_key_path():
    world = {"goal": {"position": [10, 0]},
             "robots": [{"name": "a", "position": [0, 0], "leader": True},
                        {"name": "b", "position": [0, 3], "radius": -1}]}
    with pytest.raises(formation.LoadError) as e:
        formation.load(world)
    err = e.value
    assert (err.file, err.line, err.column, err.path) == ("<dict>", None, None, "robots.b.radius")
    assert str(err).startswith("<dict>: robots.b.radius: error: ") and "radius" in err.message
    # An entry without a name is named by its index; an unknown key by itself.
    world["robots"][1]["radius"] = 0.5
    world["obstacles"] = [{"position": [5, 0], "radius": 1}, {"position": [7, "x"], "radius": 1}]
    with pytest.raises(formation.LoadError) as e:
        formation.load(world, name="mine")
    assert e.value.file == "mine" and e.value.path.startswith("obstacles.1.position")
    del world["obstacles"]
    world["bogus"] = 1
    with pytest.raises(formation.LoadError) as e:
        formation.load(world)
    assert e.value.path == "bogus"
    # NumPy values load as lists and numbers.
    del world["bogus"]
    world["robots"][1]["position"] = np.array([0.0, 3.0])
    world["robots"][1]["mass"] = np.float32(2.0)
    assert len(formation.load(world)) == 2


def test_set_errors_name_the_argument(worlds):
    with pytest.raises(formation.LoadError) as e:
        formation.load(worlds / "paper.yaml", set={"controller.beta": -1})
    assert e.value.file == "--set controller.beta=-1"
    assert e.value.column == 17


def test_a_missing_file_is_a_load_error():
    with pytest.raises(formation.LoadError):
        formation.load("/nonexistent/world.yaml")


def test_set_takes_numpy_values(worlds):
    # Before: set={"k": np.int64(2)} raised TypeError (json.dumps cannot write NumPy types).
    w = formation.load(worlds / "paper.yaml", set={"time.duration": np.int64(2), "controller.beta": np.float32(1.5),
                                                    "goal.position": np.array([60.0, 25.0])})
    assert w.steps == 200
    assert '"robot_repulsion": 1.5' in w.json()  # beta is the repulsion gain
    assert list(w.goal) == [60.0, 25.0]
    with pytest.raises(TypeError, match="set= values are numbers"):
        formation.load(worlds / "paper.yaml", set={"controller.beta": object()})


def test_shapes_give_every_obstacle_as_capsules(worlds):
    """docs/rooms.md: boxes, polygons, walls and map components as capsules in world
    coordinates; an independent clearance from them (numpy) matches the run's."""
    w = formation.load(worlds / "rooms" / "warehouse.yaml")
    shapes = w.shapes
    kinds = {s["shape"] for s in shapes}
    assert kinds == {"map"}
    assert all(s["capsules"].shape[1] == 5 and (s["capsules"][:, 4] == 0).all() for s in shapes)
    w = formation.load(worlds / "rooms" / "strategies" / "consensus.yaml")
    by = {s["name"]: s for s in w.shapes}
    assert by["crate"]["shape"] == "box" and by["crate"]["outline"].shape == (4, 2)
    assert by["arena"]["shape"] == "wall" and by["arena"]["capsules"].shape == (4, 5)
    assert by["upper"]["shape"] == "disc" and by["upper"]["capsules"][0, 4] == 3
    # The box's clearance from a point, by projection onto each edge.
    p = np.array([60.0, 27.0])
    c = by["crate"]["capsules"]
    a, b = c[:, 0:2], c[:, 2:4]
    t = np.clip(((p - a) * (b - a)).sum(1) / ((b - a) ** 2).sum(1), 0, 1)
    d = np.linalg.norm(p - (a + t[:, None] * (b - a)), axis=1).min()
    assert 3.0 < d < 5.0
