"""`dribble tune-flc`: Eq. (2) — tune the TSK-FLC fuzzy-set parameters with Differential Evolution on the
kinematic model, write them as YAML with provenance, and compare linear vs untuned vs tuned FLC on held-out
scenes (Markdown + PNG)."""

from __future__ import annotations

import argparse
import hashlib
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

from dribble.cli.common import add_config_arguments, add_json_argument, load_from_args, print_json
from dribble.errors import DribbleError

REPO_ROOT = Path(__file__).resolve().parents[2]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("tune-flc", help="tune the alignment FLC with Differential Evolution (Eq. 2)",
                       description=__doc__)
    p.add_argument("--scenes", type=int, required=True, metavar="N", help="training scenes S")
    p.add_argument("--generations", type=int, required=True, metavar="G", help="DE generations (in total)")
    p.add_argument("--seed", type=int, required=True, metavar="S", help="seed of DE, scenes and noise")
    p.add_argument("--out", type=Path, required=True, metavar="FILE", help="tuned parameter YAML to write")
    p.add_argument("--report", type=Path, metavar="FILE.md",
                   help="comparison report (default: FILE with .md); the PNG is written beside it")
    p.add_argument("--heldout", type=int, default=6, metavar="N",
                   help="random held-out scenes besides the three Fig. 3 scenes (default 6)")
    p.add_argument("--workers", type=int, default=2, help="DE worker processes (default 2)")
    p.add_argument("--popsize", type=int, help="override the DE popsize of behaviour/tuning.yaml")
    p.add_argument("--checkpoint", type=Path, metavar="FILE.npz",
                   help="per-generation checkpoint (default: FILE with .ckpt.npz)")
    p.add_argument("--resume", action="store_true", help="continue from the checkpoint")
    p.add_argument("--tuning", type=Path, metavar="FILE", help="tuning setup (default behaviour/tuning.yaml)")
    p.add_argument("--kinematic", type=Path, metavar="FILE", help="kinematic model (default behaviour/kinematic.yaml)")
    add_config_arguments(p)
    add_json_argument(p)
    p.set_defaults(handler=run)


def code_version() -> str:
    """Package version, git revision if any, and a digest of the behaviour sources and rule bases."""
    from importlib import metadata
    try:
        version = metadata.version("nao-dribble")
    except metadata.PackageNotFoundError:
        version = "unknown"
    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO_ROOT, capture_output=True,
                             text=True, timeout=10).stdout.strip() or "none"
    except (OSError, subprocess.SubprocessError):
        rev = "none"
    h = hashlib.sha256()
    base = REPO_ROOT / "behaviour"
    for f in sorted(list(base.glob("*.py")) + list(base.glob("*.yaml")) + list((base / "flc").glob("*_gain*.yaml"))):
        h.update(f.name.encode())
        h.update(f.read_bytes())
    return f"nao-dribble {version}, git {rev}, behaviour sha256 {h.hexdigest()[:16]}"


