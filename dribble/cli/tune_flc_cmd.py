"""`dribble tune-flc`: Eq. (2) — tune the TSK-FLC fuzzy-set parameters with Differential Evolution on the
kinematic model, write them as YAML with provenance, and compare linear vs untuned vs tuned FLC on held-out
scenes in the kinematic model and in pybullet (Markdown + one PNG per simulator). `--compare-only` redoes the
comparison of an existing tuned file (its tuning section is read from the file's provenance); `--no-pybullet`
skips the pybullet stack."""

from __future__ import annotations

import argparse
import hashlib
import math
import sys
from dataclasses import replace
from pathlib import Path

from dribble.cli.common import (
    add_config_arguments,
    add_executor_arguments,
    add_json_argument,
    executor_from_args,
    load_from_args,
    print_json,
)
from dribble.core.errors import ConfigError, DribbleError
from dribble.core.provenance import REPO_ROOT, git_revision


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("tune-flc", help="tune the alignment FLC with Differential Evolution (Eq. 2)",
                       description=__doc__)
    p.add_argument("--scenes", type=int, metavar="N", help="training scenes S (required unless --compare-only)")
    p.add_argument("--generations", type=int, metavar="G",
                   help="DE generations in total (required unless --compare-only)")
    p.add_argument("--seed", type=int, metavar="S",
                   help="seed of DE, scenes and noise (required unless --compare-only, where it defaults to the "
                        "tuned file's seed)")
    p.add_argument("--out", type=Path, required=True, metavar="FILE",
                   help="tuned parameter YAML to write (with --compare-only: to read)")
    p.add_argument("--compare-only", action="store_true",
                   help="do not tune: redo the held-out comparison of the existing tuned file --out")
    p.add_argument("--no-pybullet", action="store_true", help="compare in the kinematic model only")
    p.add_argument("--report", type=Path, metavar="FILE.md",
                   help="comparison report (default: FILE with .md); the PNGs are written beside it")
    p.add_argument("--heldout", type=int, default=6, metavar="N",
                   help="random held-out scenes besides the three Fig. 3 scenes (default 6)")
    p.add_argument("--pybullet-heldout", type=int, metavar="N",
                   help="random held-out scenes in pybullet (default: all of --heldout; the first N of them)")
    p.add_argument("--popsize", type=int, help="override the DE popsize of behaviour/tuning.yaml")
    p.add_argument("--checkpoint", type=Path, metavar="FILE.npz",
                   help="per-generation checkpoint (default: FILE with .ckpt.npz)")
    p.add_argument("--resume", action="store_true", help="continue from the checkpoint")
    p.add_argument("--tuning", type=Path, metavar="FILE", help="tuning setup (default behaviour/tuning.yaml)")
    p.add_argument("--kinematic", type=Path, metavar="FILE", help="kinematic model (default behaviour/kinematic.yaml)")
    add_config_arguments(p)
    add_executor_arguments(p, 2, "DE worker processes (local executor) or CPUs of the local Ray; the tuning is "
                                 "the same for every count")
    add_json_argument(p)
    p.set_defaults(handler=run)


def code_version() -> str:
    """Package version, git revision if any, and a digest of the behaviour sources and rule bases."""
    from importlib import metadata
    try:
        version = metadata.version("nao-dribble")
    except metadata.PackageNotFoundError:
        version = "unknown"
    rev = git_revision()
    h = hashlib.sha256()
    base = REPO_ROOT / "behaviour"
    for f in sorted(list(base.glob("*.py")) + list(base.glob("*.yaml")) + list((base / "flc").glob("*_gain*.yaml"))):
        h.update(f.name.encode())
        h.update(f.read_bytes())
    return f"nao-dribble {version}, git {rev}, behaviour sha256 {h.hexdigest()[:16]}"


def _check_args(args: argparse.Namespace) -> None:
    if args.compare_only:
        for flag, given in (("--resume", args.resume), ("--checkpoint", args.checkpoint is not None),
                            ("--popsize", args.popsize is not None)):
            if given:
                raise DribbleError(f"{flag} cannot be used with --compare-only (nothing is tuned)")
    else:
        missing = [f"--{n}" for n in ("scenes", "generations", "seed") if getattr(args, n) is None]
        if missing:
            raise DribbleError(f"{', '.join(missing)} {'is' if len(missing) == 1 else 'are'} required "
                               f"(unless --compare-only)")
    for name in ("scenes", "generations"):
        v = getattr(args, name)
        if v is not None and v < 1:
            raise DribbleError(f"--{name} must be at least 1, got {v}")
    if args.heldout < 0:
        raise DribbleError(f"--heldout must be >= 0, got {args.heldout}")
    if args.pybullet_heldout is not None and not 0 <= args.pybullet_heldout <= args.heldout:
        raise DribbleError(f"--pybullet-heldout must be between 0 and --heldout ({args.heldout}), "
                           f"got {args.pybullet_heldout}")


