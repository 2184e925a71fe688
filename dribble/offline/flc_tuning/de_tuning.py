"""Eq. (2): Differential Evolution over the fuzzy-set parameters of the three TSK rule bases, on S training
scenes of the kinematic model. scipy is imported lazily (offline tool; the robot never imports this module).

- fitness: `episodes.scene_fitness` (F = mean of t_i / ρ_0,i in s/m), every candidate on the same scenes and the
  same noise seeds;
- `scipy.optimize.differential_evolution` with a fixed `rng`, `polish=False`, each generation's population
  evaluated on an executor (dribble/offline/executor: worker processes or Ray tasks, scipy's map-like `workers`)
  with `updating='deferred'`, so the tuning is the same on every executor and worker count;
- the fuzzy sets stay ordered: every `ordered` pair of the rule bases (`lower` + `min_gap` <= `upper`, e.g. the
  centre of "γ Low" below that of "γ High") is a linear constraint of the DE (scipy's feasibility rules: an
  infeasible candidate never replaces a feasible one), so the tuned sets keep the meaning of Table 1's labels;
- after every generation: one progress line on stderr and a checkpoint (`.npz`, no pickle: population, energies,
  fitness history, finished generations and a JSON header of the run's settings) written atomically, so an
  interrupted run loses no finished generation. `resume=True` starts from the checkpoint's population
  (`init=`), with the rng seeded from (seed, finished generations): a resumed run is deterministic, though not
  bit-identical to an uninterrupted one.
"""

from __future__ import annotations

import json
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence, TextIO

import numpy as np

from behaviour.alignment import AlignmentBehaviour
from behaviour.behaviour_settings import BehaviourSettings
from behaviour.controllers import FLC_DIR, FuzzyController, load_fuzzy_controller
from dribble.core.configloader import load_file, param
from dribble.core.errors import ConfigError, DribbleError
from dribble.core.field import FieldGeometry
from dribble.offline.flc_tuning.alignment_episodes import AlignedCriteria, SceneRanges, evaluate, scene_fitness
from dribble.offline.kinematic_model import KinematicScene, KinematicSim, load_kinematic_params

TUNING_FILE = Path(__file__).resolve().parent / "tuning.yaml"


@dataclass(frozen=True)
class DESettings:
    popsize: int = param(lo=1, hi=100)
    mutation: tuple[float, float] = param(lo=0.0, hi=2.0)
    recombination: float = param(lo=0.0, hi=1.0)
    strategy: str = param()


@dataclass(frozen=True)
class TuningSetup:
    aligned: AlignedCriteria
    training_scenes: SceneRanges
    de: DESettings


def load_tuning_setup(path: str | Path = TUNING_FILE) -> TuningSetup:
    return load_file(TuningSetup, path, role="FLC tuning setup")


@dataclass(frozen=True)
class ParameterLayout:
    """The tuned vector: (rule base name, parameter name) per entry, with its range."""

    names: tuple[tuple[str, str], ...]
    lo: tuple[float, ...]
    hi: tuple[float, ...]
    initial: tuple[float, ...]
    #: (index of lower, index of upper, min_gap): x[lower] + min_gap <= x[upper]
    orders: tuple[tuple[int, int, float], ...] = ()

    @staticmethod
    def of(flc: FuzzyController) -> "ParameterLayout":
        names, lo, hi, x0 = [], [], [], []
        orders = []
        for rb in flc.rule_bases().values():
            for k, p in rb.spec.parameters.items():
                names.append((rb.name, k))
                lo.append(p.lo)
                hi.append(p.hi)
                x0.append(p.value)
            for o in rb.spec.ordered:
                orders.append((names.index((rb.name, o.lower)), names.index((rb.name, o.upper)), o.min_gap))
        return ParameterLayout(tuple(names), tuple(lo), tuple(hi), tuple(x0), tuple(orders))

    def constraint(self):
        """The ordering as a scipy LinearConstraint (A x <= -gap), or None when nothing is ordered."""
        if not self.orders:
            return None
        from scipy.optimize import LinearConstraint
        A = np.zeros((len(self.orders), len(self.names)))
        for row, (i, j, _) in enumerate(self.orders):
            A[row, i], A[row, j] = 1.0, -1.0
        return LinearConstraint(A, -np.inf, -np.array([g for _, _, g in self.orders]))

    def ordered(self, x: Sequence[float]) -> bool:
        return all(x[i] + g <= x[j] for i, j, g in self.orders)

    def to_values(self, x: Sequence[float]) -> dict[str, dict[str, float]]:
        out: dict[str, dict[str, float]] = {}
        for (rb, k), v in zip(self.names, x):
            out.setdefault(rb, {})[k] = float(v)
        return out


