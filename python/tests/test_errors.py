"""Bad input crosses into Python as an exception with the C++ message."""
import numpy as np
import pytest

import kerb


def test_nan_actions_are_value_errors():
    env = kerb.CarRacing()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="steer is NaN"):
        env.step(np.array([np.nan, 0, 0], np.float32))
    hop = kerb.Hopper()
    hop.reset(seed=0)
    with pytest.raises(ValueError, match="NaN|not finite|infinite"):
        hop.step(np.array([0, np.nan, 0]))
    envs = kerb.VectorEnv("Pendulum-v1", num_envs=2)
    envs.reset()
    with pytest.raises(ValueError):
        envs.step(np.array([[0.0], [np.inf]], np.float32))


def test_wrong_shapes_and_types():
    env = kerb.CarRacing()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must have shape \(3,\), got \(2,\)"):
        env.step([0.0, 1.0])
    with pytest.raises(TypeError, match="array-like"):
        env.step("left")
    envs = kerb.VectorEnv("Pendulum-v1", num_envs=2)
    envs.reset()
    with pytest.raises(ValueError, match=r"actions must have shape \(2,1\), got \(3,1\)"):
        envs.step(np.zeros((3, 1), np.float32))
    with pytest.raises(TypeError, match="discrete action is an int"):
        kerb.CarRacing(continuous=False).step(0.5)


def test_bad_seeds_names_and_keywords():
    env = kerb.CarRacing()
    with pytest.raises(TypeError, match="seed must be an int or None, got str"):
        env.reset(seed="0")
    with pytest.raises(TypeError, match="got bool"):
        env.reset(seed=True)
    with pytest.raises(ValueError, match="seed must be >= 0"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match="unknown env 'CarRacing-v2'; Kerb has CarRacing-v3"):
        kerb.VectorEnv("CarRacing-v2", num_envs=1)
    with pytest.raises(TypeError, match="unexpected keyword argument 'frame_skp'"):
        kerb.VectorEnv("CarRacing-v3", num_envs=1, preprocess=True, frame_skp=2)
    with pytest.raises(ValueError, match="lap_complete_percent"):
        kerb.CarRacing(lap_complete_percent=1.5)


def test_register_gymnasium_needs_gymnasium():
    try:
        import gymnasium  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError):
            kerb.register_gymnasium()
        return
    import gymnasium
    ids = kerb.register_gymnasium()
    assert "kerb/CarRacing-v3" in ids
    env = gymnasium.make("kerb/CarRacing-v3")
    obs, _ = env.reset(seed=0)
    assert obs.shape == (96, 96, 3)
    env.step(env.action_space.sample())