def _command(args: argparse.Namespace, pairs) -> str:
    flags = " ".join(f"--{k} {v}" for k, v in pairs if v is not None)
    extra = [f for f, on in (("--compare-only", args.compare_only), ("--no-pybullet", args.no_pybullet)) if on]
    return "dribble tune-flc " + " ".join(extra + [flags])


def tuning_section(prov, layout, values: dict[str, dict[str, float]], out: Path) -> list[str]:
    """The tuning part of the report, from a tuned file's provenance (the run just done or an earlier one)."""
    parts = ["# Alignment FLC tuning (Eq. 2, Differential Evolution)\n",
             f"Tuning command: `{prov.command}`  ",
             f"Parameters in `{out}` (tuned {prov.date}); code: {prov.code_version}.\n",
             f"Training: {prov.scenes} random scenes (seed {prov.scene_seed}), {prov.generations} generations, "
             f"popsize {prov.popsize} × {len(layout.names)} parameters, {prov.evaluations} evaluations, "
             f"polish off.  ",
             f"Training fitness F (s/m): initial (untuned) {prov.initial_fitness:.3f} → tuned "
             f"{prov.best_fitness:.3f}.\n",
             "Fitness history (best F per generation): " + ", ".join(f"{v:.3f}" for v in prov.fitness_history)
             + "\n",
             "| rule base | parameter | untuned | tuned |", "|---|---|---|---|"]
    for (rb, k), x0 in zip(layout.names, layout.initial):
        parts.append(f"| {rb} | {k} | {x0:g} | {values[rb][k]:.4g} |")
    return parts


def verdict(simulator: str, m: dict[str, dict[str, float]], sig: dict | None = None) -> str:
    """Tuned FLC against the linear controller on one simulator's held-out scenes (as measured), and whether the
    difference to the best baseline is significant."""
    t, lin = m["tuned FLC"], m["linear"]
    faster = t["mean_time_s"] < lin["mean_time_s"]
    better_f = t["fitness_s_per_m"] < lin["fitness_s_per_m"]
    word = "beats" if faster and better_f else ("does not beat" if not faster and not better_f else "is mixed against")
    return (f"**{simulator}: the tuned FLC {word} the linear controller** — mean time to alignment "
            f"{t['mean_time_s']:.1f} s vs {lin['mean_time_s']:.1f} s, F of Eq. (2) {t['fitness_s_per_m']:.2f} vs "
            f"{lin['fitness_s_per_m']:.2f} s/m, reached {t['reached']}/{t['scenes']} vs "
            f"{lin['reached']}/{lin['scenes']}"
            + ("" if not sig else
               f"; against the best baseline ({sig['best']}) the difference in F is "
               f"{'significant' if sig['fitness']['significant'] else 'not significant'} (Welch p "
               f"{'–' if sig['fitness']['p'] is None else format(sig['fitness']['p'], '.3f')})") + ".\n")


PYBULLET_NOTE = (
    "Pybullet stack (`dribble/offline/flc_tuning/pybullet_alignment.py`): pybullet backend + walking engine + "
    "lockstep loop; one controller "
    "step = one kinematic-model period (0.2 s = 20 motion frames) with the controller's walk request, head aimed "
    "at the ball. The controller reads the ball from ground truth with the kinematic model's relative percept "
    "noise (each coordinate × (1 + σ N(0,1)), σ = perception_noise_fraction × noise_level), so only the robot and "
    "ball physics differ from the kinematic model. Contact: the ball's speed rose by more than 5 mm/s in a motion "
    "frame. A fall (torso tilt > 45°) ends the episode as not reached (`no (fell)`); falls: {falls}. Stack sources "
    "(motion, sim_backend, hal, runtime, calibration, defaults) sha256 {digest}.\n")


