"""The results targets of `dribble results` (registry: dribble/offline/results/registry.py).

Expected run times (`minutes`) are for this project's machine (2 cores, `--workers 2`, nothing else running);
measured times are recorded in runs/results/state.json after each target.
"""

from __future__ import annotations

import json
from pathlib import Path

from dribble.offline.results import headline
from dribble.offline.results.calibration_report import CONDITIONS, Study, StudyFiles, condition_options, report
from dribble.offline.results.registry import Context, target

TRAIN_SEED = 2014
VALIDATION_SEED_BLOCK = 1     # held out: block 0 was used while aim_depth_mm was chosen, block 7 by tune-compensation
KINEMATIC_TRAIN = ("--all", "--episodes", "300", "--runs", "10", "--sim", "kinematic", "--seed", str(TRAIN_SEED),
                   "--eval-episodes", "10")
#: the variant with half the runs (it is the side study; budget of one campaign on the 2-core machine)
KINEMATIC_TRAIN_BALL_OUT = tuple("5" if a == "10" and KINEMATIC_TRAIN[i - 1] == "--runs" else a
                                 for i, a in enumerate(KINEMATIC_TRAIN)) + ("--episode-end", "ball-out")
#: the shipped policy's combination only: the four combinations are compared in the kinematic model (a 2-core
#: campaign cannot afford 16 pybullet runs of 4-5 min each beside everything else)
PYBULLET_TRAIN = ("--model", "M1", "--reward", "R1", "--episodes", "50", "--runs", "4", "--sim", "pybullet",
                  "--seed", str(TRAIN_SEED), "--eval-episodes", "5")
VALIDATION = ("--scenes", "1,2,3", "--runs", "25", "--seed", str(VALIDATION_SEED_BLOCK))
COMBOS = ("M1-R1", "M1-R2", "M2-R1", "M2-R2")


def _publish_training(ctx: Context, out: Path, stem: str) -> dict:
    """results/<stem>.md (+ .json, _curves.png, _policy_<combo>.png) from a `dribble train` folder."""
    md = (out / "results.md").read_text(encoding="utf-8").replace("](learning_curves.png)", f"]({stem}_curves.png)")
    for c in COMBOS:
        md = md.replace(f"](policy_{c}.png)", f"]({stem}_policy_{c}.png)")
        if (out / f"policy_{c}.png").is_file():
            ctx.publish(out / f"policy_{c}.png", f"{stem}_policy_{c}.png")
    ctx.publish(out / "learning_curves.png", f"{stem}_curves.png")
    ctx.write(f"{stem}.md", md)
    ctx.publish(out / "summary.json", f"{stem}.json")
    return json.loads((out / "summary.json").read_text())


def _train(ctx: Context, args: tuple[str, ...], stem: str) -> dict:
    out = ctx.work / "train"
    ctx.dribble("train", *args, "--out", out, *ctx.sweep_options())
    return _publish_training(ctx, out, stem)


@target("ball_pushing_kinematic", minutes=15, pybullet=False,
        outputs=("ball_pushing_kinematic.md", "ball_pushing_kinematic.json", "ball_pushing_kinematic_curves.png",
                 "ball_pushing_kinematic_policy_M1-R1.png", "ball_pushing_kinematic_policy_M1-R2.png"),
        doc="SARSA(λ) ball pushing with the paper's episode, all four model/reward combinations, 10 runs x 300 "
            "episodes in the kinematic model, greedy held-out evaluation, constant-speed baselines (Fig. 4, Fig. 5)")
def ball_pushing_kinematic(ctx: Context) -> None:
    summary = _train(ctx, KINEMATIC_TRAIN, "ball_pushing_kinematic")
    e = summary["combos"]["M1-R1"]["eval"]
    ctx.headline("kinematic_training_M1-R1_eval_fitness", headline.entry(
        "kinematic M1-R1: greedy policy's F on held-out seeds, per-run mean", e["per_run_fitness"],
        {"kind": "train", "m": 2, "args": {"model": "M1", "reward": "R1", "episodes": 300, "sim": "kinematic",
                                           "seed": TRAIN_SEED, "eval_episodes": 10, "metric": "fitness"}},
        "F", range(len(e["per_run_fitness"]))))


