"""Registration with Gymnasium, when it is importable (it is not a dependency of Kerb)."""


def _gym_space(space):
    import gymnasium
    from kerb import spaces
    if isinstance(space, spaces.Discrete):
        return gymnasium.spaces.Discrete(space.n)
    return gymnasium.spaces.Box(space.low, space.high, space.shape, space.dtype)


def _env_class():
    import gymnasium

    class KerbEnv(gymnasium.Env):
        """A Kerb env behind gymnasium.Env (what gymnasium.make("kerb/...") returns)."""
        metadata = {"render_modes": ["rgb_array"]}

        def __init__(self, kerb_id, render_mode=None, **kwargs):
            import kerb
            self._env = kerb.make(kerb_id, **kwargs)
            self.render_mode = render_mode
            self.observation_space = _gym_space(self._env.observation_space)
            self.action_space = _gym_space(self._env.action_space)

        def reset(self, *, seed=None, options=None):
            super().reset(seed=seed)
            return self._env.reset(seed=seed, options=options)

        def step(self, action):
            return self._env.step(action)

        def render(self):
            return self._env.render()

    return KerbEnv


def register_gymnasium():
    """Makes gymnasium.make("kerb/CarRacing-v3") (and the other ids of kerb.ENV_NAMES) work.
    Returns the registered ids; raises ImportError when Gymnasium is not installed."""
    import gymnasium
    from kerb import ENV_NAMES
    cls = _env_class()
    ids = []
    for name in ENV_NAMES:
        env_id = "kerb/" + name
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=cls, kwargs={"kerb_id": name},
                               max_episode_steps=None, disable_env_checker=True)
        ids.append(env_id)
    return ids