class Fitness:
    """Picklable objective for DE workers: holds only plain data (the kinematic model's parameters as loaded by the
    driver, not the path of their file), builds the controller in each process. rule_dir None: the rule bases of
    the installed package (behaviour/flc/), found by each worker in its own install."""

    def __init__(self, behaviour: BehaviourSettings, field: FieldGeometry, kinematic_file: str,
                 scenes: Sequence[KinematicScene], seed: int, criteria: AlignedCriteria, rule_dir: str | None = None):
        self.behaviour = behaviour
        self.field = field
        self.kinematic_file = str(kinematic_file)
        self.kinematic = load_kinematic_params(kinematic_file)
        self.scenes = tuple(scenes)
        self.seed = seed
        self.criteria = criteria
        self.rule_dir = rule_dir
        self._cache: tuple | None = None

    def __getstate__(self) -> dict:
        d = dict(self.__dict__)
        d["_cache"] = None
        return d

    def _parts(self) -> tuple[FuzzyController, KinematicSim, ParameterLayout]:
        if self._cache is None:
            rules = FLC_DIR if self.rule_dir is None else Path(self.rule_dir)
            flc = load_fuzzy_controller(self.behaviour.limits, rules)
            sim = KinematicSim(self.kinematic)
            self._cache = (flc, sim, ParameterLayout.of(flc))
        return self._cache

    def controller(self, x: Sequence[float]) -> FuzzyController:
        flc, _, layout = self._parts()
        return flc.with_parameters(layout.to_values(x))

    def __call__(self, x: np.ndarray) -> float:
        _, sim, layout = self._parts()
        if not layout.ordered(x):
            # scipy evaluates infeasible trial vectors too (it ranks them by violation, not by this value);
            # such a vector has no controller (its sets are out of order), so it gets the worst fitness
            return math.inf
        ctl = self.controller(x)
        target = self.field.opponent_goal_mm
        res = evaluate(lambda: AlignmentBehaviour(self.behaviour, target, ctl), sim, self.scenes, self.seed, target,
                       self.criteria, self.field)
        return scene_fitness(res)


# -- checkpoints ------------------------------------------------------------------------------------------------

def save_checkpoint(path: Path, header: dict, population: np.ndarray, energies: np.ndarray,
                    history: Sequence[float], generations: int, best_x: np.ndarray) -> None:
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, header=np.array(json.dumps(header, sort_keys=True)), population=population,
             energies=energies, history=np.asarray(history, dtype=float), generations=np.array(generations),
             best_x=best_x)
    os.replace(tmp, path)


def load_checkpoint(path: Path) -> dict:
    try:
        with np.load(path, allow_pickle=False) as z:
            return {"header": json.loads(str(z["header"])), "population": z["population"],
                    "energies": z["energies"], "history": [float(v) for v in z["history"]],
                    "generations": int(z["generations"]), "best_x": z["best_x"]}
    except (OSError, KeyError, ValueError) as exc:
        raise DribbleError(f"{path}: not a tune-flc checkpoint ({exc})") from None


def _is_terminal(stream: TextIO | None) -> bool:
    """A bar over each generation's evaluations on a terminal; a log gets the generation lines only."""
    return stream is not None and bool(getattr(stream, "isatty", lambda: False)())


@dataclass
class TuningResult:
    best_x: np.ndarray
    best_fitness: float
    initial_fitness: float
    history: list[float]
    generations: int
    evaluations: int
    layout: ParameterLayout
    interrupted: bool = False
    extra: dict = field(default_factory=dict)