@target("ball_pushing_kinematic_ball_out", minutes=15, pybullet=False,
        outputs=("ball_pushing_kinematic_ball_out.md", "ball_pushing_kinematic_ball_out.json",
                 "ball_pushing_kinematic_ball_out_curves.png", "ball_pushing_kinematic_ball_out_policy_M1-R1.png",
                 "ball_pushing_kinematic_ball_out_policy_M1-R2.png"),
        doc="the same training with a ball-out ending (the ball leaving the field ends the episode as a failure, "
            "with the worst-case failure reward) instead of the paper's episode; 5 runs")
def ball_pushing_kinematic_ball_out(ctx: Context) -> None:
    _train(ctx, KINEMATIC_TRAIN_BALL_OUT, "ball_pushing_kinematic_ball_out")


@target("ball_pushing_pybullet", minutes=25, pybullet=True,
        outputs=("ball_pushing_pybullet.md", "ball_pushing_pybullet.json", "ball_pushing_pybullet_curves.png",
                 "ball_pushing_pybullet_policy_M1-R1.png"),
        doc="SARSA(λ) ball pushing in pybullet, M1-R1 (the shipped policy's combination), 4 runs x 50 episodes, "
            "greedy held-out evaluation, constant-speed baselines on the same seeds")
def ball_pushing_pybullet(ctx: Context) -> None:
    _train(ctx, PYBULLET_TRAIN, "ball_pushing_pybullet")


DEFAULT_POLICY = Path("behaviour/rl/policies/m1_r1.npz")


@target("default_policy", minutes=0.1, pybullet=True, outputs=("default_policy.md",),
        depends=("ball_pushing_pybullet",),
        doc="the shipped pushing policy behaviour/rl/policies/m1_r1.npz: the pybullet M1-R1 run with the highest "
            "success, then the lowest mean F over its last 10 % training episodes (training curve, not the "
            "held-out evaluation; dribble/offline/training/export.py)")
def default_policy(ctx: Context) -> None:
    from dribble.core.paths import PROJECT_ROOT
    from dribble.offline.training.export import export_policy
    train = ctx.work_root / "ball_pushing_pybullet" / "train"
    command = "dribble " + " ".join(("train", *PYBULLET_TRAIN, "--out", str(train)))
    meta = export_policy(PROJECT_ROOT / train, "M1-R1", PROJECT_ROOT / DEFAULT_POLICY, command,
                         "pybullet (full stack: walking engine, loop, dribbling cognition, tuned FLC holding vy "
                         "and vtheta)")
    ctx.write("default_policy.md", "\n".join([
        "# The shipped pushing policy", "",
        f"`{DEFAULT_POLICY}` — model {meta['model']}, reward {meta['reward']}, trained in {meta['simulator']} by "
        f"`{command}`.", "",
        f"Chosen run: {meta['selected_run']} — {meta['selection']}: "
        + ", ".join(f"{r['run']} success {100 * r['final_success']:.0f} %, F {r['final_fitness']:.1f}"
                    for r in meta["runs"]) + ".", "",
        "The validation targets (validation_sim, validation_robot_like) play this file.", ""]))


def _validate(ctx: Context, profile: str, pushing: str, folder: str) -> dict:
    out = ctx.work / "validate"
    ctx.dribble("validate", *VALIDATION, "--profile", profile, "--pushing", pushing, "--out", out,
                *ctx.sweep_options())
    for name in ("validation.md", "validation.csv", "summary.json"):
        ctx.publish(out / name, f"{folder}/{name}")
    for png in sorted(out.glob("scene*.png")):
        ctx.publish(png, f"{folder}/{png.name}")
    return json.loads((out / "summary.json").read_text())