def stack_digest() -> str:
    """A digest of the sources the pybullet comparison also depends on (motion, simulator, runtime, HAL,
    calibration, default configuration), so a pybullet table names the stack it was measured on."""
    h = hashlib.sha256()
    files = [REPO_ROOT / "dribble" / "conf" / "defaults.yaml", REPO_ROOT / "dribble" / "flc_pybullet.py",
             REPO_ROOT / "dribble" / "sim_session.py"]
    for d in ("motion", "sim_backend", "hal", "dribble/runtime", "calibration"):
        files += sorted(f for f in (REPO_ROOT / d).rglob("*") if f.suffix in (".py", ".yaml") and f.is_file())
    for f in files:
        if f.exists():
            h.update(str(f.relative_to(REPO_ROOT)).encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def run(args: argparse.Namespace) -> int:
    from behaviour.controllers import LinearController, load_fuzzy_controller
    from behaviour.flc_params import TunedParameters, utc_now_iso, write_tuned_parameters
    from dribble.core.configloader import load_file
    from dribble.offline.flc_tuning.alignment_episodes import random_scenes
    from dribble.offline.flc_tuning.comparison import (
        SimulatorEntry,
        compare,
        markdown,
        paper_scenes,
        plot_paths,
        significance,
        summary,
    )
    from dribble.offline.flc_tuning.de_tuning import TUNING_FILE, Fitness, ParameterLayout, load_tuning_setup, tune
    from dribble.offline.kinematic_model import DEFAULT_PARAMS_FILE, KinematicSim, load_kinematic_params

    _check_args(args)
    settings = load_from_args(args).settings
    behaviour = settings.behaviour
    setup = load_tuning_setup(args.tuning or TUNING_FILE)
    kin_file = args.kinematic or DEFAULT_PARAMS_FILE
    kin = load_kinematic_params(kin_file)
    target = settings.field.opponent_goal_mm
    version = code_version()   # of the sources the run starts from
    stack = stack_digest()
    untuned = load_fuzzy_controller(behaviour.limits)
    layout = ParameterLayout.of(untuned)
    out: dict = {"out": str(args.out), "compare_only": bool(args.compare_only)}

    if args.compare_only:
        tuned = load_file(TunedParameters, args.out, role="tuned FLC parameters (--out with --compare-only)")
        prov = tuned.provenance
        for name in ("scenes", "generations"):
            given = getattr(args, name)
            if given is not None and given != getattr(prov, name):
                raise DribbleError(f"--{name} {given} does not match {args.out} (tuned with {name} "
                                   f"{getattr(prov, name)}); with --compare-only the tuning is read from the file")
        seed = prov.seed if args.seed is None else args.seed
        values = {k: dict(v) for k, v in tuned.parameters.items()}
        command = _command(args, (("out", args.out), ("seed", seed), ("heldout", args.heldout),
                                  ("pybullet-heldout", args.pybullet_heldout), ("report", args.report),
                                  ("tuning", args.tuning), ("kinematic", args.kinematic)))
    else:
        seed = args.seed
        de = replace(setup.de, popsize=args.popsize) if args.popsize else setup.de
        train = random_scenes(args.scenes, seed, setup.training_scenes, target)
        fitness = Fitness(behaviour, settings.field, str(kin_file), train, seed, setup.aligned)
        checkpoint = args.checkpoint or args.out.with_suffix(".ckpt.npz")
        checkpoint.parent.mkdir(parents=True, exist_ok=True)
        header = {"scenes": args.scenes, "popsize": de.popsize, "kinematic": str(kin_file)}
        sys.stdout.flush()
        with executor_from_args(args) as executor:
            res = tune(fitness, args.generations, seed, de, executor=executor, checkpoint=checkpoint,
                       resume=args.resume, header=header, progress=sys.stderr)
        if res.interrupted:
            print(f"tune-flc: interrupted after {res.generations} finished generations; they are in {checkpoint} "
                  f"(continue with --resume)", file=sys.stderr)
            return 130
        values = res.layout.to_values(res.best_x)
        command = _command(args, (("scenes", args.scenes), ("generations", args.generations), ("seed", seed),
                                  ("out", args.out), ("report", args.report), ("heldout", args.heldout),
                                  ("pybullet-heldout", args.pybullet_heldout), ("popsize", args.popsize),
                                  ("checkpoint", args.checkpoint),
                                  ("tuning", args.tuning), ("kinematic", args.kinematic)))
        write_tuned_parameters(args.out, values, {
            "seed": seed, "scenes": args.scenes, "scene_seed": seed, "generations": res.generations,
            "popsize": de.popsize, "evaluations": res.evaluations, "kinematic_model": str(Path(kin_file).name),
            "initial_fitness": float(res.initial_fitness), "best_fitness": float(res.best_fitness),
            "fitness_history": [float(v) for v in res.history], "date": utc_now_iso(),
            "code_version": version, "command": command})
        prov = load_file(TunedParameters, args.out, role="tuned FLC parameters").provenance
        out.update({"generations": res.generations, "evaluations": res.evaluations,
                    "initial_fitness": res.initial_fitness, "best_fitness": res.best_fitness})

    # held-out comparison
    try:
        tuned_flc = untuned.with_parameters(values)
    except (ValueError, ConfigError) as exc:
        raise ConfigError(f"{args.out}: {exc}") from None
    controllers = {"linear": LinearController(behaviour.linear, behaviour.limits), "untuned FLC": untuned,
                   "tuned FLC": tuned_flc}
    scene_seed = seed + 1_000_003
    random_heldout = [(f"held-out {i + 1}", s) for i, s in
                      enumerate(random_scenes(args.heldout, scene_seed, setup.training_scenes, target))]
    fig3 = paper_scenes()
    n_py = args.heldout if args.pybullet_heldout is None else args.pybullet_heldout
    runs = [("kinematic", SimulatorEntry("kinematic model", lambda: KinematicSim(kin)), fig3 + random_heldout)]
    if not args.no_pybullet:
        from dribble.offline.flc_tuning.pybullet_alignment import PybulletAlignmentSim
        runs.append(("pybullet", SimulatorEntry("pybullet", lambda: PybulletAlignmentSim.from_kinematic(settings, kin)),
                     fig3 + random_heldout[:n_py]))
    report = args.report or args.out.with_suffix(".md")
    parts = tuning_section(prov, layout, values, args.out)
    if args.compare_only:
        parts.append(f"\nComparison redone without tuning: `{command}`; code: {version}.")
    parts.append(f"\n## Held-out comparison (Fig. 3 scenes (RECON coordinates) + {args.heldout} random, "
                 f"seed {scene_seed}; episode noise seed {seed + 7})\n")
    parts.append(f"Held out: DE tuned on {prov.scenes} random scenes drawn with seed {prov.scene_seed} (noise seed "
                 f"{prov.seed}); the comparison uses other scenes (the Fig. 3 scenes and {args.heldout} random "
                 f"scenes drawn with seed {scene_seed}) and another noise seed ({seed + 7}). The baselines are the "
                 "linear controller of Eq. (1) and the untuned FLC (the rule bases' own values).\n")
    all_summary, all_sig, per_scene, pngs = {}, {}, {}, {}
    for tag, sim, scenes in runs:
        png = report.with_name(f"{report.stem}_paths_{tag}.png")
        print(f"tune-flc: comparing on {sim.name} ({len(scenes)} scenes x {len(controllers)} controllers)",
              file=sys.stderr, flush=True)
        cmp = compare(controllers, behaviour, sim, scenes, seed + 7, setup.aligned, settings.field)
        plot_paths(cmp, target, png)
        m = summary(cmp)
        parts.append(markdown(cmp, setup.aligned, settings.field, png.name))
        if tag == "pybullet":
            if n_py < args.heldout:
                parts.append(f"Pybullet held-out set reduced to the 3 Fig. 3 scenes + the first {n_py} of the "
                             f"{args.heldout} random ones (`--pybullet-heldout {n_py}`), for run time.\n")
            parts.append(PYBULLET_NOTE.format(falls=", ".join(f"{k} {v['falls']}" for k, v in m.items()),
                                              digest=stack))
        sig = significance(cmp)
        parts.append(verdict(sim.name, m, sig))
        all_summary[sim.name] = m
        all_sig[sim.name] = sig
        per_scene[sim.name] = {"scenes": [[n, [sc.robot_x, sc.robot_y, sc.robot_theta, sc.ball_x, sc.ball_y]]
                                          for n, sc in scenes],
                               "time_s": {c: [r.time_s for r in rs] for c, rs in cmp.results.items()},
                               "reached": {c: [r.reached for r in rs] for c, rs in cmp.results.items()}}
        pngs[tag] = str(png)
    if args.no_pybullet:
        parts.append("\n### Simulator: pybullet\n\nNot run in this report (`--no-pybullet`).\n")
    report.parent.mkdir(parents=True, exist_ok=True)
    report.write_text("\n".join(parts), encoding="utf-8")
    out.update({"report": str(report), "png": pngs, "heldout": all_summary, "significance": all_sig,
                "per_scene": per_scene, "noise_seed": seed + 7, "tuning": {"scenes": prov.scenes,
                                                                       "scene_seed": prov.scene_seed}})
    if args.json:
        print_json(_finite(out))
    else:
        print(f"tuned parameters: {args.out}\nreport: {report}\nF (training): {prov.initial_fitness:.3f} -> "
              f"{prov.best_fitness:.3f}")
        for name, m in all_summary.items():
            print(verdict(name, m, all_sig.get(name)).replace("**", "").strip())
    return 0


def _finite(obj):
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    return obj
