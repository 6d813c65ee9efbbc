"""kerb.VectorEnv: batched steps on Kerb's threads, same-step auto-reset with the final
observation kept, RecordEpisodeStatistics' returns and lengths, and the same episodes as the
single env under the same seeds."""
import numpy as np
import pytest

import kerb


def test_auto_reset_and_episode_statistics():
    envs = kerb.VectorEnv("Pendulum-v1", num_envs=3, threads=2, seed=7)
    obs, _ = envs.reset()
    assert obs.shape == (3, 3) and obs.dtype == np.float32
    rng = np.random.default_rng(0)
    returns = np.zeros(3)
    for t in range(200):
        actions = rng.uniform(-2, 2, size=(3, 1)).astype(np.float32)
        obs, reward, terminated, truncated, info = envs.step(actions)
        returns += reward
        if t < 199:
            assert not truncated.any() and "episode" not in info
    assert truncated.all() and not terminated.any()
    assert info["_episode"].all() and info["_final_obs"].all()
    assert np.array_equal(info["episode"]["l"], [200, 200, 200])
    np.testing.assert_allclose(info["episode"]["r"], returns, rtol=1e-12)
    assert not np.array_equal(info["final_obs"], obs)  # obs is already the next episode's first


def test_env_i_is_the_single_env_with_seed_plus_i():
    envs = kerb.VectorEnv("Pendulum-v1", num_envs=2, seed=40)
    single = kerb.Pendulum()
    vobs, _ = envs.reset()
    sobs, _ = single.reset(seed=41)
    assert np.array_equal(vobs[1], sobs)
    for t in range(50):
        a = np.full((2, 1), np.sin(t), dtype=np.float32)
        vobs, vr, *_ = envs.step(a)
        sobs, sr, *_ = single.step(a[1])
        assert np.array_equal(vobs[1], sobs) and vr[1] == sr


def test_carracing_frames_and_the_reports_pipeline():
    raw = kerb.VectorEnv("CarRacing-v3", num_envs=2, seed=0)
    obs, _ = raw.reset()
    assert obs.shape == (2, 96, 96, 3) and obs.dtype == np.uint8
    single = kerb.CarRacing()
    sobs, _ = single.reset(seed=0)
    assert np.array_equal(obs[0], sobs)
    obs, reward, *_ = raw.step(np.tile(np.array([0, 1, 0], np.float32), (2, 1)))
    sobs, sr, *_ = single.step(np.array([0, 1, 0], np.float32))
    assert np.array_equal(obs[0], sobs) and reward[0] == sr
    pipe = kerb.VectorEnv("CarRacing-v3", num_envs=2, threads=2, seed=0, preprocess=True)
    obs, _ = pipe.reset()
    assert obs.shape == (2, 4, 84, 84) and pipe.single_observation_space.shape == (4, 84, 84)
    disc = kerb.VectorEnv("CarRacing-v3", num_envs=2, seed=0, continuous=False)
    disc.reset()
    disc.step(np.array([3, 1]))
    with pytest.raises(ValueError, match=r"actions\[1\] must be in \[0, 5\)"):
        disc.step(np.array([3, 7]))


def test_mujoco_vector_env():
    envs = kerb.VectorEnv("Hopper-v4", num_envs=2, seed=3)
    obs, _ = envs.reset()
    assert obs.shape == (2, 11) and obs.dtype == np.float32
    single = kerb.Hopper()
    sobs, _ = single.reset(seed=3)
    assert np.array_equal(obs[0], sobs.astype(np.float32))
