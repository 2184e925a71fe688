"""`dribble sim ...`: the pybullet simulator — walking acceptance trials and single runs (with --gui / --video)."""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import math
import shlex
import sys
from pathlib import Path

from dribble.cli.common import add_config_arguments, add_json_argument, load_from_args, print_json
from dribble.core.errors import DribbleError


def register(sub) -> None:
    p = sub.add_parser("sim", help="pybullet simulator: walking trials, runs with GUI or video",
                       description="The simulated NAO (sim_backend).")
    ssub = p.add_subparsers(dest="sim_command", metavar="SUBCOMMAND")
    ssub.required = True

    t = ssub.add_parser("walk-trials", help="walking acceptance trials (seeded), written as a markdown report",
                        description="Runs every task (the paper-speed ones, those at the walk's configured maxima "
                                    "and the push sweep; dribble/offline/sim/walk_trials.py) --trials times with seeds "
                                    "0..N-1 and writes the report.")
    t.add_argument("--trials", type=int, default=20, help="trials per task (default 20)")
    t.add_argument("--tasks", default="", help="comma-separated tasks (default: all)")
    t.add_argument("--out", default="results/sim_walk_trials.md", help="markdown report path ('' for none)")
    add_json_argument(t)
    add_config_arguments(t)
    t.set_defaults(handler=_walk_trials)

    k = ssub.add_parser("kick-test", help="walk straight into a resting ball: foot speed, ball speed, roll-out, "
                                          "rho > 500 mm, contact height (issue 15)",
                        description="The robot walks from rest straight into a ball resting in front of its left "
                                    "or right foot, --trials seeded trials per speed and foot; the figures are "
                                    "compared with (1 + e) v_foot and the authors' kinematic contact model "
                                    "(dribble/offline/sim/kick_test.py). The ball is the configured profile "
                                    "(ball.profile; "
                                    "e.g. --config with 'ball: {profile: spl_100mm}').")
    k.add_argument("--speeds", default="20,40,60,80,100,max",
                   help="requested forward speeds in mm/s, comma-separated; 'max' = motion.walking."
                        "max_speed_forward_mm_s (default 20,40,60,80,100,max)")
    k.add_argument("--trials", type=int, default=10, help="seeded trials per speed and foot (default 10)")
    k.add_argument("--feet", default="left,right", help="ball in front of the left and/or right foot")
    k.add_argument("--seed", type=int, default=0, help="trial k has seed SEED + k (default 0)")
    k.add_argument("--md", default=None, metavar="PATH",
                   help="markdown report (default results/kick_test_<ball profile>.md; '' for none)")
    k.add_argument("--png", default=None, metavar="PATH",
                   help="figure (default results/kick_test_<ball profile>.png; '' for none)")
    add_json_argument(k)
    add_config_arguments(k)
    k.set_defaults(handler=_kick_test)

    m = ssub.add_parser("match", help="one robot plays a match under the scripted GameController and a simulated "
                                      "referee (one MCAP log, a report)",
                        description="Our robot (cognition.provider match: the dribbling behaviour obeying the "
                                    "GameController) plays --minutes of simulated time in pybullet on the SPL 9 x 6 m "
                                    "field (--location spl_9x6 unless another is given) under the scripted "
                                    "GameController (GameModel in simulated time, real packets through an in-memory "
                                    "link to the real client) and the simulated referee (goals, ball outs and "
                                    "placements, leaving the field, fallen robots; dribble/offline/sim/referee.py). "
                                    "Writes DIR/match.mcap (the whole match), DIR/match.md, DIR/result.json and "
                                    "DIR/match.png; prints the report (Markdown, or one JSON object with --json); "
                                    "progress on stderr.")
    m.add_argument("--minutes", type=float, default=5.0, help="simulated match length (default 5)")
    m.add_argument("--opponents", choices=("none", "goalkeeper"), default="none",
                   help="goalkeeper: a static opponent robot in front of the opponent goal (default none)")
    m.add_argument("--script", type=Path, metavar="FILE",
                   help="GameController script (default dribble/offline/sim/match_script.yaml)")
    m.add_argument("--setup", type=Path, metavar="FILE",
                   help="start poses and referee rules (default dribble/offline/sim/match.yaml)")
    m.add_argument("--seed", type=int, default=0, help="noise seed (default 0)")
    m.add_argument("--out", type=Path, metavar="DIR", help="run folder (default runs/match/<time>)")
    m.add_argument("--no-record", action="store_true", help="do not write the MCAP log")
    add_json_argument(m)
    add_config_arguments(m)
    m.set_defaults(handler=_match)

    w = ssub.add_parser("walk", help="one walking run (optionally in the GUI or recorded as a GIF)")
    w.add_argument("--task", default="straight", help="a walk-trials task, e.g. straight, fast_forward, push_1")
    w.add_argument("--seed", type=int, default=0)
    w.add_argument("--time-scale", type=float, default=1.0, help="shorten (<1) the task's command")
    w.add_argument("--gui", action="store_true", help="open the pybullet GUI (needs a display)")
    w.add_argument("--video", metavar="OUT.gif", help="record the run with the software renderer")
    add_json_argument(w)
    add_config_arguments(w)
    w.set_defaults(handler=_walk)


