"""`dribble train`: learn the ball-pushing policy with SARSA(λ) (paper §2.3, Fig. 4)."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from dribble.cli.common import (
    add_config_arguments,
    add_executor_arguments,
    add_json_argument,
    executor_from_args,
    print_json,
    result_command,
)
from dribble.core.errors import DribbleError


def register(sub) -> None:
    p = sub.add_parser("train", help="train the ball-pushing agent (SARSA(lambda), models M1/M2, rewards R1/R2)",
                       description="K independent runs of N episodes of the 1-D ball-pushing task (scene 1), each a "
                                   "unit of work on the executor (--executor local: this machine's cores; ray: a Ray "
                                   "cluster); each finished run is saved at once (interrupt and call again "
                                   "to resume). Writes per-episode CSV, Q-tables (.npz), learning curves with 95%% "
                                   "confidence intervals and a results file.")
    from behaviour.rl.models import model_names
    p.add_argument("--model", choices=model_names(), default="M1",
                   help="MDP model of behaviour/rl/mdp.yaml (default M1); the *-fast ones span the walk's range "
                        "and need behaviour.speed_range: walk (--scenario fast-walk)")
    p.add_argument("--reward", choices=("R1", "R2"), default="R1")
    p.add_argument("--all", action="store_true", help="all four model/reward combinations, one figure")
    p.add_argument("--episodes", type=int, default=100, help="episodes per run (default 100)")
    p.add_argument("--runs", type=int, default=10, help="independent runs (default 10)")
    p.add_argument("--sim", choices=("kinematic", "pybullet"), default="kinematic")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, required=True, metavar="DIR")
    p.add_argument("--timeout-s", type=float, help="episode timeout (s; default: the scene's timeout_s)")
    p.add_argument("--eval-episodes", type=int, metavar="N",
                   help="greedy evaluation episodes per run on held-out seeds (default: training.yaml evaluation)")
    p.add_argument("--episode-end", choices=("paper", "ball-out"),
                   help="paper: only the robot crossing the goal line (or a failure: off the carpet, timeout, fall) "
                        "ends an episode; ball-out: the ball leaving the field ends it too, as a failure (default: "
                        "training.yaml episode.end_on_ball_out)")
    p.add_argument("--no-baselines", action="store_true",
                   help="skip the constant-speed baselines (training.yaml baselines) on the same seeds")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.add_argument("--export-policy", type=Path, metavar="FILE",
                   help="write the best run's Q-table as a pushing policy file (rho-only vx models: M1, M1-fast; "
                        "selection and provenance: dribble/offline/training/export.py); needs one --model")
    add_config_arguments(p)
    add_executor_arguments(p, os.cpu_count() or 1)
    add_json_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from dribble.offline.training.report import write_report
    from dribble.offline.training.runner import (
        COMBOS,
        MAX_EPISODES,
        TrainSpec,
        baselines_for,
        check_model_range,
        train,
    )
    from dribble.offline.training.sarsa import load_training_setup
    from dribble.robot.configuration import load_settings
    if args.episodes < 1 or args.runs < 1:
        raise DribbleError("--episodes and --runs must be at least 1")
    if args.episodes > MAX_EPISODES:
        raise DribbleError(f"--episodes must be at most {MAX_EPISODES} (the evaluation seeds start there)")
    if args.eval_episodes is not None and args.eval_episodes < 0:
        raise DribbleError("--eval-episodes must be >= 0")
    settings = load_settings(args.robot, args.location, args.scenario, args.config).settings  # fail early
    if args.export_policy is not None and args.all:
        raise DribbleError("--export-policy exports one model's policy: give --model, not --all")
    if args.export_policy is not None:
        from behaviour.rl.models import load_mdp
        spec = load_mdp().models[args.model]
        if spec.action_kind != "vx" or [f.name for f in spec.features] != ["rho"]:
            raise DribbleError(f"--export-policy: model {args.model} has no interpolated policy (the robot's policy "
                               f"needs a rho-only state and vx actions: M1, M1-fast)")
    combos = COMBOS if args.all else ((args.model, args.reward),)
    for m, _ in combos:
        check_model_range(m, settings)
    specs = [TrainSpec(model=m, reward=r, episodes=args.episodes, runs=args.runs, sim=args.sim, seed=args.seed,
                       out=str(args.out), timeout_s=args.timeout_s, robot=args.robot, location=args.location,
                       scenario=args.scenario, config=tuple(args.config), eval_episodes=args.eval_episodes,
                       end_on_ball_out=None if args.episode_end is None else args.episode_end == "ball-out")
             for m, r in combos]
    jobs = list(specs)
    if not args.no_baselines:
        jobs += baselines_for(specs[0], load_training_setup().baselines.constant_vx_mm_s)
    try:
        with executor_from_args(args, progress=not args.no_progress and not args.json) as executor:
            done = train(jobs, executor)
    except KeyboardInterrupt:
        print("dribble train: interrupted; finished runs are kept in "
              f"{args.out} (call again, with either executor, to resume)", file=sys.stderr)
        return 130
    command = result_command(sys.argv[1:])
    summary = write_report(args.out, [s.combo for s in specs], command)
    exported = None
    if args.export_policy is not None:
        from dribble.offline.training.export import export_policy
        sim = {"kinematic": "kinematic model (dribble/offline/kinematic_model.py) with the full dribbling cognition",
               "pybullet": "pybullet (full stack: walking engine, loop, dribbling cognition)"}[args.sim]
        exported = export_policy(args.out, specs[0].combo, args.export_policy, command, sim)
    if args.json:
        print_json({"out": str(args.out), "runs_trained_now": len(done), "summary": summary,
                    "exported_policy": None if exported is None else {"file": str(args.export_policy),
                                                                      "metadata": exported}})
    else:
        for combo, e in summary["combos"].items():
            conv = e["convergence"]["mean_curve_episode"]
            print(f"{combo}: {e['runs']} runs x {e['episodes']} episodes; final time "
                  f"{e['final']['time_s']['mean']:.1f} s, faults {e['final']['faults_pct']['mean']:.1f} %, "
                  f"F {e['final']['fitness']['mean']:.0f}, "
                  f"{'not converged' if conv is None else f'converged at episode {conv}'}")
        if summary.get("best_constant"):
            print(f"best constant speed: {summary['best_constant']}")
        print(f"results: {args.out / 'results.md'}")
        if exported is not None:
            print(f"policy: {args.export_policy} (run {exported['selected_run']} of {specs[0].combo})")
    return 0
