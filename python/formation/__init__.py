"""formation: multi-robot formation control on Box2D, from Python.

The same worlds, physics, contact checks, metrics and figures as the ``formation``
command, with NumPy arrays in and out::

    import formation
    world = formation.load("worlds/paper.yaml", set={"controller.beta": 2})
    result = formation.run(world)
    result.summary["reached_goal"], result.positions.shape   # (states, robots, 2)

    # a control law of your own: (N, 2) accelerations from what the robots see
    def pursue(view):
        u = 0.8 * (view.slots - view.positions) - 1.5 * view.velocities
        return u + view.avoidance()
    formation.run(formation.load("worlds/compare/leader_follower.yaml"), controller=pursue)

Errors in a world raise ``formation.LoadError`` (a ValueError) with ``file``, ``line``,
``column`` and ``message`` (for a dict, ``path`` names the key instead of a line). C++
work runs with the GIL released.
"""

import csv
import io
import json
import math
import os
import tempfile
import warnings as _warnings

import numpy as np

from . import _core
from ._core import (  # noqa: F401  (part of the API)
    ControllerError,
    LoadError,
    OutputError,
    SimulationError,
    State,
    View,
    World,
)

__version__ = _core.__version__
__all__ = [
    "load", "run", "Result", "Simulation", "render", "figure", "frames", "sweep", "compare_sweep", "sweep_table",
    "load_plugin",
    "controller_types", "World", "State", "View", "LoadError", "ControllerError", "OutputError",
    "SimulationError",
]

has_renderer = _core.has_renderer


