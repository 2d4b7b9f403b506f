#!/usr/bin/env python3
"""A straightforward, vectorised numpy implementation of the thesis effective-coverage law.

The reference against which the in-process simulator's cost per team step is compared
(scripts/bench-baseline.sh runs both on the same scenario, period and number of steps).
Python 3.11+ (tomllib) and numpy only.

What it computes, per team step of period dt (the scenario: scenarios/effective_coverage.toml,
read with tomllib; the semantics are those of docs/scenario-format.md and docs/coverage-tasks.md):

* the map: cols x rows cells, sampled at the cell centres; sigma(q) = 1; cell area a.
* each agent's ADF d_i over its window only, the cells whose centres lie in
  [p - h, p + h]^2, h = window_sigmas * sigma (+-4 sigma = +-12 m here), clipped by the map:
  - Gaussian (isotropic): d = A exp(-|D|^2 / (2 sigma^2)), D = q - p;
  - field of view: d = A exp(-|D|^2 / (2 sigma^2)) s(k(r1 cos(phi/2) + r2 sin(phi/2)))
                                                  s(k(-r1 cos(phi/2) + r2 sin(phi/2))),
    s the logistic, r2 = Dx cos(theta) + Dy sin(theta) (ahead), r1 = Dx sin(theta) - Dy cos(theta)
    (to the right), as firmware/controller/src/adf/field_of_view.cpp;
  with the analytic gradients dd/d(x, y, theta) of firmware/controller/src/adf/gaussian.cpp and
  field_of_view.cpp. One np.exp over the window arrays per agent per step (for a field of view,
  over the stacked Gaussian and the two logistic arguments).
* effective coverage (1.10)-(1.11): d* = max(0, C* - I), e = d* - sum_j d_j, f(e) = max(0, e)^p,
  xi = sum_q f(e) a; the attained coverage I(q) += d(q) dt after every step (all agents, the
  poses of that step held for dt: the ground truth of host_sim/world/ground_truth.cpp).
  xi is evaluated every 0.1 s of simulated time (as the C++ run logs it) and xi0 = xi(t = 0).
* the gradient of agent i: dxi/dp_i = -sum_{window of i} f'(e) dd_i/dp_i a (the window holds
  every cell where d_i is non-zero, so this is the whole-map gradient).
* collision avoidance (2.9)-(2.13) with r = safety_m, R = detection_m:
  dv/dq_i = sum_j 2 * 4 (R^2 - r^2)(rho^2 - R^2) / (rho^2 - r^2)^3 (q_i - q_j) for r < rho < R.
* the command from G = beta dxi/dp + gamma dv/dp: single integrators u = -G (x, y and theta),
  unicycles (field-of-view ADF, direct mapping g^T) v = -(cos(theta) G_x + sin(theta) G_y),
  omega = -G_theta; one factor scales the command to |v| <= max_speed_mps, |omega| <= max_turn_radps;
  the pose is integrated exactly (single integrator straight, unicycle on its arc: the chord
  formula of firmware/controller/src/decide/motion_model.cpp).

What it leaves out, on purpose (the product has all of these; the baseline is the bare law):
* no switching policy: no waypoint or idle modes, every agent descends xi for the whole run;
* no per-agent estimates: one true I, known to every agent at once (no messages, no tiles);
* no discrete-time step guard and no descent check: the plain explicit gradient step;
* one scenario subset: the effective task, the absolute error, Gaussian (isotropic) and
  field-of-view ADFs, single integrators, and unicycles with field-of-view ADFs; no faults,
  retasks or comms. Anything else in the scenario is refused.

Prints steps, period, wall time, ms per team step, xi/xi0 at the end and at t = 25 s (when the
run reaches it); --json prints one JSON object instead.
"""

import argparse
import json
import math
import os
import sys
import time

import numpy as np

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

DEFAULT_SCENARIO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scenarios",
                                "effective_coverage.toml")


class Refused(Exception):
    pass


def merged(defaults, agent, key):
    """An inline table of an agent over the one of [defaults], key by key."""
    out = dict(defaults.get(key, {}))
    out.update(agent.get(key, {}))
    return out


