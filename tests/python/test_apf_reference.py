# docs/model.md's APF law written again in NumPy, driving Simulation.step, gives the built-in
# apf's trajectory: the Python side sees the same state and moves the same physics.
import formation
import numpy as np


def apf(world_params, radii, goal, obstacles, leader, p, v, h):
    c = world_params
    n = len(p)
    a = c["robot_attraction"] * (p.sum(axis=0) - n * p)  # sum_j (p_j - p_i)
    d = p[:, None, :] - p[None, :, :]
    dist = np.linalg.norm(d, axis=2)
    np.fill_diagonal(dist, np.inf)
    s = dist - radii[:, None] - radii[None, :]
    near = s <= c["robot_range"]
    mag = np.where(near, c["robot_repulsion"] * (1 / s - 1 / c["robot_range"]) / s**2, 0.0)
    a += np.sum(mag[:, :, None] * d / dist[:, :, None], axis=1)
    rho_g = np.linalg.norm(p - goal, axis=1)
    for cx, cy, r in obstacles:
        do = p - np.array([cx, cy])
        dn = np.linalg.norm(do, axis=1)
        so = dn - radii - r
        m = np.where(so <= c["obstacle_range"],
                     c["obstacle_repulsion"] * (1 / so - 1 / c["obstacle_range"]) / so**2 * rho_g ** c["sigma"], 0.0)
        a += m[:, None] * do / dn[:, None]
    a[leader] += c["goal_gain"] * (goal - p[leader])
    a -= c["damping"] * v
    na = np.linalg.norm(a, axis=1)
    over = na > c["max_accel"]
    a[over] *= (c["max_accel"] / na[over])[:, None]
    w = v + h * a
    nw = np.linalg.norm(w, axis=1)
    fast = nw > c["max_speed"]
    a[fast] = (w[fast] * (c["max_speed"] / nw[fast])[:, None] - v[fast]) / h
    return a


def test_numpy_apf_gives_the_builtin_trajectory(worlds):
    import json
    world = formation.load(worlds / "paper.yaml", set={"time.duration": 30})
    c = json.loads(world.json())["controller"]
    builtin = formation.run(world)
    sim = formation.Simulation(world)
    radii, goal, obstacles, leader = world.radii, world.goal, world.obstacles, world.leader
    every = 10
    ours = [sim.state.positions]
    for k in range(world.steps):
        s = sim.state
        sim.step(apf(c, radii, goal, obstacles, leader, s.positions, s.velocities, world.dt))
        if (k + 1) % every == 0:
            ours.append(sim.state.positions)
    ours = np.array(ours)
    assert ours.shape == builtin.positions.shape
    # Box2D keeps single precision: equal to its rounding, not to the bit.
    assert np.max(np.abs(ours - builtin.positions)) < 1e-4
    assert np.max(np.abs(ours[-1] - ours[0])) > 10  # and they did move
    # The check can fail: another gain gives another path.
    c2 = dict(c, goal_gain=c["goal_gain"] * 1.1)
    sim2 = formation.Simulation(world)
    for _ in range(world.steps):
        s = sim2.state
        sim2.step(apf(c2, radii, goal, obstacles, leader, s.positions, s.velocities, world.dt))
    assert np.max(np.abs(sim2.state.positions - builtin.positions[-1])) > 1e-2
