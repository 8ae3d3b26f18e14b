#!/usr/bin/env python3
"""A hand-written policy in the closed loop, against the scenario's own safety layer.

Steps a scenario with motron_sim.Scenario (Gymnasium's reset/step signatures) twice: once with
the safety layer's decisions (action None), once with a simple rule on the observation, full
speed while the observed human is farther than --stop-m from the robot and stopped otherwise.
Prints the return, the task time and the contacts of both.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/scenario_policy.py
"""
import argparse
import pathlib
import sys

import motron_sim

ROOT = pathlib.Path(__file__).resolve().parents[2]


def episode(env, policy, seed):
    obs, info = env.reset(seed=seed)
    total = 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        if terminated or truncated:
            return total, info


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default=ROOT / "scenarios/examples/crossing_walk.yaml")
    ap.add_argument("--stop-m", type=float, default=1.0, help="the rule stops closer than this")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)

    env = motron_sim.Scenario(a.scenario)

    def distance_rule(obs):
        return 0.0 if obs["distance_m"] < a.stop_m else 1.0

    for name, policy in (("safety layer", lambda obs: None), ("distance rule", distance_rule)):
        total, info = episode(env, policy, a.seed)
        s = info["summary"]
        m = s["metrics"]
        print("%-14s return %6.3f  steps %4d  task %s  min distance %.3f m  contact steps %d" % (
            name, total, s["steps"],
            "done at %.2f s" % s["task_time_s"] if s["success"] else "not done",
            m.get(("min_distance_m", None, "body"), float("nan")), info["contact_steps"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