def _validation_headline(ctx: Context, summary: dict, profile: str, name: str) -> None:
    sub = summary["subject"]
    e = summary["scenes"]["scene1"]["controllers"][sub]
    ctx.headline(name, headline.entry(
        f"scene 1, {profile} profile, {sub}: dribbling time t_f (s), per run", e["t_f_per_run_s"],
        {"kind": "validate", "m": 3, "args": {"scene": "1", "profile": profile, "pushing": summary["pushing"][sub],
                                              "seed_block": summary["seed_block"], "jitter": summary["jitter"]}},
        "s", e["seeds"]))


@target("validation_sim", minutes=25, pybullet=True, depends=("default_policy",),
        outputs=("validation_sim/", "validation_sim/validation.md", "validation_sim/summary.json"),
        doc="Table 5 in the simulator: scenes 1-3 x 25 jittered runs (seed block 1), the shipped policy against "
            "constant 100 mm/s, linear and FLC pushing; reference walks for t_walk")
def validation_sim(ctx: Context) -> None:
    s = _validate(ctx, "sim", "policy,constant:100,linear,flc", "validation_sim")
    _validation_headline(ctx, s, "sim", "validation_scene1_sim_policy_t_f")


@target("validation_robot_like", minutes=25, pybullet=True, depends=("default_policy",),
        outputs=("validation_robot_like/", "validation_robot_like/validation.md",
                 "validation_robot_like/summary.json"),
        doc="the same with the robot-like profile (the simulator standing in for the physical NAO); the policy "
            "against constant 100 mm/s and FLC pushing")
def validation_robot_like(ctx: Context) -> None:
    _validate(ctx, "robot-like", "policy,constant:100,flc", "validation_robot_like")


@target("validation", minutes=0.1, pybullet=False, outputs=("validation.md",),
        depends=("validation_sim", "validation_robot_like"),
        doc="results/validation.md: both profiles side by side, simulation against robot-like (Welch)")
def validation(ctx: Context) -> None:
    from dribble.offline.results.paper import validation_overview
    ctx.write("validation.md", validation_overview(ctx.results))


@target("flc_tuning", minutes=4, pybullet=True,
        outputs=("flc_tuning.md", "flc_tuning.json", "flc_tuning_paths_kinematic.png", "flc_tuning_paths_pybullet.png"),
        doc="linear vs untuned vs tuned FLC on held-out scenes in the kinematic model and pybullet (the tuning "
            "itself, `dribble tune-flc --scenes 40 --generations 60 --seed 2014`, changes a shipped default and is "
            "not re-run here)")
def flc_tuning(ctx: Context) -> None:
    report = ctx.work / "flc_tuning.md"
    proc = ctx.dribble("tune-flc", "--compare-only", "--out", "behaviour/flc/tuned.yaml", "--heldout", "12",
                       "--report", report, "--json")
    data = json.loads(proc.stdout)
    (ctx.work / "flc_tuning.json").write_text(json.dumps(data, indent=1))
    ctx.publish(report)
    ctx.publish(ctx.work / "flc_tuning.json")
    for tag in ("kinematic", "pybullet"):
        ctx.publish(ctx.work / f"flc_tuning_paths_{tag}.png")
    k = data["per_scene"]["kinematic model"]
    ctx.headline("flc_kinematic_tuned_time_to_alignment", headline.entry(
        "kinematic model, tuned FLC: time to alignment (s) per held-out scene", k["time_s"]["tuned FLC"],
        {"kind": "flc", "m": 5, "args": {"scenes": [s for _, s in k["scenes"]], "noise_seed": data["noise_seed"],
                                          "flc_parameters": "tuned.yaml"}},
        "s", [n for n, _ in k["scenes"]]))


