"""`dribble bench train`: training speed of the ball-pushing agent (M1-R1, scene 1, one process).

- kinematic_episodes_per_minute: episodes of the kinematic model per wall minute (median over --runs);
- pybullet_episode_wall_s: wall time of one pybullet episode through the full stack (median of --pybullet-episodes,
  learning from scratch, so the episodes are of the early, slower kind), and the implied 50-episode wall time.
"""

from __future__ import annotations

import argparse
import statistics
import time


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--episodes", type=int, default=200, help="kinematic episodes per run (default 200)")
    parser.add_argument("--runs", type=int, default=3, help="kinematic runs (median reported)")
    parser.add_argument("--pybullet-episodes", type=int, default=3, help="pybullet episodes (0: skip)")


def _controller(task):
    from behaviour.rl.models import DiscreteModel, load_mdp
    from dribble.offline.training.push_episodes import make_controller
    from dribble.offline.training.sarsa import SarsaLambda, load_training_setup
    setup = load_training_setup()
    model = DiscreteModel.named("M1")
    agent = SarsaLambda(model.n_states, model.n_actions, setup.sarsa, seed=0)
    return make_controller(agent, model, load_mdp().rewards["R1"], task, setup)


def run(args: argparse.Namespace) -> dict:
    from dribble.offline.bench import settings_of
    from dribble.offline.scenes.definitions import load_scenes
    from dribble.offline.training.push_episodes import make_runner, pushing_task
    from dribble.offline.training.sarsa import epsilon_schedule, load_training_setup
    settings = settings_of(args).settings
    scene = load_scenes().scene("1")
    setup = load_training_setup()
    sarsa = setup.sarsa
    task = pushing_task(settings, scene.timeout_s, setup)
    rates = []
    for _ in range(max(1, args.runs)):
        c = _controller(task)
        runner = make_runner("kinematic", settings, c, task)
        t0 = time.perf_counter()
        for e in range(args.episodes):
            runner.run(c, scene, seed=e, epsilon=epsilon_schedule(e, args.episodes, sarsa.epsilon0, sarsa.decay))
        rates.append(args.episodes / (time.perf_counter() - t0) * 60.0)
    out = {"benchmark": "train", "kinematic_episodes_per_minute": statistics.median(rates),
           "kinematic_runs": rates, "kinematic_episodes_per_run": args.episodes}
    if args.pybullet_episodes > 0:
        c = _controller(task)
        runner = make_runner("pybullet", settings, c, task)
        walls, sims = [], []
        try:
            for e in range(args.pybullet_episodes):
                t0 = time.perf_counter()
                r = runner.run(c, scene, seed=e, epsilon=epsilon_schedule(e, 50, sarsa.epsilon0, sarsa.decay))
                walls.append(time.perf_counter() - t0)
                sims.append(r.time_s)
        finally:
            runner.close()
        out.update({"pybullet_episode_wall_s": statistics.median(walls), "pybullet_episode_sim_s": sims,
                    "pybullet_episode_walls_s": walls,
                    "pybullet_50_episode_wall_s_estimate": 50 * statistics.median(walls)})
    return out
