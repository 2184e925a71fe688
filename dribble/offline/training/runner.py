"""`dribble train`: K independent SARSA(λ) runs of N episodes, each followed by a greedy evaluation on held-out
seeds, and the constant-speed baselines on the same seeds and starts — each run a unit of work on an executor
(dribble/offline/executor: worker processes of this machine or Ray tasks), its folder written by this process
when it comes back.

Layout of the output folder (resumable, on either executor: a run whose `meta.json` says complete is skipped on
the next call; every file but timing.json is the same bytes on every executor):

    OUT/<model>-<reward>/run00/{q_table.npz, episodes.csv, eval.csv, meta.json, timing.json}
    OUT/baselines/constant-<vx>/run00/{final.csv, eval.csv, meta.json, timing.json}
    OUT/train.json                 (what was asked, seeds, versions)
    OUT/learning_curves.png, OUT/policy_<combo>.png, OUT/results.md, OUT/summary.json (report.py)

Seeds (every run and episode is reproducible on its own):
- run k of a call with --seed S uses the agent seed S·1000 + k; its training episode e the simulator seed
  (S·1000 + k)·100000 + e, and starts from the scene jittered by that seed (training.yaml `episode.jitter`);
- its greedy evaluation episode j (ε = 0, no learning) the held-out seed (S·1000 + k)·100000 + 50000 + j;
- a constant-speed baseline "run k" plays exactly run k's last 10 % training seeds (`final.csv`, beside the
  learned final level) and its held-out evaluation seeds (`eval.csv`), with the same starts.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import os
import shutil
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from dribble.core.errors import DribbleError
from dribble.core.provenance import versions

COMBOS = (("M1", "R1"), ("M1", "R2"), ("M2", "R1"), ("M2", "R2"))
EPISODE_FIELDS = ("episode", "seed", "epsilon", "time_s", "faults_pct", "fitness", "ball_travelled_mm",
                  "final_ball_target_mm", "success", "end_reason", "total_reward")
EVAL_OFFSET = 50_000          # held-out evaluation seeds: run_seed·100000 + EVAL_OFFSET + j
MAX_EPISODES = EVAL_OFFSET    # training episode seeds stay below the evaluation block
BASELINE_MODEL, BASELINE_REWARD = "M1", "R1"   # the constants are M1 actions; their return is reported under R1


@dataclass(frozen=True)
class TrainSpec:
    model: str
    reward: str
    episodes: int
    runs: int
    sim: str
    seed: int
    out: str
    scene: str = "scene1"
    timeout_s: float | None = None   # None: the scene's timeout
    robot: str = "Default"
    location: str = "Default"
    scenario: str = "Default"
    config: tuple[str, ...] = ()
    eval_episodes: int | None = None   # None: training.yaml evaluation.episodes
    end_on_ball_out: bool | None = None   # None: training.yaml episode.end_on_ball_out (False: the paper's episode)

    @property
    def combo(self) -> str:
        return f"{self.model}-{self.reward}"

    def run_dir(self, k: int) -> Path:
        return Path(self.out) / self.combo / f"run{k:02d}"


@dataclass(frozen=True)
class BaselineSpec:
    """A constant pushing speed played on the seeds of `TrainSpec`-like runs (same out, sim, seed, episodes)."""

    vx_mm_s: float
    episodes: int
    runs: int
    sim: str
    seed: int
    out: str
    scene: str = "scene1"
    timeout_s: float | None = None
    robot: str = "Default"
    location: str = "Default"
    scenario: str = "Default"
    config: tuple[str, ...] = ()
    eval_episodes: int | None = None
    end_on_ball_out: bool | None = None

    @property
    def label(self) -> str:
        return f"constant-{self.vx_mm_s:g}"

    def run_dir(self, k: int) -> Path:
        return Path(self.out) / "baselines" / self.label / f"run{k:02d}"


def run_seed(seed: int, k: int) -> int:
    return seed * 1000 + k


def episode_seed(seed: int, k: int, e: int) -> int:
    return run_seed(seed, k) * 100_000 + e


def eval_seed(seed: int, k: int, j: int) -> int:
    return run_seed(seed, k) * 100_000 + EVAL_OFFSET + j


def final_window(episodes: int) -> int:
    """The last 10 % of the episodes (at least one): the "final" level of a learning curve."""
    return max(1, episodes // 10)


def run_complete(path: Path) -> bool:
    try:
        return json.loads((path / "meta.json").read_text()).get("complete") is True
    except (OSError, ValueError):
        return False


def load_run_settings(spec):
    """The settings a run of `spec` plays with, loaded on the driver (its --config files are the driver's)."""
    from dribble.robot.configuration import load_settings
    return load_settings(spec.robot, spec.location, spec.scenario, spec.config).settings


def training_model(name: str, settings, mdp=None):
    """Model `name` on the range of `settings` (the walk's forward maximum for a fast model), checked against
    `behaviour.speed_range` (behaviour/push_control.py: a fast model needs the walk's range)."""
    from behaviour.push_control import check_speed_range
    from behaviour.rl.models import DiscreteModel
    model = DiscreteModel.named(name, mdp, settings.motion.walking.max_speed_forward_mm_s)
    check_speed_range(model, settings.behaviour.speed_range, f"dribble train --model {name}")
    return model


def check_model_range(name: str, settings) -> None:
    training_model(name, settings)


class _Episodes:
    """The settings, scene, task, setup and runner of one run (learning or baseline)."""

    def __init__(self, spec, controller_for, settings=None):
        from dribble.offline.scenes.definitions import NO_JITTER, load_scenes
        from dribble.offline.training.push_episodes import make_runner, pushing_task
        from dribble.offline.training.sarsa import load_training_setup
        self.settings = load_run_settings(spec) if settings is None else settings
        self.setup = load_training_setup()
        if spec.end_on_ball_out is not None:
            self.setup = dataclasses.replace(self.setup, episode=dataclasses.replace(
                self.setup.episode, end_on_ball_out=spec.end_on_ball_out))
        scenes = load_scenes()
        self.scene = scenes.scene(spec.scene)
        self.jitter = scenes.jitter if self.setup.episode.jitter else NO_JITTER
        self.task = pushing_task(self.settings, spec.timeout_s or self.scene.timeout_s, self.setup)
        self.controller = controller_for(self.task, self.setup)
        self.runner = make_runner(spec.sim, self.settings, self.controller, self.task)

    def play(self, seed: int, epsilon: float, learning: bool) -> tuple[dict, float]:
        """One episode: its row (results only) and its wall time (s)."""
        from dribble.offline.scenes.definitions import jittered
        w0 = time.perf_counter()
        r = self.runner.run(self.controller, jittered(self.scene, seed, self.jitter), seed=seed, epsilon=epsilon,
                            learning=learning)
        return {"seed": seed, "epsilon": epsilon, **r.as_dict()}, time.perf_counter() - w0

    def close(self) -> None:
        self.runner.close()


def _csv_text(rows: list[dict]) -> str:
    f = io.StringIO(newline="")
    w = csv.DictWriter(f, fieldnames=EPISODE_FIELDS)
    w.writeheader()
    w.writerows(rows)
    return f.getvalue()


def _npz_bytes(**arrays) -> bytes:
    f = io.BytesIO()
    np.savez(f, **arrays)
    return f.getvalue()


def _publish(tmp: Path, final: Path) -> None:
    if final.exists():
        shutil.rmtree(final)
    os.replace(tmp, final)


def _fresh(final: Path) -> Path:
    tmp = final.with_name(final.name + ".partial")
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir(parents=True)
    return tmp


def write_run(final: Path, files: dict[str, str | bytes]) -> None:
    """A run folder from its files (name → text or bytes), atomically: meta.json (which says complete) last."""
    tmp = _fresh(final)
    for name in sorted(files, key=lambda n: n == "meta.json"):
        data = files[name]
        (tmp / name).write_bytes(data if isinstance(data, bytes) else data.encode())
    _publish(tmp, final)


def _eval_count(spec, setup) -> int:
    return setup.evaluation.episodes if spec.eval_episodes is None else spec.eval_episodes


def _timing(t0: float, train_walls: list[float], eval_walls: list[float], train_key: str) -> str:
    """timing.json of a run: wall-clock figures, kept out of the result files (they differ from run to run)."""
    return json.dumps({"wall_s": time.perf_counter() - t0, f"{train_key}_wall_s": train_walls,
                       "eval_wall_s": eval_walls}, indent=1)


def play_train_run(spec: TrainSpec, k: int, settings=None) -> dict[str, str | bytes]:
    """One independent run: N episodes of SARSA(λ), then the greedy evaluation on its held-out seeds. Returns the
    run folder's files (the caller writes them: `write_run`)."""
    from behaviour.rl.models import load_mdp
    from dribble.offline.training.push_episodes import make_controller
    from dribble.offline.training.sarsa import SarsaLambda, epsilon_schedule

    mdp = load_mdp()
    settings = load_run_settings(spec) if settings is None else settings
    model = training_model(spec.model, settings, mdp)
    if spec.reward not in mdp.rewards:
        raise DribbleError(f"unknown reward '{spec.reward}' (known: {', '.join(mdp.rewards)})")
    holder: dict = {}

    def controller_for(task, setup):
        holder["agent"] = SarsaLambda(model.n_states, model.n_actions, setup.sarsa, seed=run_seed(spec.seed, k))
        return make_controller(holder["agent"], model, mdp.rewards[spec.reward], task, setup)

    eps = _Episodes(spec, controller_for, settings)
    params = eps.setup.sarsa
    agent = holder["agent"]
    rows, evals, walls, eval_walls = [], [], [], []
    t0 = time.perf_counter()
    try:
        for e in range(spec.episodes):
            epsilon = epsilon_schedule(e, spec.episodes, params.epsilon0, params.decay)
            row, wall = eps.play(episode_seed(spec.seed, k, e), epsilon, learning=True)
            rows.append({"episode": e, **row})
            walls.append(wall)
        for j in range(_eval_count(spec, eps.setup)):
            row, wall = eps.play(eval_seed(spec.seed, k, j), 0.0, learning=False)
            evals.append({"episode": j, **row})
            eval_walls.append(wall)
    finally:
        eps.close()
    meta = {"complete": True, "spec": asdict(spec), "run": k, "agent_seed": run_seed(spec.seed, k),
            "episode_seeds": f"{run_seed(spec.seed, k)}*100000 + episode",
            "eval_seeds": f"{run_seed(spec.seed, k)}*100000 + {EVAL_OFFSET} + j",
            "sarsa": asdict(params), "episode_settings": asdict(eps.setup.episode),
            "failure_reward": eps.controller.failure_reward, "versions": versions()}
    q = _npz_bytes(Q=agent.Q, model=np.array(spec.model),
                   metadata=np.array(json.dumps({"format": 1, "reward": spec.reward, "sim": spec.sim,
                                                 "agent_seed": run_seed(spec.seed, k), "episodes": spec.episodes,
                                                 "q0": params.q0, "vx_range": model.spec.vx_range,
                                                 "vx_max_mm_s": model.spec.vx_max_mm_s,
                                                 "actions_mm_s": list(model.spec.actions)})))
    return {"episodes.csv": _csv_text(rows), "eval.csv": _csv_text(evals), "q_table.npz": q,
            "timing.json": _timing(t0, walls, eval_walls, "episodes"), "meta.json": json.dumps(meta, indent=1)}


def play_baseline_run(spec: BaselineSpec, k: int, settings=None) -> dict[str, str | bytes]:
    """Constant vx on run k's final-window training seeds and its held-out evaluation seeds; the run folder's
    files."""
    from behaviour.rl.models import DiscreteModel, load_mdp
    from dribble.offline.training.agent_push import constant_agent
    from dribble.offline.training.push_episodes import make_controller

    mdp = load_mdp()
    model = DiscreteModel.named(BASELINE_MODEL, mdp)
    agent = constant_agent(model, spec.vx_mm_s)
    eps = _Episodes(spec, lambda task, setup: make_controller(agent, model, mdp.rewards[BASELINE_REWARD], task,
                                                              setup), settings)
    finals, evals, walls, eval_walls = [], [], [], []
    t0 = time.perf_counter()
    try:
        for e in range(spec.episodes - final_window(spec.episodes), spec.episodes):
            row, wall = eps.play(episode_seed(spec.seed, k, e), 0.0, learning=False)
            finals.append({"episode": e, **row})
            walls.append(wall)
        for j in range(_eval_count(spec, eps.setup)):
            row, wall = eps.play(eval_seed(spec.seed, k, j), 0.0, learning=False)
            evals.append({"episode": j, **row})
            eval_walls.append(wall)
    finally:
        eps.close()
    meta = {"complete": True, "spec": asdict(spec), "run": k,
            "seeds": "run k's last 10 % training seeds (final.csv) and its held-out evaluation seeds (eval.csv)",
            "versions": versions()}
    return {"final.csv": _csv_text(finals), "eval.csv": _csv_text(evals),
            "timing.json": _timing(t0, walls, eval_walls, "final"), "meta.json": json.dumps(meta, indent=1)}


def train_one(spec: TrainSpec, k: int) -> dict:
    """Run k of `spec` in this process, its folder written at the end."""
    write_run(spec.run_dir(k), play_train_run(spec, k))
    return {"combo": spec.combo, "run": k, "dir": str(spec.run_dir(k))}


def baseline_one(spec: BaselineSpec, k: int) -> dict:
    write_run(spec.run_dir(k), play_baseline_run(spec, k))
    return {"combo": spec.label, "run": k, "dir": str(spec.run_dir(k))}


def baselines_for(spec: TrainSpec, speeds) -> list[BaselineSpec]:
    """The constant-speed baselines on the seeds of `spec`'s runs."""
    return [BaselineSpec(vx_mm_s=float(v), episodes=spec.episodes, runs=spec.runs, sim=spec.sim, seed=spec.seed,
                         out=spec.out, scene=spec.scene, timeout_s=spec.timeout_s, robot=spec.robot,
                         location=spec.location, scenario=spec.scenario, config=spec.config,
                         eval_episodes=spec.eval_episodes, end_on_ball_out=spec.end_on_ball_out) for v in speeds]


class TrainingUnits:
    """The unit function of `train`: item (spec index, run k) → the run folder's files. Holds every spec with the
    settings the driver loaded for it (workers read no --config file)."""

    def __init__(self, specs: list, settings: list):
        self.specs, self.settings = tuple(specs), tuple(settings)

    def __call__(self, item: tuple[int, int]) -> dict[str, str | bytes]:
        i, k = item
        spec = self.specs[i]
        play = play_train_run if isinstance(spec, TrainSpec) else play_baseline_run
        return play(spec, k, self.settings[i])


def _label(spec) -> str:
    return spec.combo if isinstance(spec, TrainSpec) else spec.label


def train(specs: list, executor) -> list[dict]:
    """Run every missing run of every spec (TrainSpec or BaselineSpec) on `executor` (dribble/offline/executor);
    each run is a unit of work whose folder the driver writes when it comes back. Returns one entry per run done
    now (finished runs are kept)."""
    for s in specs:
        if not 1 <= s.episodes <= MAX_EPISODES:
            raise DribbleError(f"--episodes must be between 1 and {MAX_EPISODES}, got {s.episodes}")
    todo = [(i, k) for i, s in enumerate(specs) for k in range(s.runs) if not run_complete(s.run_dir(k))]
    out = Path(specs[0].out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "train.json").write_text(json.dumps({"specs": [{"kind": type(s).__name__, **asdict(s)} for s in specs],
                                                "versions": versions()}, indent=1))
    if not todo:
        return []
    settings = [load_run_settings(s) for s in specs]
    units = TrainingUnits(specs, settings)
    names = [f"{_label(specs[i])} run{k:02d}" for i, k in todo]
    done = []
    for idx, files in executor.map_unordered(units, todo, names=names, label="train"):
        i, k = todo[idx]
        write_run(specs[i].run_dir(k), files)
        done.append({"combo": _label(specs[i]), "run": k, "dir": str(specs[i].run_dir(k))})
    return done


# -- reading runs back -------------------------------------------------------------------------------------------

NUMERIC = ("time_s", "faults_pct", "fitness", "ball_travelled_mm", "final_ball_target_mm", "total_reward",
           "epsilon")


def read_episodes(path: Path) -> dict:
    """Column arrays of an episodes/eval/final CSV (empty arrays for an empty file)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {key: np.array([float(r[key]) for r in rows]) for key in NUMERIC}
    cols["success"] = np.array([r["success"] == "True" for r in rows], dtype=bool)
    cols["seed"] = np.array([int(r["seed"]) for r in rows], dtype=np.int64)
    cols["end_reason"] = [r["end_reason"] for r in rows]
    return cols


def load_runs(out: Path, combo: str) -> list[dict]:
    """Per-episode rows of every complete run of a combo: list (per run) of column arrays, with the evaluation
    episodes under "eval"."""
    runs = []
    base = out / combo
    for d in sorted(base.glob("run??")) if base.is_dir() else []:
        if not run_complete(d):
            continue
        r = read_episodes(d / "episodes.csv")
        r["eval"] = read_episodes(d / "eval.csv") if (d / "eval.csv").is_file() else None
        r["dir"] = str(d)
        runs.append(r)
    return runs


def load_baselines(out: Path) -> dict[str, list[dict]]:
    """constant-<vx> -> per run {"final": columns, "eval": columns}."""
    res: dict[str, list[dict]] = {}
    base = out / "baselines"
    for b in sorted(base.iterdir(), key=lambda p: float(p.name.split("-", 1)[1])) if base.is_dir() else []:
        runs = [{"final": read_episodes(d / "final.csv"), "eval": read_episodes(d / "eval.csv"), "dir": str(d)}
                for d in sorted(b.glob("run??")) if run_complete(d)]
        if runs:
            res[b.name] = runs
    return res


def q_tables(out: Path, combo: str) -> list[tuple[str, np.ndarray, dict]]:
    tables = []
    for d in sorted((out / combo).glob("run??")):
        if run_complete(d):
            with np.load(d / "q_table.npz", allow_pickle=False) as f:
                tables.append((str(f["model"]), np.asarray(f["Q"]), json.loads(str(f["metadata"]))))
    return tables


def mean_q_table(out: Path, combo: str) -> Optional[tuple[str, np.ndarray, dict]]:
    """(model, mean Q over the runs, the first run's metadata) of a combo, None without complete runs."""
    tables = q_tables(out, combo)
    if not tables:
        return None
    return tables[0][0], np.mean([q for _, q, _ in tables], axis=0), tables[0][2]
