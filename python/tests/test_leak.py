"""10^5 steps through the binding leave the resident set flat: no observation, info dict or
action array is kept alive by the C++ side."""
import numpy as np

import kerb


def rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 // 1024


def test_no_leak_over_a_hundred_thousand_steps():
    env = kerb.CarRacing()
    env.reset(seed=0)
    envs = kerb.VectorEnv("Pendulum-v1", num_envs=4, seed=0)
    envs.reset()
    a = np.array([0.0, 0.3, 0.0], np.float32)
    va = np.zeros((4, 1), np.float32)

    def run(n):
        for _ in range(n):
            obs, r, term, trunc, info = env.step(a)
            if term or trunc:
                env.reset()
            envs.step(va)

    run(5_000)  # allocator and caches settle
    before = rss_kb()
    run(50_000)  # 50K CarRacing steps + 50K vector steps of 4 envs
    growth = rss_kb() - before
    # One leaked 96x96x3 frame per step would be 1.4 GB; one leaked info dict ~10 MB.
    assert growth < 4_000, f"RSS grew by {growth} KB over 10^5 steps"