def read_scenario(path):
    if tomllib is None:
        raise Refused("tomllib is missing: Python 3.11 or later is needed")
    with open(path, "rb") as f:
        s = tomllib.load(f)
    task = s["task"]
    if task["kind"] != "effective":
        raise Refused("task.kind = %r: the baseline does the effective task only" % task["kind"])
    cost = s.get("cost", {})
    if cost.get("error", "absolute") != "absolute":
        raise Refused("cost.error: the baseline does the absolute error only")
    for key in ("faults", "retask"):
        if s.get(key):
            raise Refused("[[%s]]: not in the baseline" % key)
    world, collision, defaults = s["world"], s.get("collision", {}), s.get("defaults", {})
    cell = float(world["cell_m"])
    sc = {
        "origin": [float(v) for v in world["origin_m"]],
        "cell": cell,
        "cols": int(round(world["size_m"][0] / cell)),
        "rows": int(round(world["size_m"][1] / cell)),
        "period_s": float(s["time"]["period_s"]),
        "duration_s": float(s["time"]["duration_s"]),
        "required": float(task.get("required_coverage", 1.0)),
        "p": int(cost.get("penalty_exponent", 2)),
        "r": float(collision.get("safety_m", 0.5)),
        "R": float(collision.get("detection_m", 1.0)),
        "agents": [],
    }
    for a in s["agents"]:
        dynamics = a.get("dynamics", defaults.get("dynamics", "single_integrator"))
        adf_in = a.get("adf", {})
        adf_def = defaults.get("adf", {})
        if "kind" in adf_in and adf_def.get("kind", adf_in["kind"]) != adf_in["kind"]:
            adf_def = {}  # another kind of sensor inherits nothing
        adf = dict(adf_def)
        adf.update(adf_in)
        kind = adf.get("kind")
        if "sigma_x_m" in adf or "sigma_y_m" in adf:
            if adf.get("sigma_x_m") != adf.get("sigma_y_m"):
                raise Refused("agent %s: anisotropic Gaussian not in the baseline" % a["id"])
            adf.setdefault("sigma_m", adf["sigma_x_m"])
        if kind not in ("gaussian", "field_of_view"):
            raise Refused("agent %s: adf kind %r not in the baseline" % (a["id"], kind))
        steering = a.get("steering", defaults.get("steering", "automatic"))
        if dynamics == "unicycle" and (kind != "field_of_view" or steering == "look_ahead"):
            raise Refused("agent %s: a unicycle with look-ahead steering is not in the baseline" % a["id"])
        if "angle_rad" in adf:
            phi = float(adf["angle_rad"])
        else:
            phi = math.radians(float(adf.get("angle_deg", 90.0)))
        limits = merged(defaults, a, "limits")
        gains = merged(defaults, a, "gains")
        sc["agents"].append({
            "id": a["id"],
            "unicycle": dynamics == "unicycle",
            "fov": kind == "field_of_view",
            "A": float(adf["amplitude"]),
            "sigma": float(adf["sigma_m"]),
            "half": float(adf.get("window_sigmas", 4.0)) * float(adf["sigma_m"]),
            "k": float(adf.get("slope_per_m", 2.0)),
            "phi": phi,
            "vmax": float(limits.get("max_speed_mps", 1.0)),
            "wmax": float(limits.get("max_turn_radps", 1.0)),
            "beta": float(gains.get("coverage", 1.0)),
            "gamma": float(gains.get("collision", 1.0)),
            "start": [float(v) for v in a["start"]],
        })
    return sc


def window(lo, hi, origin, cell, count):
    """The cells whose centres lie in [lo, hi], clipped to the map: [first, last)."""
    first = max(0, math.ceil((lo - origin) / cell - 0.5))
    last = min(count, math.floor((hi - origin) / cell - 0.5) + 1)
    return first, max(first, last)


