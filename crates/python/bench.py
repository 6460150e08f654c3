"""How fast the Python layer is, beside the raw batch engine in the same run.

For N = 1 024 and 4 096 copies of ``quatcopter/Hover-v0`` (random actions of
each chosen mode, 10 physics steps of 1 ms per env step):

- the native vector env: env-steps/s (one env step of all N copies counted
  as N env steps) and physics vehicle-steps/s (10 per env step);
- the raw batch engine in the same process: the one native call the env
  makes per env step (``Batch.step_with_voltages(u, 10)`` in ``voltages``
  mode, ``Batch.step_setpoints(mode, a, 10, ...)`` in a setpoint mode) on a
  batch of the same N with the same actions, nothing else around it
  (no observation, reward, action checks; a vehicle the batch stops is put
  back at its start, so all N keep flying);
- their ratio: the share of the batch's throughput the Python layer keeps;

and ``gymnasium.vector.SyncVectorEnv`` over the single env at N = 16 for
comparison. Each figure is measured ``--rounds`` times, the raw batch and
the env alternately (each a burst of ``--seconds``); the table shows the
median and, in brackets, the lowest and highest of the rounds. Wall-clock
figures: on a shared machine read the ratios, taken side by side.

    python crates/python/bench.py [--seconds 2] [--rounds 3] [--modes voltages,position]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import gymnasium as gym
import numpy as np

import quatcopter
import quatcopter.gym  # noqa: F401

PHYSICS_STEPS = 10
ENV = "quatcopter/Hover-v0"


def rate(fn, seconds: float) -> float:
    """Calls per second of ``fn`` over a burst of ``seconds`` (at least 3
    calls), after one call to warm up."""
    fn()
    calls, t0 = 0, time.perf_counter()
    while True:
        fn()
        calls += 1
        elapsed = time.perf_counter() - t0
        if elapsed >= seconds and calls >= 3:
            return calls / elapsed


def random_actions(space, n: int, k: int = 16):
    rng = np.random.default_rng(0)
    return [rng.uniform(space.low, space.high, (n, 4)).astype(np.float32) for _ in range(k)]


def native(n: int, mode: str):
    """A stepper of the native vector env: env steps per call = n."""
    envs = gym.make_vec(ENV, num_envs=n, vectorization_mode="vector_entry_point", action_mode=mode)
    envs.reset(seed=0)
    actions = random_actions(envs.single_action_space, n)
    k = [0]

    def step():
        envs.step(actions[k[0] % len(actions)])
        k[0] += 1

    return step, envs


def raw(n: int, mode: str):
    """A stepper of the bare batch engine: the env's native call per env
    step (the same actions, as float64), nothing else."""
    batch = quatcopter.Batch(quatcopter.load("hover"), n)
    scale = quatcopter.gym.ActionScale()
    low, high = quatcopter.gym.actions.bounds(mode)
    space = gym.spaces.Box(low, high, dtype=np.float32)
    actions = [np.asarray(a, np.float64) for a in random_actions(space, n)]
    k = [0]

    def restart_stopped():
        # A vehicle the batch stopped (non-finite, diverged) is no longer
        # stepped: put it back, as the env's autoreset would, so that the
        # batch keeps flying all N.
        stopped = np.flatnonzero(batch.statuses())
        if stopped.size:
            batch.reset(stopped)

    if mode == "voltages":

        def step():
            batch.step_with_voltages(actions[k[0] % len(actions)], PHYSICS_STEPS)
            restart_stopped()
            k[0] += 1

    else:

        def step():
            batch.step_setpoints(
                mode, actions[k[0] % len(actions)], PHYSICS_STEPS,
                scale.max_rate, scale.max_offset, scale.max_speed,
            )
            restart_stopped()
            k[0] += 1

    return step, None


def sync(n: int, mode: str):
    envs = gym.make_vec(ENV, num_envs=n, vectorization_mode="sync", action_mode=mode)
    envs.reset(seed=0)
    actions = random_actions(envs.single_action_space, n)
    k = [0]

    def step():
        envs.step(actions[k[0] % len(actions)])
        k[0] += 1

    return step, envs


def spread(xs) -> str:
    return f"{statistics.median(xs):>13,.0f} [{min(xs):,.0f}–{max(xs):,.0f}]"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=2.0, help="length of one burst, s")
    p.add_argument("--rounds", type=int, default=3, help="bursts per figure")
    p.add_argument("--modes", default="voltages,position", help="comma-separated action modes")
    p.add_argument("--sizes", default="1024,4096", help="comma-separated N")
    args = p.parse_args()
    modes = args.modes.split(",")
    for m in modes:
        quatcopter.gym.actions.bounds(m)  # a clear error for a bad mode
    print(f"quatcopter {quatcopter.__version__}: kernel {quatcopter.Batch.kernel()}, "
          f"{quatcopter.Batch.threads()} threads, {os.cpu_count()} CPUs; {ENV}, "
          f"{PHYSICS_STEPS} physics steps of 1 ms per env step; median [min–max] of "
          f"{args.rounds} bursts of {args.seconds} s")
    print(f"{'':40s}{'env-steps/s':>32s}{'vehicle-steps/s':>34s}{'of raw':>22s}")
    for mode in modes:
        for n in (int(s) for s in args.sizes.split(",")):
            env_step, envs = native(n, mode)
            raw_step, _ = raw(n, mode)
            e, r = [], []
            for _ in range(args.rounds):
                r.append(rate(raw_step, args.seconds) * n * PHYSICS_STEPS)
                e.append(rate(env_step, args.seconds) * n)
            envs.close()
            ratios = [x * PHYSICS_STEPS / y for x, y in zip(e, r)]
            print(f"{f'{mode}: native vector env, N = {n}':40s}{spread(e):>32s}"
                  f"{spread([x * PHYSICS_STEPS for x in e]):>34s}"
                  f"{statistics.median(ratios):>8.0%} [{min(ratios):.0%}–{max(ratios):.0%}]")
            print(f"{f'{mode}: raw batch call, N = {n}':40s}{spread([x / PHYSICS_STEPS for x in r]):>32s}"
                  f"{spread(r):>34s}")
        step, envs = sync(16, mode)
        s = [rate(step, args.seconds) * 16 for _ in range(args.rounds)]
        envs.close()
        print(f"{f'{mode}: SyncVectorEnv, N = 16':40s}{spread(s):>32s}{spread([x * PHYSICS_STEPS for x in s]):>34s}")


if __name__ == "__main__":
    main()
