"""The MuJoCo tasks through Python against Gymnasium's own v4 runs on this MuJoCo: every
observation, reward and ending bit for bit, as the C++ tests check them."""
import numpy as np
import pytest

import kerb

TASKS = [("hopper", kerb.Hopper), ("walker2d", kerb.Walker2d), ("half_cheetah", kerb.HalfCheetah), ("ant", kerb.Ant)]


@pytest.mark.parametrize("stem,make", TASKS)
def test_scripted_runs_are_gymnasiums_bit_for_bit(mujoco_vectors, stem, make):
    env = make(reset_noise_scale=0.0)
    obs, info = env.reset(seed=0)
    assert obs.dtype == np.float64
    assert np.array_equal(obs, np.array(mujoco_vectors(f"{stem}_v4_script_reset.json")["reset_obs"]))
    steps = mujoco_vectors(f"{stem}_v4_script.jsonl")
    n = 0
    for s in steps:
        obs, reward, terminated, truncated, info = env.step(np.array(s["action"]))
        assert np.array_equal(obs, np.array(s["obs"])), f"obs at step {s['t']}"
        assert reward == s["reward"], f"step {s['t']}"
        assert (terminated, truncated) == (s["terminated"], s["truncated"])
        for key in ("x_position", "x_velocity", "y_position", "y_velocity", "reward_ctrl", "reward_run"):
            if key in s and key in info:
                assert info[key] == s[key], f"{key} at step {s['t']}"
        n += 1
        if terminated or truncated:
            break
    assert n == len(steps)


@pytest.mark.parametrize("stem,make", TASKS)
def test_seeded_resets_are_gymnasiums(mujoco_vectors, stem, make):
    for run in mujoco_vectors(f"{stem}_v4_seeded.jsonl")[:3]:
        env = make()
        obs, _ = env.reset(seed=run["seed"])
        assert np.array_equal(obs, np.array(run["reset_obs"]))
        assert np.array_equal(env.qpos(), np.array(run["reset_qpos"]))
        for s in run["steps"][:20]:
            obs, reward, *_ = env.step(np.array(s["action"]))
            assert reward == s["reward"]


def test_keywords_are_gymnasiums_and_unknown_ones_are_refused():
    env = kerb.Hopper(terminate_when_unhealthy=False, healthy_z_range=(0.5, 10))
    env.reset(seed=1)
    with pytest.raises(TypeError, match="unexpected keyword argument 'healthy_zz'"):
        kerb.Hopper(healthy_zz=1)
    with pytest.raises(ValueError, match="reset_noise_scale"):
        kerb.Ant(reset_noise_scale=-1)