def adf_window(a, x, y, th, xc, yc, origin, cell):
    """Agent a's ADF at pose (x, y, th) over its window: (rows, cols, d, (dd/dx, dd/dy, dd/dth))."""
    c0, c1 = window(x - a["half"], x + a["half"], origin[0], cell, len(xc))
    r0, r1 = window(y - a["half"], y + a["half"], origin[1], cell, len(yc))
    dx = xc[c0:c1][None, :] - x
    dy = yc[r0:r1][:, None] - y
    inv_s2 = 1.0 / (a["sigma"] * a["sigma"])
    gauss_arg = -0.5 * (dx * dx + dy * dy) * inv_s2
    if not a["fov"]:
        d = a["A"] * np.exp(gauss_arg)
        grad = (d * dx * inv_s2, d * dy * inv_s2, None)  # isotropic: no heading term
    else:
        c, s = math.cos(th), math.sin(th)
        ch, sh, k = math.cos(0.5 * a["phi"]), math.sin(0.5 * a["phi"]), a["k"]
        rr1 = dx * s - dy * c  # to the right
        rr2 = dx * c + dy * s  # ahead
        u1 = k * (rr1 * ch + rr2 * sh)
        u2 = k * (-rr1 * ch + rr2 * sh)
        ex = np.exp(np.stack((gauss_arg, -u1, -u2)))
        s1 = 1.0 / (1.0 + ex[1])
        s2 = 1.0 / (1.0 + ex[2])
        d = a["A"] * ex[0] * s1 * s2
        # grad(s1 s2) / (s1 s2) = k(1 - s1) du1 + k(1 - s2) du2 with du1 = ch dr1 + sh dr2,
        # du2 = -ch dr1 + sh dr2, dr1 = (-s, c, r2), dr2 = (-c, -s, -r1).
        P = ch * k * (s2 - s1)        # coefficient of dr1
        Q = sh * k * (2.0 - s1 - s2)  # coefficient of dr2
        grad = (d * (dx * inv_s2 - P * s - Q * c),
                d * (dy * inv_s2 + P * c - Q * s),
                d * (P * rr2 - Q * rr1))
    return slice(r0, r1), slice(c0, c1), d, grad


