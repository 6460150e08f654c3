"""How fast the Python layer is, beside the raw batch engine in the same run.

For N = 1 024 and 4 096 copies of ``quatcopter/Hover-v0`` (random actions of
the chosen mode, 10 physics steps of 1 ms per env step):

- the native vector env: env-steps/s (one env step of all N copies counted
  as N env steps) and physics vehicle-steps/s;
- the raw batch engine in the same process: ``Batch.step_with_voltages(u,
  10)`` (``voltages`` mode) on a batch of the same N, the same number of
  calls, no environment around it: physics vehicle-steps/s;
- their ratio: the share of the batch's throughput the Python layer keeps;

and ``gymnasium.vector.SyncVectorEnv`` over the single env at N = 16 for
comparison. Wall-clock figures: on a shared machine read the ratios, which
are measured back to back in the same run (each figure the best of
several short bursts, the raw batch's before and after the env's).

    python crates/python/bench.py [--seconds 3] [--mode voltages]
"""

from __future__ import annotations

import argparse
import os
import time

import gymnasium as gym
import numpy as np

import quatcopter
import quatcopter.gym  # noqa: F401

PHYSICS_STEPS = 10


def timed(fn, seconds: float) -> float:
    """Calls per second of ``fn``: the best of 5 bursts of ``seconds / 5``
    each (at least 3 calls), so that a burst slowed by other work on a
    shared machine does not count."""
    fn()  # warm up
    best = 0.0
    for _ in range(5):
        calls, t0 = 0, time.perf_counter()
        while True:
            fn()
            calls += 1
            elapsed = time.perf_counter() - t0
            if elapsed >= seconds / 5 and calls >= 3:
                break
        best = max(best, calls / elapsed)
    return best


def native(n: int, mode: str, seconds: float) -> float:
    """Env steps per second of the native vector env (counting N per call)."""
    envs = gym.make_vec("quatcopter/Hover-v0", num_envs=n, vectorization_mode="vector_entry_point",
                        action_mode=mode)
    envs.reset(seed=0)
    rng = np.random.default_rng(0)
    low, high = envs.single_action_space.low, envs.single_action_space.high
    actions = [rng.uniform(low, high, (n, 4)).astype(np.float32) for _ in range(16)]
    k = [0]

    def step():
        envs.step(actions[k[0] % 16])
        k[0] += 1

    rate = timed(step, seconds)
    envs.close()
    return rate * n


def raw(n: int, seconds: float) -> float:
    """Physics vehicle-steps per second of the bare batch engine: the same
    Batch call the env makes (voltages held over 10 steps), nothing else."""
    batch = quatcopter.Batch(quatcopter.load("hover"), n)
    u = np.full((n, 4), 0.7)

    def step():
        batch.step_with_voltages(u, PHYSICS_STEPS)
        if np.any(batch.statuses()):
            batch.reset()

    return timed(step, seconds) * n * PHYSICS_STEPS


def sync(n: int, mode: str, seconds: float) -> float:
    envs = gym.make_vec("quatcopter/Hover-v0", num_envs=n, vectorization_mode="sync", action_mode=mode)
    envs.reset(seed=0)
    rng = np.random.default_rng(0)
    low, high = envs.single_action_space.low, envs.single_action_space.high

    def step():
        envs.step(rng.uniform(low, high, (n, 4)).astype(np.float32))

    rate = timed(step, seconds)
    envs.close()
    return rate * n


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=3.0, help="time per measurement")
    p.add_argument("--mode", default="voltages", choices=quatcopter.gym.MODES)
    args = p.parse_args()
    print(f"quatcopter {quatcopter.__version__}: kernel {quatcopter.Batch.kernel()}, "
          f"{quatcopter.Batch.threads()} threads, {os.cpu_count()} CPUs; "
          f"Hover-v0, action_mode={args.mode}, {PHYSICS_STEPS} physics steps of 1 ms per env step")
    print(f"{'':34s}{'env-steps/s':>14s}{'vehicle-steps/s':>18s}{'of raw batch':>14s}")
    for n in (1024, 4096):
        # Interleaved, best of each: the ratio is of two figures taken
        # side by side.
        r = max(raw(n, args.seconds / 2), raw(n, args.seconds / 2))
        e = native(n, args.mode, args.seconds)
        r = max(r, raw(n, args.seconds / 2))
        print(f"{'native vector env, N = ' + str(n):34s}{e:14,.0f}{e * PHYSICS_STEPS:18,.0f}"
              f"{e * PHYSICS_STEPS / r:13.0%}")
        print(f"{'raw Batch.step_with_voltages':34s}{r / PHYSICS_STEPS:14,.0f}{r:18,.0f}{'100%':>14s}")
    s = sync(16, args.mode, args.seconds)
    print(f"{'SyncVectorEnv, N = 16':34s}{s:14,.0f}{s * PHYSICS_STEPS:18,.0f}")


if __name__ == "__main__":
    main()