def _tasks(spec: str, option: str = "--tasks") -> list[str]:
    from dribble.offline.sim.walk_trials import TASKS
    if not spec and option == "--tasks":
        return list(TASKS)
    names = [s.strip() for s in spec.split(",") if s.strip()]
    unknown = [n for n in names if n not in TASKS]
    if unknown or not names:
        raise DribbleError(f"{option}: unknown task(s) {', '.join(unknown) or '(none)'}; known: {', '.join(TASKS)}")
    return names


def _walk_trials(args: argparse.Namespace) -> int:
    from dribble.offline.sim.trials_report import as_json, markdown, summarise
    from dribble.offline.sim.walk_trials import run_task

    if args.trials < 1:
        raise DribbleError("--trials must be >= 1")
    settings = load_from_args(args).settings
    from dribble.core.provenance import git_revision
    revision = git_revision()  # of the code that runs (taken before the trials)
    results = []
    for name in _tasks(args.tasks):
        results += run_task(settings, name, range(args.trials))
        if not args.json:
            s = summarise([r for r in results if r.task == name])[name]
            print(f"{name}: {s['falls']}/{s['trials']} falls, max tilt {s['max_tilt_deg']:.1f} deg, achieved "
                  f"{s['achieved_mean']}", file=sys.stderr)
    if args.out:
        command = "dribble sim " + " ".join(shlex.quote(a) for a in sys.argv[2:]) if len(sys.argv) > 2 \
            else "dribble sim walk-trials"
        date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(markdown(results, settings, command, date, revision), encoding="utf-8")
    if args.json:
        print_json(as_json(results))
    elif args.out:
        print(f"wrote {args.out}")
    return 0


def _walk(args: argparse.Namespace) -> int:
    from dribble.offline.sim.walk_trials import TASKS, run_trial
    from sim_backend.video import GifRecorder

    _tasks(args.task, "--task")
    if not 0.0 < args.time_scale <= 1.0:
        raise DribbleError("--time-scale must be in (0, 1]")
    settings = load_from_args(args).settings
    if args.gui:
        pb = dataclasses.replace(settings.backend.pybullet, gui=True)
        settings = dataclasses.replace(settings, backend=dataclasses.replace(settings.backend, pybullet=pb))
    recorder = GifRecorder(args.video) if args.video else None
    r = run_trial(settings, TASKS[args.task], args.seed, args.time_scale,
                  on_frame=recorder.on_frame if recorder else None)
    if recorder:
        recorder.close()
    result = dataclasses.asdict(r)
    if args.video:
        result["video"] = args.video
    if args.json:
        print_json(result)
    else:
        print(f"{r.task} seed {r.seed}: {'FELL' if r.fell else 'no fall'}, max tilt {r.max_tilt_deg:.1f} deg, "
              f"vx {r.vx_mm_s:.1f} mm/s, vy {r.vy_mm_s:.1f} mm/s, vtheta {r.vtheta_deg_s:.1f} deg/s, "
              f"RTF {r.sim_s / r.wall_s:.1f}" + (f", video {args.video}" if args.video else ""))
    return 0


def _match_progress(p: dict) -> None:
    tty = sys.stderr.isatty()
    frac = min(1.0, p["t_s"] / p["end_s"])
    bar = "#" * int(30 * frac)
    rtf = p["t_s"] / p["wall_s"] if p["wall_s"] > 0 else 0.0
    line = (f"[{bar:<30s}] {p['t_s']:6.0f}/{p['end_s']:.0f} s  {p['state']:<8s} score {p['score']}  "
            f"{p['wall_s']:5.0f} s wall, RTF {rtf:4.1f}")
    sys.stderr.write(("\r" + line) if tty else (line + "\n"))
    sys.stderr.flush()