def _walk_trials(ctx: Context, name: str, *extra: str) -> None:
    md = ctx.work / f"{name}.md"
    ctx.dribble("sim", "walk-trials", "--trials", "20", *extra, "--out", md)
    ctx.publish(md)


@target("sim_walk_trials", minutes=5, pybullet=True, outputs=("sim_walk_trials.md",),
        doc="walking acceptance trials in pybullet (20 seeded trials x 4 tasks)")
def sim_walk_trials(ctx: Context) -> None:
    _walk_trials(ctx, "sim_walk_trials")


@target("sim_walk_trials_fine_physics", minutes=6, pybullet=True, outputs=("sim_walk_trials_fine_physics.md",),
        doc="the walking trials with the finer physics scenario (sim-fine-physics)")
def sim_walk_trials_fine_physics(ctx: Context) -> None:
    _walk_trials(ctx, "sim_walk_trials_fine_physics", "--scenario", "sim-fine-physics")


def _kick_test(ctx: Context, stem: str, *extra: str) -> None:
    md, png = ctx.work / f"{stem}.md", ctx.work / f"{stem}.png"
    proc = ctx.dribble("sim", "kick-test", *extra, "--md", md, "--png", png, "--json")
    (ctx.work / f"{stem}.json").write_text(proc.stdout, encoding="utf-8")
    for f in (md, png, ctx.work / f"{stem}.json"):
        ctx.publish(f)


@target("kick_test", minutes=8, pybullet=True,
        outputs=tuple(f"kick_test_{b}.{x}" for b in ("orange_65mm", "spl_100mm") for x in ("md", "json", "png")),
        doc="the ball's launch and roll-out when the walking robot runs into a resting ball, both ball profiles "
            "(results/ball_contact.md discusses them)")
def kick_test(ctx: Context) -> None:
    _kick_test(ctx, "kick_test_orange_65mm")
    _kick_test(ctx, "kick_test_spl_100mm", "--scenario", "spl-ball")


@target("paper_comparison", minutes=0.1, pybullet=False, outputs=("paper_comparison.md",),
        depends=("ball_pushing_kinematic", "ball_pushing_kinematic_ball_out", "ball_pushing_pybullet",
                 "validation_sim", "validation_robot_like", "flc_tuning"),
        doc="each claim of the paper against ours (kinematic model, pybullet) with CIs and a verdict")
def paper_comparison(ctx: Context) -> None:
    from dribble.offline.results.paper import paper_comparison_markdown
    ctx.write("paper_comparison.md", paper_comparison_markdown(ctx.results))


#: the calibration study (results/calibration.md): the known perturbations, the log seeds of the fit, the scene-1
#: validation runs per condition in the held-out reporting block; tune-compensation runs its own defaults (grid,
#: scenes, runs and seed block: dribble/cli/tune_compensation_cmd.py, calibration/fit/tune.py)
CALIBRATION_STUDY = Study(robot="acceptance_gap", fitted="fitted_acceptance_gap", pair_seeds=(11, 12),
                          spread_seeds=(11, 12, 13, 14, 15), runs=20, seed_block=VALIDATION_SEED_BLOCK)