def _plain(value):
    """A NumPy scalar or array as the Python number or list json.dumps can write."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError("set= values are numbers, lists, None, NumPy values or YAML text, not %s" % type(value).__name__)


def _sets(set):
    if set is None:
        return []
    items = set.items() if isinstance(set, dict) else set
    out = []
    for key, value in items:
        if not isinstance(value, str):
            # JSON is YAML: 2 -> "2", [60, 25] -> "[60, 25]", None -> "null", np.int64(2) -> "2"
            value = json.dumps(value, default=_plain)
        out.append((str(key), value))
    return out


def _dict_text(world):
    """``world`` as JSON text with one value or bracket a line, and for each line the key
    path it holds, as ``--set`` names it (``robots.b.radius``: a list entry by its name,
    else its index). NumPy arrays and scalars become lists and numbers."""
    lines, paths = [], []

    def emit(value, path, prefix, depth, last):
        if hasattr(value, "tolist"):
            value = value.tolist()
        pad, comma = " " * depth, "" if last else ","
        if isinstance(value, dict) and value:
            lines.append(pad + prefix + "{")
            paths.append(path)
            items = list(value.items())
            for k, (key, v) in enumerate(items):
                emit(v, "%s.%s" % (path, key) if path else str(key), json.dumps(str(key)) + ": ", depth + 1,
                     k == len(items) - 1)
            lines.append(pad + "}" + comma)
            paths.append(path)
        elif isinstance(value, (list, tuple)) and value:
            lines.append(pad + prefix + "[")
            paths.append(path)
            for k, v in enumerate(value):
                entry = v.get("name") if isinstance(v, dict) else None
                label = entry if isinstance(entry, str) and entry else str(k)
                emit(v, "%s.%s" % (path, label) if path else label, "", depth + 1, k == len(value) - 1)
            lines.append(pad + "]" + comma)
            paths.append(path)
        else:
            lines.append(pad + prefix + json.dumps(value) + comma)
            paths.append(path)

    emit(world, "", "", 0, True)
    return "\n".join(lines) + "\n", paths


def _dict_error(source, path, message):
    """A LoadError for a dict: it names the key path, since the dict has no lines."""
    err = LoadError("%s: %s: error: %s" % (source, path or "(the world)", message))
    err.file, err.line, err.column, err.message, err.path = source, None, None, message, path
    return err


def load(world, set=None, name=None):
    """A World from a file path, YAML text or a dict (as the file's mapping).

    ``set``: ``{"controller.beta": 2, ...}`` or pairs, applied like ``--set KEY=VALUE``
    (values may be Python numbers, lists or None, or YAML text). ``name`` is the source
    named in messages for text and dicts. Raises LoadError with file, line and column; for
    a dict, line and column are None and ``path`` names the key (``robots.b.radius``).
    What the loader warns about (``FILE:LINE:COL: warning: ...``, as ``formation
    validate`` prints it) is in the World's ``warnings`` and issued as a Python
    ``UserWarning`` (``warnings.simplefilter("ignore")`` silences it, as ``-q`` does)."""
    w = _load(world, set, name)
    if not isinstance(world, World):  # a World given again was warned about when loaded
        for message in w.warnings:
            _warnings.warn(message, UserWarning, stacklevel=2)
    return w


def _load(world, set, name):
    if isinstance(world, World):
        if set:
            raise ValueError("set= applies while loading; load the world again from its file")
        return world
    if isinstance(world, dict):
        source = name or "<dict>"
        text, paths = _dict_text(world)
        try:
            return _core.load_string(text, source, _sets(set))
        except LoadError as e:
            if e.file != source or not 1 <= e.line <= len(paths):
                raise
            raise _dict_error(source, paths[e.line - 1], e.message) from None
    if isinstance(world, os.PathLike):
        return _core.load_file(os.fspath(world), _sets(set))
    if not isinstance(world, str):
        raise TypeError("load() takes a path, YAML text or a dict, not %s" % type(world).__name__)
    if "\n" not in world and not world.lstrip().startswith("{"):
        return _core.load_file(world, _sets(set))
    return _core.load_string(world, name or "<string>", _sets(set))


class Result:
    """What a run measured and recorded (the states trajectory.csv keeps).

    - ``summary``: summary.json as a dict;
    - ``step``, ``t``: (states,) step index and time of each recorded state;
    - ``positions``, ``velocities``, ``commands``: (states, robots, 2) arrays;
    - ``trajectory``: trajectory.csv's columns (step, t, robot, x, y, vx, vy, ux, uy,
      and with a heading model theta, omega, wheel_left, wheel_right), one entry per
      robot per state, robot as its index into ``robots``;
    - ``headings``, ``angular_velocities``: (states, robots) arrays with a heading model
      in the world (docs/robots.md), else None;
    - ``clearances``: step, t, robot_robot, robot_obstacle (NaN: no such pair);
    - ``formation``: step, t, shape_error, tracking_error, theta (None without a shape);
    - ``contacts``: step, t, a, b, kind (0 robot-robot, 1 robot-obstacle: b an obstacle);
    - ``path``: with ``goal.waypoints`` or ``plan`` (docs/paths.md), the path the leader
      followed at the end, a (vertices, 2) array from its start to the goal, else None;
      ``paths``: every path it followed, in order (a replan adds one);
      ``carrots``: (states, 2), the point the goal term pointed at (NaN where none).
    """

    def __init__(self, world, raw):
        self.world = world
        self.robots = world.robots
        self.summary = json.loads(raw["summary"])
        self.step = raw["step"]
        self.t = raw["t"]
        data = raw["trajectory"]  # (states, robots, 6), owned by NumPy, no copy
        self._data = data
        self.positions = data[:, :, 0:2]
        self.velocities = data[:, :, 2:4]
        self.commands = data[:, :, 4:6]
        self._motion = raw.get("motion")  # (states, robots, 4): theta, omega, wheel_left, wheel_right
        self.headings = None if self._motion is None else self._motion[:, :, 0]
        self.angular_velocities = None if self._motion is None else self._motion[:, :, 1]
        self.clearances = {"step": self.step, "t": self.t, "robot_robot": raw["robot_robot"],
                           "robot_obstacle": raw["robot_obstacle"]}
        self.formation = None
        if "shape_error" in raw:
            self.formation = {"step": self.step, "t": self.t, "shape_error": raw["shape_error"],
                              "tracking_error": raw["tracking_error"], "theta": raw["theta"]}
        self.contacts = raw["contacts"]
        self.paths = list(raw["paths"]) if "paths" in raw else []
        self.path = self.paths[-1] if self.paths else None
        self.carrots = raw.get("carrots")

    @property
    def trajectory(self):
        states, n, _ = self._data.shape
        flat = self._data.reshape(states * n, 6)
        out = {"step": np.repeat(self.step, n), "t": np.repeat(self.t, n),
               "robot": np.tile(np.arange(n), states), "x": flat[:, 0], "y": flat[:, 1],
               "vx": flat[:, 2], "vy": flat[:, 3], "ux": flat[:, 4], "uy": flat[:, 5]}
        if self._motion is not None:
            m = self._motion.reshape(states * n, 4)
            out.update({"theta": m[:, 0], "omega": m[:, 1]})
            if any(r.get("model", {}).get("type") == "differential_drive" for r in self._world_robots()):
                out.update({"wheel_left": m[:, 2], "wheel_right": m[:, 3]})
        return out

    def _world_robots(self):
        return json.loads(self.world.json()).get("robots", [])

    @property
    def expect_passed(self):
        return self.summary["expect"]["passed"] if "expect" in self.summary else True

    def __repr__(self):
        return "<formation.Result %s: %d states, reached goal: %s>" % (
            self.summary.get("world"), len(self.step), self.summary.get("reached_goal"))


def _controller(controller, world):
    if controller is None:
        return None, ""
    if hasattr(controller, "compute"):
        if hasattr(controller, "reset"):
            controller.reset(world)
        return controller.compute, type(controller).__name__
    if callable(controller):
        return controller, getattr(controller, "__name__", "python")
    raise TypeError("controller must be a function view -> (N, 2) array, or an object with compute(view)")


def run(world, out=None, force=False, controller=None, set=None):
    """Runs a world (a World, or anything load() takes) to its end; returns a Result.

    ``out``: a folder for the same files ``formation run --out`` writes (none by default).
    ``controller``: a function ``f(view) -> (N, 2)`` accelerations, m/s^2, or an object with
    ``compute(view)`` (and optionally ``reset(world)``, called first), instead of the
    world's controller.type. ``view`` has positions, velocities, step, time, dt, goal,
    carrot (with a path, docs/paths.md: the point the built-in laws' goal term pulls at, or
    None), leader, leader_position, leader_velocity, members, slots (None without a
    shape), avoidance() and neighbours(i, within). The commands are then limited to max_accel
    and max_speed; an exception in the controller ends the run with it, writing nothing."""
    w = load(world, set=set)
    fn, name = _controller(controller, w)
    raw = _core.run(w, os.fspath(out) if out else "", bool(force), fn, name or "python")
    return Result(w, raw)


class Simulation(_core.Simulation):
    """One world stepped by hand: ``state`` (positions, velocities as (N, 2) arrays),
    ``step(u)`` with u an (N, 2) array of accelerations (m/s^2; the force m u is applied)
    or ``step()`` with the world's controller, ``compute(state=None)`` the world's
    controller's u at ``state`` (by default the current one; call it once per step: it
    advances the controller's own state), ``contacts`` (every contact begun) and
    ``clearances`` (of the current state)."""

    def __init__(self, world, set=None):
        super().__init__(load(world, set=set))


def load_plugin(path):
    """Loads a C++ controller plug-in (a shared library defining FORMATION_PLUGIN)."""
    _core.load_plugin(os.fspath(path))


def controller_types():
    """Every controller.type known now: the built-ins, then registered plug-ins."""
    return _core.controller_types()


def _renderer():
    """formation._render, imported on first use (so `import formation` maps no GL library)."""
    if not has_renderer:
        raise RuntimeError("this formation was built without its renderer (FORMATION_BUILD_RENDERER=OFF)")
    from . import _render
    return _render


def render(world, state=None, size=(1280, 720), title=""):
    """The picture of ``state`` (a Simulation's ``state``; the initial state by default) as
    a run's frames draw it, 1280x720 px by default (``--size`` of ``formation run``), as an
    (H, W, 3) uint8 array; ``title`` empty: the world's name."""
    r = _renderer()
    w = load(world)
    if state is None:
        state = Simulation(w).state
    return r.render(w, state, int(size[0]), int(size[1]), title)


def heat_map(world, robot=None, state=None, size=(1280, 720), goal=None, members=None, leader=None,
             virtual_leader=None, escapes=()):
    """The potential U (docs/model.md) that ``robot`` (a name or an index; the leader by
    default) would feel, as ``--heatmap`` draws it: ``(values, extent)``, ``values`` an
    (H, W) float32 array of log(1 + U) at the centre of each 4 px cell of a picture of
    ``size``, row 0 at the bottom, and ``extent`` (x0, x1, y0, y1) in metres, so that
    ``matplotlib.pyplot.imshow(values, origin="lower", extent=extent)`` shows it.
    Computed on the GPU in single precision from the controller's terms. apf only
    (ValueError otherwise).

    What events and faults left, as a run's frames draw it (all optional):

    - ``goal`` (x, y), m: the goal now, where a ``goal:`` event moved it (default: the
      world's);
    - ``members``: the robots still in the formation (names or indices; default: all).
      The others attract no one, but still repel where ``state`` has them;
    - ``leader``: the member that leads now (a name or an index; default: the world's
      leader). Only the leader feels the goal term;
    - ``virtual_leader`` (x, y), m: a virtual leader leads instead (``succession:
      virtual``), and attracts every member as a robot would;
    - ``escapes``: a stall's escape discs, ``[(x, y, radius), ...]`` in m, each repelling
      with the world's ``stall.obstacle_repulsion`` within ``stall.obstacle_range``."""
    r = _renderer()
    w = load(world)

    def index(who, what):
        if isinstance(who, str):
            if who not in w.robots:
                raise ValueError("no robot named %r in world %r" % (who, w.name))
            return w.robots.index(who)
        k = int(who)
        if not 0 <= k < len(w.robots):
            raise ValueError("%s %d is not a robot of world %r (0..%d)" % (what, k, w.name, len(w.robots) - 1))
        return k

    robot = w.leader if robot is None else index(robot, "robot")
    if state is None:
        state = Simulation(w).state
    def finite(values, what):
        values = [float(v) for v in values]
        if not all(math.isfinite(v) for v in values):
            raise ValueError("%s must be finite numbers, not %r" % (what, values))
        return values

    if goal is not None:
        goal = finite(goal[:2], "goal")
    if members is not None:
        members = sorted({index(m, "member") for m in members})
    if leader is not None:
        if virtual_leader is not None:
            raise ValueError("give a leader or a virtual_leader, not both")
        leader = index(leader, "leader")
        if members is not None and leader not in members:
            raise ValueError("the leader %r is not among the members" % w.robots[leader])
    elif members is not None and virtual_leader is None and w.leader not in members:
        raise ValueError("the world's leader %r is not among the members: name the leader now, or give a "
                         "virtual_leader" % w.robots[w.leader])
    if virtual_leader is not None:
        virtual_leader = finite(virtual_leader[:2], "virtual_leader")
    discs = []
    for e in escapes:
        x, y, radius = finite(e, "an escape disc (x, y, radius)")
        if not radius > 0:
            raise ValueError("an escape disc's radius must be > 0, not %r" % radius)
        discs.append([x, y, radius])
    return r.heat_map(w, state, robot, int(size[0]), int(size[1]), goal, members, leader, virtual_leader, discs)


def figure(world, out=None, at=(), size=(1280, 800), title="", dpi=150):
    """Runs the world and draws its trails and the formation at the times ``at`` (s; empty:
    five times up to the goal and the shape formed there again), as ``formation figure`` does, with its defaults: ``size``
    (width, height) 1280x800 px, ``title`` the world's name when empty, ``dpi`` 150 stored
    in the PNG (0: none). Writes ``out`` (PNG) if given, replacing it, and returns the
    (H, W, 3) uint8 array."""
    r = _renderer()
    w = load(world)
    if out and os.path.dirname(os.fspath(out)):
        os.makedirs(os.path.dirname(os.fspath(out)), exist_ok=True)  # as the command does
    return r.figure(w, [float(x) for x in at], os.fspath(out) if out else "", int(size[0]), int(size[1]),
                        title, float(dpi))


def frames(world, frames_dir=None, video=None, every=0, force=False, size=(1280, 720)):
    """Runs the world, drawing every ``every``-th state into PNG frames and/or a video, as
    ``formation run --frames DIR --video FILE`` does, with its defaults: ``every`` 0 (the
    world's ``record.every``), ``size`` 1280x720 px, 30 frames/s. ``force`` writes into a
    non-empty ``frames_dir`` and replaces ``video``. Returns the number of frames."""
    r = _renderer()
    if not frames_dir and not video:
        raise ValueError("frames() needs frames_dir or video")
    return r.frames(load(world), os.fspath(frames_dir) if frames_dir else "", os.fspath(video) if video else "",
                        int(every), bool(force), int(size[0]), int(size[1]))


def _columns(path):
    with open(path, newline="") as f:
        return _csv_text_columns(f.read())


def _csv_text_columns(text):
    """A CSV text as a dict of columns: numbers as float arrays (empty: NaN), texts as object arrays."""
    rows = list(csv.reader(io.StringIO(text, newline="")))
    header, body = rows[0], rows[1:]
    out = {}
    for k, name in enumerate(header):
        values = [r[k] for r in body]
        try:
            out[name] = np.array([float(v) if v != "" else np.nan for v in values])
        except ValueError:
            out[name] = np.array(values, dtype=object)
    return out


def compare_sweep(folder, key, a, b):
    """The paired comparison of ``key = b`` against ``key = a`` in a finished sweep folder, as
    ``formation sweep --compare KEY=A,B DIR`` prints it: a dict of columns (NumPy arrays),
    one row per rate (the two rates, the pairs where only one side succeeded, McNemar's
    exact ``p_mcnemar``) and per metric (each side's mean, the mean difference b - a, its
    sd and 95 % Student t interval ``difference_low``/``difference_high``). Runs pair up by
    their other values and seed (docs/sweeps.md)."""
    return _csv_text_columns(_core.compare_sweep(os.fspath(folder), str(key), str(a), str(b)))


def sweep_table(folder, format="md", metrics=()):
    """The statistics of a finished sweep folder as a table to paste (``md`` or ``latex``),
    as ``formation sweep --table`` prints it: means with the half-width of their t
    interval, rates with their Wilson interval. ``metrics`` empty: the command's default
    columns (time to goal, clearances, path length, effort)."""
    return _core.sweep_table(os.fspath(folder), str(format), [str(m) for m in metrics])


def sweep(path, out=None, jobs=0, resume=False, force=False):
    """Runs a sweep file as ``formation sweep`` does (into ``out``, or a temporary folder),
    with its defaults: ``jobs`` 0 (one per CPU, ``-j``), ``resume`` and ``force`` off, and
    returns runs.csv as a dict of columns (numbers as float arrays, texts as object
    arrays); its ``"stats"`` key holds stats.csv the same way: for each group of runs,
    each rate's ``_n``, ``_count``, ``_rate``, ``_low`` and ``_high`` (a 95 % Wilson
    interval) and each metric's ``_n``, ``_mean``, ``_sd``, ``_median``, ``_mean_low`` and
    ``_mean_high`` (the 95 % Student t interval of the mean), ``_median_low`` and
    ``_median_high`` (a seeded percentile bootstrap of the median) and ``_range_low`` and
    ``_range_high`` (the 2.5 and 97.5 % quantiles of the runs). docs/sweeps.md gives the
    formulas. No pandas needed: every column is a NumPy array."""
    def go(folder):
        ran, complete = _core.sweep(os.fspath(path), folder, int(jobs), bool(resume), bool(force))
        if not complete:
            raise RuntimeError("the sweep did not complete; resume it with resume=True")
        runs = _columns(os.path.join(folder, "runs.csv"))
        runs["stats"] = _columns(os.path.join(folder, "stats.csv"))
        return runs
    if out:
        return go(os.fspath(out))
    with tempfile.TemporaryDirectory(prefix="formation-sweep-") as tmp:
        return go(os.path.join(tmp, "sweep"))
