"""Train a hover policy on quatcopter's native vector environment.

Evolution strategies (OpenAI-ES: antithetic Gaussian perturbations, rank-
shaped returns, Adam) on a linear policy from the 24 observations to the
four motor voltages of the paper (``action_mode="voltages"``: nothing of the
cascade flies), ``u = clip(0.7 + b + W obs, 0, 1)`` (0.7 holds the weight:
Ω_hover / Ω_idle = 700 / 1000). Every generation flies all perturbed
policies at once, each from the same starts, in one vector environment of
``pairs * 2 * starts`` copies (one Batch call per env step); then the
trained policy is flown from 100 new random starts and the script prints
how long training took and how well the result hovers.

Needs numpy and gymnasium only (``pip install './crates/python[gym]'``):

    python examples/train_hover.py [--generations 200] [--seed 0]
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import quatcopter.gym  # noqa: F401  (registers quatcopter/Hover-v0)

OBS = 24
ACT = 4
HOVER_VOLTAGE = 0.7


def act(theta: np.ndarray, obs: np.ndarray) -> np.ndarray:
    """Voltages for a batch of observations; ``theta`` is (P, 4 * 25) per
    row of ``obs`` (P, 24)."""
    w = theta[:, : ACT * OBS].reshape(-1, ACT, OBS)
    b = theta[:, ACT * OBS :]
    u = HOVER_VOLTAGE + b + np.einsum("pij,pj->pi", w, obs)
    return np.clip(u, 0.0, 1.0).astype(np.float32)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--generations", type=int, default=200)
    p.add_argument("--pairs", type=int, default=24, help="antithetic pairs per generation")
    p.add_argument("--starts", type=int, default=4, help="random starts per policy")
    p.add_argument("--episode", type=float, default=3.0, help="training episode length, s")
    p.add_argument("--sigma", type=float, default=0.02)
    p.add_argument("--lr", type=float, default=0.02)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()

    rng = np.random.default_rng(args.seed)
    dim = ACT * (OBS + 1)
    theta = np.zeros(dim)
    m = np.zeros(dim)
    v = np.zeros(dim)
    pop = 2 * args.pairs
    n = pop * args.starts
    steps = int(round(args.episode / 0.01))
    envs = gym.make_vec(
        "quatcopter/Hover-v0",
        num_envs=n,
        vectorization_mode="vector_entry_point",
        episode_seconds=args.episode,
    )
    # Copy k of the vector env flies policy k // starts from start k % starts:
    # every policy meets the same starts (common random numbers).
    print(f"training: {args.generations} generations of {pop} policies x {args.starts} starts "
          f"({n} copies in one batch), {args.episode} s episodes at 100 Hz")
    t0 = time.perf_counter()
    physics = 0
    for g in range(args.generations):
        eps = rng.standard_normal((args.pairs, dim))
        perturbed = np.concatenate([theta + args.sigma * eps, theta - args.sigma * eps])
        per_copy = np.repeat(perturbed, args.starts, axis=0)
        # The same starts for every copy group: seeds repeat with period `starts`.
        seeds = [int(rng.integers(1 << 31)) for _ in range(args.starts)]
        obs, _ = envs.reset(seed=[seeds[k % args.starts] for k in range(n)])
        total = np.zeros(n)
        alive = np.ones(n, dtype=bool)
        for _ in range(steps):
            obs, reward, terminated, truncated, _ = envs.step(act(per_copy, obs))
            total += np.where(alive, reward, 0.0)
            alive &= ~(terminated | truncated)
            physics += n * 10
            if not alive.any():
                break
        returns = total.reshape(pop, args.starts).mean(axis=1)
        ranks = np.empty(pop)
        ranks[np.argsort(returns)] = np.arange(pop)
        shaped = ranks / (pop - 1) - 0.5
        grad = (shaped[: args.pairs] - shaped[args.pairs :]) @ eps / (args.pairs * args.sigma)
        # Adam ascent.
        m = 0.9 * m + 0.1 * grad
        v = 0.999 * v + 0.001 * grad * grad
        mh = m / (1 - 0.9 ** (g + 1))
        vh = v / (1 - 0.999 ** (g + 1))
        theta = theta + args.lr * mh / (np.sqrt(vh) + 1e-8)
        if g % 10 == 0 or g == args.generations - 1:
            print(f"  generation {g:4d}: mean return {returns.mean():7.2f} (best {returns.max():7.2f} of {steps})")
    train_time = time.perf_counter() - t0
    envs.close()

    # Evaluation: 100 new random starts, 5 s each (the task's default).
    test = gym.make_vec("quatcopter/Hover-v0", num_envs=100, vectorization_mode="vector_entry_point")
    obs, _ = test.reset(seed=10_000 + args.seed)
    policy = np.repeat(theta[None, :], 100, axis=0)
    start_error = np.linalg.norm(obs[:, 0:3], axis=1)
    alive = np.ones(100, dtype=bool)
    errors = []
    for _ in range(500):
        obs, _, terminated, truncated, _ = test.step(act(policy, obs))
        done = terminated | truncated
        errors.append(np.where(alive, np.linalg.norm(obs[:, 0:3], axis=1), np.nan))
        lost = alive & terminated
        alive &= ~lost
        if done.all():
            break
    test.close()
    errors = np.array(errors)
    last_second = errors[-100:]
    print(f"trained in {train_time:.1f} s on this machine "
          f"({physics / train_time / 1e6:.1f} M physics vehicle-steps/s through the vector env)")
    print(f"evaluation: 100 random starts (start error mean {start_error.mean():.2f} m, "
          f"max {start_error.max():.2f} m), 5 s each")
    print(f"  held hover for the whole 5 s: {alive.sum()} of 100")
    if alive.any():
        final = errors[-1][alive]
        rms_last = np.sqrt(np.nanmean(last_second[:, alive] ** 2))
        print(f"  position error at 5 s: mean {final.mean():.3f} m, max {final.max():.3f} m; "
              f"RMS over the last second {rms_last:.3f} m")


if __name__ == "__main__":
    main()