def make_calibration_study(ctx: Context, study) -> None:
    """The steps of the `calibration` target for `study` (a smaller study in the tests): logs, fits,
    tune-compensation, the three scene-1 validations, then results/calibration.md and .json."""
    files = StudyFiles(ctx.work)
    seeds = sorted(set(study.pair_seeds) | set(study.spread_seeds))
    for s in seeds:
        for who, profile in ((study.robot, study.robot_file), ("nominal", "sim")):
            ctx.dribble("calibrate", "record", "--profile", profile, "--seed", s, "--out", files.log(who, s),
                        "--keep-existing", "--json")

    def fit(logs: list, baselines: list, out: Path, json_out: Path) -> None:
        args = [a for p in logs for a in ("--log", p)] + [a for p in baselines for a in ("--baseline", p)]
        proc = ctx.dribble("calibrate", *args, "-o", out, "--json")
        json_out.write_text(proc.stdout, encoding="utf-8")

    robot_logs = [files.log(study.robot, s) for s in study.pair_seeds]
    fit(robot_logs, [files.log("nominal", s) for s in study.pair_seeds], files.calibration(study.fitted),
        files.fit_pair)
    fit(robot_logs, [], ctx.work / "fitted_vs_nominal_walk.yaml", files.fit_nominal_walk)
    for s in study.spread_seeds:
        fit([files.log(study.robot, s)], [files.log("nominal", s)], ctx.work / f"fitted_single-{s}.yaml",
            files.fit_single(s))
    proc = ctx.dribble("tune-compensation", "--calibration", files.calibration(study.fitted), "-o",
                       files.calibration(study.tuned), "--out", files.tune_runs, *study.tune_options, "--json",
                       *ctx.sweep_options())
    files.tune.write_text(proc.stdout, encoding="utf-8")
    for c in CONDITIONS:
        proc = ctx.dribble("validate", "--scenes", "1", "--runs", study.runs, "--seed", study.seed_block,
                           *condition_options(study, files, c), "--out", files.validation_runs(c), "--json",
                           *ctx.sweep_options())
        files.validation(c).write_text(proc.stdout, encoding="utf-8")
    md, summary = report(study, files)
    ctx.write("calibration.md", md)
    ctx.write("calibration.json", json.dumps(summary, indent=1, allow_nan=False))


@target("calibration", minutes=13, pybullet=True, outputs=("calibration.md", "calibration.json"),
        doc=f"reality-gap calibration: the known perturbations of {CALIBRATION_STUDY.robot_file} recovered from "
            "simulator logs of fit.yaml's excitation (a log pair with nominal baseline logs, against the measured "
            "nominal walk, single pairs), the FLC gain adjustment tuned by tune-compensation (its default grid and "
            f"seed block), then scene 1 nominal vs perturbed vs compensated, {CALIBRATION_STUDY.runs} runs each in "
            f"seed block {CALIBRATION_STUDY.seed_block}, with CIs, Welch tests and the measured verdict; the fitted "
            "files stay in the work folder (compared with the shipped calibration/robots/fitted_*.yaml)")
def calibration(ctx: Context) -> None:
    make_calibration_study(ctx, CALIBRATION_STUDY)


@target("fitted_calibration", minutes=0.1, pybullet=True, outputs=("fitted_calibration.md",),
        depends=("calibration",),
        doc=f"the shipped robot calibrations calibration/robots/{CALIBRATION_STUDY.fitted}.yaml and "
            f"{CALIBRATION_STUDY.tuned}.yaml (`--robot NAME`): the files the calibration target fitted and tuned "
            "(provenance inside), copied from its work folder")
def fitted_calibration(ctx: Context) -> None:
    import shutil

    from dribble.core.errors import DribbleError
    from dribble.core.paths import CALIBRATION_DIR
    study = CALIBRATION_STUDY
    files = StudyFiles(ctx.work_root / "calibration")
    lines = ["# The shipped fitted calibrations of the calibration study", ""]
    for name in (study.fitted, study.tuned):
        src, dest = files.calibration(name), CALIBRATION_DIR / "robots" / f"{name}.yaml"
        if not src.is_file():
            raise DribbleError(f"results target fitted_calibration: {src} is missing (made by the calibration "
                               "target: dribble results --only calibration)")
        shutil.copyfile(src, dest)
        lines.append(f"- `calibration/robots/{name}.yaml` (`--robot {name}`): copied from `{src}`.")
    lines += ["", "How they were fitted and tuned, and what they do: results/calibration.md.", ""]
    ctx.write("fitted_calibration.md", "\n".join(lines))