def run(args: argparse.Namespace) -> int:
    from behaviour.comparison import SimulatorEntry, compare, load_scenes, markdown, plot_paths, summary
    from behaviour.controllers import LinearController, load_fuzzy_controller
    from behaviour.episodes import random_scenes
    from behaviour.flc_params import utc_now_iso, write_tuned_parameters
    from behaviour.kinematic_sim import DEFAULT_PARAMS_FILE, KinematicSim, load_kinematic_params
    from behaviour.tuning import TUNING_FILE, Fitness, load_tuning_setup, tune

    for name in ("scenes", "generations", "workers"):
        if getattr(args, name) < 1:
            raise DribbleError(f"--{name} must be at least 1, got {getattr(args, name)}")
    if args.heldout < 0:
        raise DribbleError(f"--heldout must be >= 0, got {args.heldout}")
    behaviour = load_from_args(args).settings.behaviour
    setup = load_tuning_setup(args.tuning or TUNING_FILE)
    de = replace(setup.de, popsize=args.popsize) if args.popsize else setup.de
    kin_file = args.kinematic or DEFAULT_PARAMS_FILE
    kin = load_kinematic_params(kin_file)
    target = (behaviour.target_x_mm, behaviour.target_y_mm)
    train = random_scenes(args.scenes, args.seed, setup.training_scenes, target)
    fitness = Fitness(behaviour, str(kin_file), train, args.seed, setup.aligned)
    checkpoint = args.checkpoint or args.out.with_suffix(".ckpt.npz")
    checkpoint.parent.mkdir(parents=True, exist_ok=True)
    header = {"scenes": args.scenes, "popsize": de.popsize, "kinematic": str(kin_file)}
    version = code_version()   # of the sources the run starts from
    sys.stdout.flush()
    res = tune(fitness, args.generations, args.seed, de, workers=args.workers, checkpoint=checkpoint,
               resume=args.resume, header=header, progress=sys.stderr)
    if res.interrupted:
        print(f"tune-flc: interrupted after {res.generations} finished generations; they are in {checkpoint} "
              f"(continue with --resume)", file=sys.stderr)
        return 130
    values = res.layout.to_values(res.best_x)
    command = "dribble tune-flc " + " ".join(
        f"--{k} {v}" for k, v in (("scenes", args.scenes), ("generations", args.generations), ("seed", args.seed),
                                  ("out", args.out)))
    write_tuned_parameters(args.out, values, {
        "seed": args.seed, "scenes": args.scenes, "scene_seed": args.seed, "generations": res.generations,
        "popsize": de.popsize, "evaluations": res.evaluations, "kinematic_model": str(Path(kin_file).name),
        "initial_fitness": float(res.initial_fitness), "best_fitness": float(res.best_fitness),
        "fitness_history": [float(v) for v in res.history], "date": utc_now_iso(),
        "code_version": version, "command": command})

    # held-out comparison
    untuned = load_fuzzy_controller(behaviour.limits)
    controllers = {"linear": LinearController(behaviour.linear, behaviour.limits), "untuned FLC": untuned,
                   "tuned FLC": untuned.with_parameters(values)}
    scenes = load_scenes() + [(f"held-out {i + 1}", s) for i, s in
                              enumerate(random_scenes(args.heldout, args.seed + 1_000_003, setup.training_scenes,
                                                      target))]
    sims = [SimulatorEntry("kinematic model", lambda: KinematicSim(kin))]
    report = args.report or args.out.with_suffix(".md")
    png = report.with_name(report.stem + "_paths.png")
    parts = [f"# Alignment FLC tuning (Eq. 2, Differential Evolution)\n",
             f"Command: `{command}`  ",
             f"Parameters written to `{args.out}`; code: {version}.\n",
             f"Training: {args.scenes} random scenes (seed {args.seed}), {res.generations} generations, "
             f"popsize {de.popsize} × {len(res.layout.names)} parameters, {res.evaluations} evaluations, "
             f"workers {args.workers}, polish off.  ",
             f"Training fitness F (s/m): initial (untuned) {res.initial_fitness:.3f} → tuned {res.best_fitness:.3f}.\n",
             "Fitness history (best F per generation): " + ", ".join(f"{v:.3f}" for v in res.history) + "\n",
             "| rule base | parameter | untuned | tuned |", "|---|---|---|---|"]
    for (rb, k), x0, x in zip(res.layout.names, res.layout.initial, res.best_x):
        parts.append(f"| {rb} | {k} | {x0:g} | {x:.4g} |")
    parts.append(f"\n## Held-out comparison ({len(scenes)} scenes: Fig. 3 (RECON coordinates) + "
                 f"{args.heldout} random, seed {args.seed + 1_000_003})\n")
    all_summary = {}
    for sim in sims:
        cmp = compare(controllers, behaviour, sim, scenes, args.seed + 7, setup.aligned)
        plot_paths(cmp, target, png)
        parts.append(markdown(cmp, setup.aligned, png.name))
        all_summary[sim.name] = summary(cmp)
    parts.append("\n### Simulator: pybullet\n\nNot run: it needs the full dribbling engine and the pybullet "
                 "stack, which land later; `behaviour.comparison.compare` takes it as another `SimulatorEntry`.\n")
    report.parent.mkdir(parents=True, exist_ok=True)
    report.write_text("\n".join(parts), encoding="utf-8")
    out = {"out": str(args.out), "report": str(report), "png": str(png), "generations": res.generations,
           "evaluations": res.evaluations, "initial_fitness": res.initial_fitness, "best_fitness": res.best_fitness,
           "heldout": all_summary}
    if args.json:
        print_json(_finite(out))
    else:
        print(f"tuned parameters: {args.out}\nreport: {report}\nF: {res.initial_fitness:.3f} -> {res.best_fitness:.3f}")
    return 0


def _finite(obj):
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    return obj
