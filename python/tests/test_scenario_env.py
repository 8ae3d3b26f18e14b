"""motron_sim.Scenario, the step-wise environment (Gymnasium's signatures): stepped with the safety
layer's decisions it is run_scenario (the same results.csv), actions move the robot, seeds are
reproducible, the episode ends as the run does."""
import numpy as np
import pytest

from conftest import CROSSING


def run_episode(env, policy=lambda obs: None, seed=None):
    obs, info = env.reset(seed=seed)
    seq = [obs]
    total = 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        seq.append(obs)
        if terminated or truncated:
            return seq, total, terminated, truncated, info


def test_layer_decisions_reproduce_run_scenario(ms):
    env = ms.Scenario(CROSSING, {"duration_ms": 2000})
    assert env.name == "crossing_walk" and env.max_steps == 50 and env.control_period_s == 0.04
    assert env.action_range == (0.0, 1.0)
    seq, total, terminated, truncated, info = run_episode(env)
    assert truncated and not terminated and len(seq) == 51
    ref = ms.run_scenario(CROSSING, {"duration_ms": 2000})
    assert info["results_csv"] == ref["results_csv"]
    assert info["summary"]["steps"] == 50
    # The reward is the task error removed (the base drove towards its goal).
    assert total > 0.5


def test_full_run_terminates_on_success(ms):
    env = ms.Scenario(CROSSING)
    seq, total, terminated, truncated, info = run_episode(env)
    ref = ms.run_scenario(CROSSING)
    assert terminated and not truncated and info["success"]
    assert info["results_csv"] == ref["results_csv"]
    assert info["summary"]["task_time_s"] == pytest.approx(ref["summary"]["task_time_s"])
    assert len(seq) - 1 == ref["summary"]["steps"]
    with pytest.raises(ms.Error, match="reset"):
        env.step(None)


def test_observation_contents(ms):
    env = ms.Scenario(CROSSING, {"duration_ms": 2000})
    obs, info = env.reset()
    assert obs["step"] == 0 and obs["t"] == 0.0
    assert obs["pose"].shape == (21, 4) and obs["joints_world"].shape == (21, 3)
    assert obs["visible"].shape == (21,) and obs["root"].shape == (3,)
    assert obs["robot_qpos"].shape == obs["robot_qvel"].shape
    np.testing.assert_allclose(obs["robot_qpos"][:2], [1.5, -2.6])  # the scenario's start
    assert set(obs["safety"]) == {"scale", "stop", "risk", "basis"}
    assert info["true_pose"].shape == (21, 4) and info["true_joints_world"].shape == (21, 3)
    truth = [info["true_pose"]]
    for _ in range(10):
        obs, r, term, trunc, info = env.step(None)
        truth.append(info["true_pose"])
    assert obs["step"] == 10 and obs["t"] == pytest.approx(0.4)
    assert obs["delivered"]
    f = obs["forecast"]
    assert f is not None and f["point"].shape == (25, 21, 4) and f["pi"].shape == (5,)
    assert f["pi"].sum() == pytest.approx(1.0, abs=1e-6) and f["padded"]
    # The observed pose is the true one of its capture time (the sensor's latency earlier) where
    # the sensor saw it.
    age = obs["t"] - obs["observation_time_s"]
    assert 0 < age < 0.4
    seen = obs["visible"].astype(bool)
    assert seen.any()
    k = int(round(obs["observation_time_s"] / env.control_period_s))
    np.testing.assert_allclose(obs["pose"][seen], truth[k][seen], atol=1e-9)


def test_actions_move_the_robot(ms):
    env = ms.Scenario(CROSSING, {"duration_ms": 1000})
    still, _, _, _, info0 = run_episode(env, lambda o: 0.0)
    np.testing.assert_allclose(still[-1]["robot_qpos"], still[0]["robot_qpos"], atol=1e-6)
    assert info0["applied_scale"] == 0.0
    full, total, _, _, info1 = run_episode(env, lambda o: np.array([1.0]))
    moved = np.linalg.norm(full[-1]["robot_qpos"][:2] - full[0]["robot_qpos"][:2])
    assert moved > 0.3 and total > 0.3
    assert info1["applied_scale"] == 1.0
    # Out-of-range scales are clamped (then capped by the layer's scale).
    obs, info = env.reset()
    obs, r, term, trunc, info = env.step(7.0)
    assert info["applied_scale"] == min(1.0, info["layer_scale"])
    obs, r, term, trunc, info = env.step(-3.0)
    assert info["applied_scale"] == 0.0
    with pytest.raises(ms.Error, match="speed scale"):
        env.step([0.5, 0.5])


def test_actions_pass_through_the_safety_layer(ms):
    # A policy that always asks for full speed moves at the layer's scale wherever the layer
    # slows or stops the robot (the person crosses its path), and at full speed elsewhere.
    env = ms.Scenario(CROSSING)
    obs, info = env.reset()
    capped = 0
    while True:
        layer = obs["safety"]["scale"]
        obs, r, term, trunc, info = env.step(1.0)
        assert info["layer_scale"] == layer
        assert info["applied_scale"] == min(1.0, layer)
        capped += layer < 1.0
        if term or trunc:
            break
    assert capped > 0
    # Without a safety layer every action goes through.
    free = ms.Scenario(CROSSING, {"safety.rule": "none", "duration_ms": 1000})
    obs, info = free.reset()
    obs, r, term, trunc, info = free.step(1.0)
    assert info["applied_scale"] == 1.0


def test_seeds(ms):
    env = ms.Scenario(CROSSING, {"duration_ms": 1000})
    a = run_episode(env, seed=5)[4]["results_csv"]
    b = run_episode(env, seed=5)[4]["results_csv"]
    c = run_episode(env, seed=6)[4]["results_csv"]
    d = run_episode(env)[4]["results_csv"]
    assert a == b and a != c
    assert d == ms.run_scenario(CROSSING, {"duration_ms": 1000})["results_csv"]
    assert ms.run_scenario(CROSSING, {"duration_ms": 1000, "seed": 5})["results_csv"] == a


def test_errors(ms, tmp_path):
    with pytest.raises(ms.Error, match="no_such.yaml"):
        ms.Scenario(tmp_path / "no_such.yaml")
    env = ms.Scenario(CROSSING, {"duration_ms": 200})
    with pytest.raises(ms.Error, match="reset"):
        env.step(None)