FAST_TRAIN = ("--reward", "R1", "--episodes", "300", "--runs", "5", "--sim", "kinematic", "--seed", str(TRAIN_SEED))
FAST_VALIDATION = ("--scenes", "1,2,3", "--runs", "20", "--seed", str(VALIDATION_SEED_BLOCK), "--profile", "sim")


@target("fast_pushing", minutes=25, pybullet=True, outputs=("fast_pushing.md", "fast_pushing.json"),
        doc="issue 20: M1-fast (20 mm/s .. the walk's forward maximum, walk range) against M1 (20-100 mm/s) trained "
            "on the same seeds in the kinematic model (5 runs x 300 episodes), then the shipped fast policy, the "
            "paper-range policy, constant 100 and constant at the walk maximum validated in pybullet (scenes 1-3, "
            "20 runs, seed block 1); verdict and the speed_range default (the shipped m1fast_r1.npz is exported by "
            "`dribble train --export-policy`, not overwritten here)")
def fast_pushing(ctx: Context) -> None:
    import os
    import time

    import numpy as np

    from dribble.core.paths import PROJECT_ROOT
    from dribble.offline.results import fast_pushing as fp
    from dribble.offline.validation import load_runs
    from dribble.robot.configuration import load_settings
    vmax = load_settings().settings.motion.walking.max_speed_forward_mm_s
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    fast, paper = ctx.work / "train_fast", ctx.work / "train_paper"
    exported = ctx.work / "m1fast_r1.npz"
    ctx.dribble("train", "--model", "M1-fast", "--scenario", "fast-walk", *FAST_TRAIN, "--no-baselines",
                "--export-policy", exported, "--out", fast, *ctx.sweep_options())
    ctx.dribble("train", "--model", "M1", *FAST_TRAIN, "--out", paper, *ctx.sweep_options())
    out = ctx.work / "validate"
    ctx.dribble("validate", *FAST_VALIDATION, "--pushing", ",".join(fp.controllers(vmax)), "--out", out,
                *ctx.sweep_options())
    t2 = time.perf_counter()
    shipped = PROJECT_ROOT / "behaviour" / "rl" / "policies" / "m1fast_r1.npz"
    with np.load(shipped, allow_pickle=False) as f:
        shipped_q, shipped_meta = np.asarray(f["Q"]), json.loads(str(f["metadata"]))
    with np.load(exported, allow_pickle=False) as f:
        reproduced = bool(np.array_equal(np.asarray(f["Q"]), shipped_q))
    from behaviour.push_control import load_policy_controller
    greedy = load_policy_controller(str(shipped), walk_forward_max_mm_s=vmax).policy
    shipped_greedy = [(float(r), float(v)) for r, v in zip(greedy.rho_centres, greedy.vx_greedy)]
    validation = json.loads((out / "summary.json").read_text())
    seeds = [validation["seed_block"] * 1000 + i for i in range(int(FAST_VALIDATION[3]))]
    runs = {scene: {lab: load_runs(out, lab, scene, seeds) for lab in entry["controllers"]}
            for scene, entry in validation["scenes"].items()}
    load = fp.machine(os.cpu_count() or 1, load0, os.getloadavg(), ctx.workers)
    md = fp.markdown(vmax=vmax, train_fast=json.loads((fast / "summary.json").read_text()),
                     train_paper=json.loads((paper / "summary.json").read_text()), validation=validation, runs=runs,
                     commands={"train": ctx.commands[:2], "validate": ctx.commands[2]}, shipped_policy=shipped_meta,
                     shipped_greedy=shipped_greedy, reproduced=reproduced,
                     minutes={"train": fp.run_minutes([fast, paper], "timing.json"),
                              "validate": fp.run_minutes([out], "timing/*.json"), "call": (t2 - t0) / 60},
                     load=load)
    ctx.write("fast_pushing.md", md)
    ctx.write("fast_pushing.json", json.dumps(fp.as_json(vmax, validation, runs), indent=1, allow_nan=False))