def simulate(sc, steps, dt):
    """Runs the law for `steps` team steps of dt; returns (xi log [(t, xi)], poses, min distance)."""
    ox, oy = sc["origin"]
    cell, cols, rows = sc["cell"], sc["cols"], sc["rows"]
    area = cell * cell
    xc = ox + (np.arange(cols) + 0.5) * cell  # cell centres
    yc = oy + (np.arange(rows) + 0.5) * cell
    C, p = sc["required"], sc["p"]
    r2, R2 = sc["r"] ** 2, sc["R"] ** 2
    agents = sc["agents"]
    n = len(agents)
    pose = np.array([a["start"] for a in agents], dtype=float)  # x, y, theta per agent
    log_every = max(1, int(round(0.1 / dt)))

    I = np.zeros((rows, cols))  # attained coverage, row 0 at the bottom
    D = np.zeros((rows, cols))  # the team's cTDF at this step
    xi_log = []
    min_dist = math.inf

    for step in range(steps + 1):
        D.fill(0.0)
        parts = []
        for i, a in enumerate(agents):
            rows_i, cols_i, d, grad = adf_window(a, pose[i, 0], pose[i, 1], pose[i, 2], xc, yc, (ox, oy), cell)
            D[rows_i, cols_i] += d
            parts.append((rows_i, cols_i, grad))

        e = np.maximum(0.0, C - I) - D
        if step % log_every == 0 or step == steps:
            xi_log.append((step * dt, area * np.sum(np.maximum(0.0, e) ** p)))
        diff = pose[:, None, :2] - pose[None, :, :2]
        rho2 = np.sum(diff * diff, axis=2)
        if n > 1:
            min_dist = min(min_dist, math.sqrt(np.min(rho2[~np.eye(n, dtype=bool)])))
        if step == steps:
            break

        # Collision barrier, all pairs at once.
        inside = (rho2 > r2) & (rho2 < R2)
        safe = np.where(inside, rho2 - r2, 1.0)
        coef = np.where(inside, 8.0 * (R2 - r2) * (rho2 - R2) / safe ** 3, 0.0)
        dv = np.sum(coef[:, :, None] * diff, axis=1)

        for i, a in enumerate(agents):
            rows_i, cols_i, grad = parts[i]
            ep = np.maximum(0.0, e[rows_i, cols_i])
            fprime = p * ep ** (p - 1)
            gx = -area * np.sum(fprime * grad[0])
            gy = -area * np.sum(fprime * grad[1])
            gt = -area * np.sum(fprime * grad[2]) if grad[2] is not None else 0.0
            Gx = a["beta"] * gx + a["gamma"] * dv[i, 0]
            Gy = a["beta"] * gy + a["gamma"] * dv[i, 1]
            Gt = a["beta"] * gt
            x, y, th = pose[i]
            c, s = math.cos(th), math.sin(th)
            if a["unicycle"]:
                v = -(c * Gx + s * Gy)
                w = -Gt
                speed = abs(v)
            else:
                vx, vy, w = -Gx, -Gy, -Gt
                speed = math.hypot(vx, vy)
            factor = 1.0
            if speed > a["vmax"]:
                factor = a["vmax"] / speed
            if abs(w) > a["wmax"]:
                factor = min(factor, a["wmax"] / abs(w))
            w *= factor
            half = 0.5 * w * dt
            if a["unicycle"]:
                dist = v * factor * dt
                chord = 1.0 - half * half / 6.0 if abs(half) < 1e-4 else math.sin(half) / half
                pose[i, 0] = x + dist * chord * math.cos(th + half)
                pose[i, 1] = y + dist * chord * math.sin(th + half)
            else:
                pose[i, 0] = x + vx * factor * dt
                pose[i, 1] = y + vy * factor * dt
            pose[i, 2] = math.remainder(th + 2.0 * half, 2.0 * math.pi)

        I += D * dt  # every pose of this step, held for dt
    return xi_log, pose, min_dist


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenario", default=DEFAULT_SCENARIO, help="scenario file (default: %(default)s)")
    ap.add_argument("--steps", type=int, default=None, help="team steps (default: the scenario's duration / period)")
    ap.add_argument("--period-s", type=float, default=None, help="period dt, s (default: the scenario's)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    try:
        sc = read_scenario(args.scenario)
    except (Refused, KeyError, OSError, ValueError) as err:
        print("effective_numpy: %s: %s" % (args.scenario, err), file=sys.stderr)
        return 2
    dt = args.period_s if args.period_s is not None else sc["period_s"]
    steps = args.steps if args.steps is not None else int(round(sc["duration_s"] / dt))
    if not (dt > 0.0) or steps < 1:
        print("effective_numpy: the period must be > 0 and steps >= 1", file=sys.stderr)
        return 2

    start = time.perf_counter()
    xi_log, pose, min_dist = simulate(sc, steps, dt)
    wall = time.perf_counter() - start

    xi0 = xi_log[0][1]
    norm = [(t, xi / xi0 if xi0 > 0 else 0.0) for t, xi in xi_log]
    at25 = next((v for t, v in norm if abs(t - 25.0) < 0.5 * dt), None)
    result = {
        "program": "effective_numpy",
        "scenario": os.path.normpath(args.scenario),
        "agents": len(sc["agents"]),
        "steps": steps,
        "period_s": dt,
        "simulated_s": steps * dt,
        "wall_s": wall,
        "ms_per_step": 1e3 * wall / steps,
        "us_per_step": 1e6 * wall / steps,
        "xi0": xi0,
        "xi_norm_final": norm[-1][1],
        "xi_norm_25s": at25,
        "min_pair_distance_m": min_dist,
        "numpy": np.__version__,
        "python": sys.version.split()[0],
    }
    if args.json:
        print(json.dumps(result))
        return 0
    print("scenario:        %s (%d agents)" % (result["scenario"], result["agents"]))
    print("steps:           %d (period %g s, %g s simulated)" % (steps, dt, steps * dt))
    print("wall time:       %.3f s" % wall)
    print("per team step:   %.3f ms" % result["ms_per_step"])
    print("xi/xi0 at 25 s:  %s" % ("%.4f" % at25 if at25 is not None else "not reached"))
    print("xi/xi0 at end:   %.4f (xi0 = %.1f)" % (result["xi_norm_final"], xi0))
    print("closest pair:    %.3f m" % min_dist)
    print("numpy %s, python %s" % (result["numpy"], result["python"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
