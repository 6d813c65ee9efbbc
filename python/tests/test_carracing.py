"""CarRacing-v3 through Python against Gymnasium's own runs (tests/data/gymnasium-vectors), with the
C++ tests' tolerances: the seed-0 track bit for bit, and the scripted runs' rewards, tile counts
and endings exactly, the car's position to the micrometre until Box2D 2.4's joint limit differs."""
import math

import numpy as np
import pytest

import kerb


def test_seed0_track_is_gymnasiums_bit_for_bit(vectors):
    ref = vectors("track_seed0.json")
    env = kerb.CarRacing()
    obs, info = env.reset(seed=0)
    assert obs.shape == (96, 96, 3) and obs.dtype == np.uint8 and info == {}
    track = env.track()
    assert track.shape == (319, 4)
    assert np.array_equal(track, np.array(ref["track"]))
    hull = env.hull()
    assert hull["position"][0] == pytest.approx(ref["state_after_reset"]["hull_pos"][0], abs=1e-5)
    assert hull["position"][1] == pytest.approx(ref["state_after_reset"]["hull_pos"][1], abs=1e-5)
    assert env.tile_visited_count == 2  # the reset step touches tiles 0 and 1


def replay(env, run, exact_until, tol, discrete=False):
    env.reset(seed=0)
    max_dev = 0.0
    for i, s in enumerate(run["steps"]):
        action = s["action"] if discrete else np.asarray(s["action"], dtype=np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        x, y = env.hull()["position"]
        dev = math.hypot(x - s["hull_pos"][0], y - s["hull_pos"][1])
        max_dev = max(max_dev, dev)
        if i < exact_until:
            assert dev < tol, f"step {i}"
        assert reward == pytest.approx(s["reward"], abs=1e-9), f"step {i}"
        assert info["tiles_visited"] == s["tile_visited_count"], f"step {i}"
        assert (terminated, truncated) == (s["terminated"], s["truncated"]), f"step {i}"
    return max_dev


def test_script_a_rewards_and_tiles_agree_throughout(vectors):
    assert replay(kerb.CarRacing(), vectors("run_seed0_scriptA.json"), 66, 1e-3) < 1.0


def test_script_d_leaves_the_playfield_on_the_same_step(vectors):
    run = vectors("run_seed0_scriptD.json")
    replay(kerb.CarRacing(), run, len(run["steps"]), 1e-3)
    assert len(run["steps"]) == 310 and run["steps"][-1]["reward"] == -100.0


def test_script_b_discrete(vectors):
    run = vectors("run_seed0_scriptB_discrete.json")
    env = kerb.CarRacing(continuous=False)
    assert isinstance(env.action_space, kerb.spaces.Discrete) and env.action_space.n == 5
    replay(env, run, len(run["steps"]), 0.05, discrete=True)


def test_time_limit_truncates_at_the_thousandth_step(vectors):
    ref = vectors("do_nothing_seed0.json")
    env = kerb.CarRacing()
    env.reset(seed=0)
    total, zero = 0.0, np.zeros(3, dtype=np.float32)
    for i in range(1000):
        _, r, terminated, truncated, _ = env.step(zero)
        assert r == pytest.approx(ref["rewards"][i], abs=1e-9), f"step {i}"
        total += r
        assert truncated == (i == ref["first_end_index"]) and not terminated
    assert total == pytest.approx(ref["total_reward_until_first_end"], abs=1e-9)


def test_render_and_spaces():
    env = kerb.CarRacing()
    env.reset(seed=3)
    frame = env.render()
    assert frame.shape == (400, 600, 3) and frame.dtype == np.uint8 and frame.std() > 0
    a = env.action_space.sample(np.random.default_rng(0))
    assert env.action_space.contains(a) and a.dtype == np.float32
    assert env.observation_space.shape == (96, 96, 3)