def tune(fitness: Fitness, generations: int, seed: int, setup: DESettings, executor=None,
         checkpoint: Path | None = None, resume: bool = False, header: dict | None = None,
         progress: TextIO | None = sys.stderr) -> TuningResult:
    """Run DE for `generations` generations in total (counting those of a resumed checkpoint).

    executor (dribble/offline/executor): each generation's population is evaluated as units of work on it (scipy's
    map-like `workers`, `updating='deferred'`): the result is the same on every executor and worker count. None:
    every evaluation in this process, one after the other (`updating='immediate'`: another, equally valid, run)."""
    from scipy.optimize import differential_evolution  # lazy: offline only

    _, _, layout = fitness._parts()
    bounds = list(zip(layout.lo, layout.hi))
    x0 = np.array(layout.initial)
    initial_fitness = fitness(x0)
    header = dict(header or {})
    header.update({"seed": seed, "parameters": ["/".join(n) for n in layout.names]})
    history: list[float] = []
    done = 0
    init: str | np.ndarray = "latinhypercube"
    if resume and checkpoint is not None and checkpoint.exists():
        ck = load_checkpoint(checkpoint)
        if ck["header"].get("parameters") != header["parameters"] or ck["header"].get("seed") != seed:
            raise ConfigError(f"{checkpoint}: checkpoint is of another run (seed/parameters differ); "
                              f"delete it or drop --resume")
        history, done, init = ck["history"], ck["generations"], ck["population"]
        nfev_prev = int(ck["header"].get("evaluations", 0))
        header["evaluations_before"] = nfev_prev
        if progress:
            print(f"tune-flc: resuming from {checkpoint} after {done} generations (best F {history[-1]:.4f})",
                  file=progress, flush=True)
    remaining = generations - done
    if remaining <= 0:
        ck = load_checkpoint(checkpoint)  # type: ignore[arg-type]
        return TuningResult(ck["best_x"], float(min(ck["energies"])), initial_fitness, history, done,
                            int(ck["header"].get("evaluations", 0)), layout)
    state = {"gen": done, "nfev": 0}
    nfev_before = int(header.get("evaluations_before", 0))

    def on_generation(intermediate_result) -> bool:
        state["gen"] += 1
        r = intermediate_result
        history.append(float(r.fun))
        state["nfev"] = int(r.nfev)
        header["evaluations"] = nfev_before + state["nfev"]
        if checkpoint is not None:
            save_checkpoint(checkpoint, header, np.asarray(r.population), np.asarray(r.population_energies),
                            history, state["gen"], np.asarray(r.x))
        if progress:
            e = np.asarray(r.population_energies)
            print(f"tune-flc: generation {state['gen']}/{generations} best F {r.fun:.4f} s/m "
                  f"(mean {float(np.mean(e)):.4f}, initial {initial_fitness:.4f}) evaluations {r.nfev}",
                  file=progress, flush=True)
        return False

    rng = np.random.default_rng([seed, done])
    interrupted = False
    try:
        constraint = layout.constraint()
        res = differential_evolution(fitness, bounds, strategy=setup.strategy, maxiter=remaining,
                                     constraints=() if constraint is None else constraint,
                                     popsize=setup.popsize, mutation=setup.mutation,
                                     recombination=setup.recombination, rng=rng, polish=False, init=init,
                                     workers=1 if executor is None else executor.ordered_map(
                                         "tune-flc evaluations", progress=_is_terminal(progress)),
                                     updating="immediate" if executor is None else "deferred",
                                     callback=on_generation, tol=0.0, atol=0.0,
                                     x0=None if done else x0)
        best_x, best_f = np.asarray(res.x), float(res.fun)
    except KeyboardInterrupt:
        interrupted = True
        if checkpoint is None or not checkpoint.exists():
            raise
        ck = load_checkpoint(checkpoint)
        best_x, best_f = ck["best_x"], float(min(ck["energies"]))
    total = int(header.get("evaluations", nfev_before + state["nfev"]))
    return TuningResult(best_x, best_f, initial_fitness, history, state["gen"], total, layout, interrupted)
