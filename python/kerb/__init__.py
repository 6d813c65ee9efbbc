"""Kerb's environments, stepped in C++: Gymnasium's CarRacing-v3, Pendulum-v1 and v4 MuJoCo tasks.

    import kerb
    env = kerb.CarRacing()                 # or kerb.make("CarRacing-v3"), kerb.Hopper(), ...
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    envs = kerb.VectorEnv("CarRacing-v3", num_envs=8, threads=2, seed=0)   # GIL released
    kerb.register_gymnasium()              # gymnasium.make("kerb/CarRacing-v3"), if gymnasium is there
"""
from kerb._kerb import CarRacing, Env, Locomotion, VectorEnv
from kerb import spaces
from kerb.gym import register_gymnasium

__all__ = ["CarRacing", "Pendulum", "Hopper", "Walker2d", "HalfCheetah", "Ant", "Env", "Locomotion",
           "VectorEnv", "make", "spaces", "register_gymnasium", "ENV_NAMES"]

ENV_NAMES = ("CarRacing-v3", "Pendulum-v1", "Hopper-v4", "Walker2d-v4", "HalfCheetah-v4", "Ant-v4")


def Hopper(**kwargs):
    """Gymnasium's Hopper-v4 (float64 observations; Gymnasium's keyword arguments)."""
    return Locomotion("hopper", **kwargs)


def Walker2d(**kwargs):
    """Gymnasium's Walker2d-v4."""
    return Locomotion("walker2d", **kwargs)


def HalfCheetah(**kwargs):
    """Gymnasium's HalfCheetah-v4."""
    return Locomotion("halfcheetah", **kwargs)


def Ant(**kwargs):
    """Gymnasium's Ant-v4 (use_contact_forces=False by default, as v4's)."""
    return Locomotion("ant", **kwargs)


def Pendulum(**kwargs):
    """Gymnasium's Pendulum-v1 (float32 observations)."""
    return Env("Pendulum-v1", **kwargs)


_LOCOMOTION = {"Hopper-v4": Hopper, "Walker2d-v4": Walker2d, "HalfCheetah-v4": HalfCheetah, "Ant-v4": Ant}


def make(name, **kwargs):
    """One env by its Gymnasium id: CarRacing-v3, Pendulum-v1, Hopper-v4, Walker2d-v4, HalfCheetah-v4, Ant-v4."""
    if name == "CarRacing-v3" and not kwargs.get("preprocess", False):
        return CarRacing(**kwargs)
    if name in _LOCOMOTION:
        return _LOCOMOTION[name](**kwargs)
    return Env(name, **kwargs)