def _match(args: argparse.Namespace) -> int:
    import json

    from dribble.cli.common import load_from_args
    from dribble.offline.fakes.fake_gamecontroller import load_script
    from dribble.offline.run_folder import new_run_folder, write_provenance
    from dribble.offline.sim.match import markdown, run_match
    from dribble.offline.sim.match_settings import DEFAULT_MATCH_SCRIPT, DEFAULT_MATCH_SETUP, load_match_setup
    from dribble.robot.configuration import DEFAULT
    from dribble.robot.loop.drivers import stop_on_signals

    if not args.minutes > 0:
        raise DribbleError(f"--minutes must be positive, got {args.minutes}")
    if args.location == DEFAULT:
        args.location = "spl_9x6"
    loaded = load_from_args(args)
    script_path = args.script or DEFAULT_MATCH_SCRIPT
    script = load_script(script_path)
    setup = load_match_setup(args.setup or DEFAULT_MATCH_SETUP)
    folder = new_run_folder("match", f"{args.minutes:g}min-seed{args.seed}", args.out)
    write_provenance(folder, loaded, args.seed, {"script": str(script_path), "minutes": args.minutes,
                                                 "opponents": args.opponents})
    import threading
    stop = threading.Event()
    with stop_on_signals(stop):
        result = run_match(loaded.settings, setup, script, str(script_path), minutes=args.minutes,
                           goalkeeper=args.opponents == "goalkeeper", seed=args.seed, folder=folder,
                           record=not args.no_record, progress=_match_progress, stop=stop)
    if sys.stderr.isatty():
        sys.stderr.write("\n")
    summary = result.summary
    summary["run_dir"] = str(folder)
    text = markdown(summary)
    (folder / "match.md").write_text(text, encoding="utf-8")
    (folder / "result.json").write_text(json.dumps(summary, indent=1, allow_nan=False), encoding="utf-8")
    if result.log is not None:
        from dribble.offline.logs.plot import plot_log
        summary["plot"] = str(plot_log(result.log, folder / "match.png"))
    if args.json:
        print_json(summary)
    else:
        sys.stdout.write(text)
        print(f"run folder {folder}")
    return 130 if summary["stopped_by"] == "signal" else 0


def _speeds(spec: str, max_speed: float) -> tuple[float, ...]:
    out = []
    for part in spec.split(","):
        part = part.strip()
        if not part:
            continue
        if part == "max":
            out.append(max_speed)
            continue
        try:
            out.append(float(part))
        except ValueError:
            raise DribbleError(f"--speeds: {part!r} is not a speed in mm/s (or 'max')") from None
    if not out:
        raise DribbleError("--speeds: no speed given")
    return tuple(out)


def _kick_test(args: argparse.Namespace) -> int:
    from dribble.core.provenance import git_revision
    from dribble.offline.scenes.definitions import load_scenes
    from dribble.offline.sim import kick_test as kt

    settings = load_from_args(args).settings
    max_speed = settings.motion.walking.max_speed_forward_mm_s
    feet = tuple(f.strip() for f in args.feet.split(",") if f.strip())
    spec = kt.KickSpec(speeds_mm_s=_speeds(args.speeds, max_speed), trials=args.trials, feet=feet, seed=args.seed,
                       settle_s=1.0, after_s=3.0, separation_window_s=0.5,
                       fault_rho_mm=load_scenes().indices.fault_rho_mm)
    spec.validate()
    too_fast = [v for v in spec.speeds_mm_s if v > max_speed]
    if too_fast:
        raise DribbleError(f"--speeds: {', '.join(f'{v:g}' for v in too_fast)} mm/s exceed the walk's maximum "
                           f"(motion.walking.max_speed_forward_mm_s = {max_speed:g})")
    profile = settings.ball.profile
    trials = kt.run(settings, spec, progress=kt.progress_bar)
    rows = kt.summarise(settings, spec, trials)
    command = "dribble sim " + " ".join(shlex.quote(a) for a in sys.argv[2:]) if len(sys.argv) > 2 \
        else "dribble sim kick-test"
    revision = git_revision()
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    ball = settings.ball.selected
    table = kt.markdown_table(rows)
    md = f"results/kick_test_{profile}.md" if args.md is None else args.md
    png = f"results/kick_test_{profile}.png" if args.png is None else args.png
    title = (f"kick test, ball {profile} ({ball.diameter_mm:g} mm, {ball.mass_g:g} g, e_foot "
             f"{ball.foot_restitution:g}), {spec.trials} trials x {len(feet)} feet per speed, rev {revision}")
    if png:
        Path(png).parent.mkdir(parents=True, exist_ok=True)
        kt.plot(rows, trials, png, title)
    if md:
        Path(md).parent.mkdir(parents=True, exist_ok=True)
        Path(md).write_text(
            f"# Kick test: ball {profile}\n\nGenerated by `{command}` at git revision `{revision}` on {date}.\n\n"
            f"Ball: {ball.description} ({ball.diameter_mm:g} mm, {ball.mass_g:g} g; foot restitution "
            f"{ball.foot_restitution:g}, rolling deceleration {ball.rolling_deceleration_m_s2:g} m/s^2). "
            f"{spec.trials} seeded trials per speed and foot ({', '.join(feet)}); medians [interquartile range] of "
            f"the trials with a contact; 'walked' = achieved speed over the second before the contact; the "
            f"kinematic model: 200 seeded runs of dribble/offline/kinematic_model.py on the same approach.\n\n"
            + table + (f"\n![kick test]({Path(png).name})\n" if png else ""), encoding="utf-8")
    if args.json:
        import dataclasses as dc
        print_json({"ball_profile": profile, "revision": revision, "command": command,
                    "spec": dc.asdict(spec), "rows": _finite(rows), "trials": _finite([dc.asdict(t) for t in trials])})
    else:
        sys.stdout.write(table)
        for path in (md, png):
            if path:
                print(f"wrote {path}")
    return 0


def _finite(obj):
    """NaN -> None (JSON has no NaN)."""
    if isinstance(obj, float):
        return None if math.isnan(obj) else obj
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj
