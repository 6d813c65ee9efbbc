"""Steps/s through Python against the same loop in C++, in one process (ratios, not absolute
speeds, are what this shared machine can compare). Run from the build tree:
    PYTHONPATH=build/python /usr/bin/python3 python/tools/bench.py [--steps N] [--envs N] [--threads N]
"""
import argparse
import time

import numpy as np

import kerb


def python_single(name, steps, rng, **kw):
    env = kerb.make(name, **kw)
    env.reset(seed=0)
    space = env.action_space
    actions = [space.sample(rng) for _ in range(steps)]
    t0 = time.perf_counter()
    for a in actions:
        _, _, term, trunc, _ = env.step(a)
        if term or trunc:
            env.reset()
    return steps / (time.perf_counter() - t0)


def python_vector(name, num_envs, threads, steps, rng, **kw):
    envs = kerb.VectorEnv(name, num_envs=num_envs, threads=threads, seed=0, **kw)
    envs.reset()
    space = envs.single_action_space
    calls = max(1, steps // num_envs)
    if isinstance(space, kerb.spaces.Discrete):
        actions = rng.integers(space.n, size=(calls, num_envs))
    else:
        actions = rng.uniform(space.low, space.high, size=(calls, num_envs) + space.shape).astype(np.float32)
    t0 = time.perf_counter()
    for a in actions:
        envs.step(a)
    return calls * num_envs / (time.perf_counter() - t0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--envs", type=int, default=8)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    cases = [
        ("CarRacing-v3, one env", lambda: python_single("CarRacing-v3", args.steps, rng),
         lambda: kerb._kerb._cpp_steps_per_s("CarRacing-v3", 1, 1, args.steps)),
        (f"CarRacing-v3, VectorEnv {args.envs} envs / {args.threads} threads",
         lambda: python_vector("CarRacing-v3", args.envs, args.threads, args.steps, rng),
         lambda: kerb._kerb._cpp_steps_per_s("CarRacing-v3", args.envs, args.threads, args.steps)),
        (f"CarRacing-v3 preprocessed (4x84x84), VectorEnv {args.envs} envs / {args.threads} threads",
         lambda: python_vector("CarRacing-v3", args.envs, args.threads, args.steps // 4, rng, preprocess=True),
         lambda: kerb._kerb._cpp_steps_per_s("CarRacing-v3", args.envs, args.threads, args.steps // 4, preprocess=True)),
        ("Hopper-v4, one env", lambda: python_single("Hopper-v4", args.steps, rng),
         lambda: kerb._kerb._cpp_steps_per_s("Hopper-v4", 1, 1, args.steps)),
        (f"Hopper-v4, VectorEnv {args.envs} envs / {args.threads} threads",
         lambda: python_vector("Hopper-v4", args.envs, args.threads, args.steps, rng),
         lambda: kerb._kerb._cpp_steps_per_s("Hopper-v4", args.envs, args.threads, args.steps)),
    ]
    print(f"{'case':<70} {'Python steps/s':>15} {'C++ steps/s':>12} {'Python/C++':>10}")
    for label, py, cpp in cases:
        best_py, best_cpp = 0.0, 0.0
        for _ in range(args.repeat):  # alternated, best of each: the machine's speed drifts
            best_py = max(best_py, py())
            best_cpp = max(best_cpp, cpp())
        print(f"{label:<70} {best_py:>15.0f} {best_cpp:>12.0f} {best_py / best_cpp:>10.2f}")


if __name__ == "__main__":
    main()
