"""The learned Q-table as the robot's continuous pushing policy (paper §3.2), and its .npz file format.

The greedy action of each ρ-state gives a speed vx*(ρ_i); between the state centres the policy interpolates
linearly, vx(ρ) = interp(ρ, ρ_i, vx*(ρ_i)), which turns the 55-pair M1 table into a continuous function (Fig. 5).

Two readings of "the greedy action" (`dribbling.policy_interpolation`):

- `argmax` — the paper's plain reading: vx*(ρ_i) = action of argmax_a Q(s_i, a) for every state, also for
  states the agent never visited (their row is still all q0, so argmax gives the first action, the slowest
  speed) and for untried actions (their q0 competes with learned values).
- `visited` — this project's deviation (the default): states the agent never visited (their Q row still all q0)
  carry no information and are left out of the interpolation, and in a visited state the greedy action is taken
  among the actions tried there (an untried action's q0 is no estimate). With q0 = 0 and rewards ≤ 0 (R1), an
  untried action's 0 would otherwise beat every learned value.

Beyond the outermost states used the speed is held.
Files hold the Q-table, the model name and a JSON metadata string; loaded with allow_pickle=False. A policy of a
model over the walk's range (M1-fast, `vx_range: walk`) is built with the walk's forward maximum of the loading
configuration; its metadata `actions_mm_s` (the action speeds it was trained with) must match the ones that
maximum gives, else the walk's maximum changed since training and the table would mean other speeds.
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np

from behaviour.rl.models import DiscreteModel, load_mdp
from dribble.core.bounded import loads_json
from dribble.core.errors import ConfigError

POLICY_FORMAT = 1
#: largest uncompressed member of a policy .npz (a Q-table of the paper's models is a few kB)
MAX_POLICY_MEMBER_BYTES = 16 * 1024 * 1024
INTERPOLATIONS = ("visited", "argmax")


class InterpolatedPolicy:
    def __init__(self, model: DiscreteModel, Q: np.ndarray, metadata: dict | None = None,
                 interpolation: str = "visited"):
        if model.spec.action_kind != "vx" or len(model.spec.features) != 1 or model.spec.features[0].name != "rho":
            raise ConfigError(f"model {model.name}: the interpolated policy needs a rho-only state and vx actions")
        if Q.shape != (model.n_states, model.n_actions):
            raise ConfigError(f"Q-table shape {Q.shape} does not match model {model.name} "
                              f"({model.n_states} x {model.n_actions})")
        self.model = model
        self.Q = Q
        self.metadata = metadata or {}
        centres = np.asarray(model.spec.features[0].values, dtype=float)
        actions = np.asarray(model.spec.actions, dtype=float)
        if interpolation not in INTERPOLATIONS:
            raise ConfigError(f"policy interpolation {interpolation!r}: expected one of {', '.join(INTERPOLATIONS)}")
        self.interpolation = interpolation
        q0 = float(self.metadata.get("q0", 0.0))
        tried = Q != q0
        self.visited = np.any(tried, axis=1)
        if not self.visited.any():
            raise ConfigError(f"model {model.name}: the Q-table was never updated (all entries {q0})")
        if interpolation == "argmax":
            self.rho_centres = centres
            self.vx_greedy = actions[Q.argmax(axis=1)]
        else:
            # A state whose row still holds q0 everywhere was never updated (never visited): its argmax would be
            # an arbitrary first action, so the policy interpolates over the visited states only, greedy among
            # the actions actually tried in each (an untried action's q0 is no estimate).
            masked = np.where(tried, Q, -np.inf)[self.visited]
            self.rho_centres = centres[self.visited]
            self.vx_greedy = actions[masked.argmax(axis=1)]

    def vx(self, rho: float) -> float:
        """Continuous greedy speed (mm/s) at robot–ball distance ρ (mm): linear interpolation between the greedy
        speeds of the visited ρ-states, held constant beyond the outermost visited ones."""
        return float(np.interp(rho, self.rho_centres, self.vx_greedy))

    def save(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        meta = {"format": POLICY_FORMAT, **self.metadata}
        np.savez(path, Q=self.Q, model=np.array(self.model.name), metadata=np.array(json.dumps(meta)))

    @classmethod
    def load(cls, path: Path, interpolation: str = "visited",
             walk_forward_max_mm_s: float | None = None) -> "InterpolatedPolicy":
        """The policy of file `path`; `walk_forward_max_mm_s` (motion.walking.max_speed_forward_mm_s) builds a
        model over the walk's range."""
        try:
            with zipfile.ZipFile(path) as z:  # an .npz: refuse members that would decompress beyond the bound
                big = [i.filename for i in z.infolist() if i.file_size > MAX_POLICY_MEMBER_BYTES]
            if big:
                raise ConfigError(f"{path}: policy member {big[0]} is larger than {MAX_POLICY_MEMBER_BYTES} bytes")
            with np.load(path, allow_pickle=False) as f:
                Q = np.asarray(f["Q"], dtype=float)
                name = str(f["model"])
                meta = loads_json(str(f["metadata"]), max_bytes=MAX_POLICY_MEMBER_BYTES)
        except FileNotFoundError:
            raise ConfigError(f"{path}: policy file not found") from None
        except (KeyError, ValueError, TypeError, OSError, MemoryError, zipfile.BadZipFile, EOFError) as exc:
            raise ConfigError(f"{path}: not a policy file ({type(exc).__name__}: {exc})") from None
        if not isinstance(meta, dict):
            raise ConfigError(f"{path}: policy metadata is a JSON {type(meta).__name__}, expected an object")
        q0 = meta.get("q0", 0.0)
        if isinstance(q0, bool) or not isinstance(q0, (int, float)):
            raise ConfigError(f"{path}: policy metadata q0 must be a number, got {q0!r:.40}")
        if meta.get("format") != POLICY_FORMAT:
            raise ConfigError(f"{path}: policy format {meta.get('format')!r} is not supported "
                              f"(this version reads format {POLICY_FORMAT})")
        if not np.all(np.isfinite(Q)):
            raise ConfigError(f"{path}: Q-table holds non-finite values")
        try:
            model = DiscreteModel.named(name, load_mdp(), walk_forward_max_mm_s)
        except ConfigError as exc:
            raise ConfigError(f"{path}: {exc}") from None
        trained = meta.get("actions_mm_s")
        numbers = isinstance(trained, list) and all(
            isinstance(a, (int, float)) and not isinstance(a, bool) for a in trained)
        if trained is not None and (not numbers or len(trained) != model.n_actions
                                    or not np.allclose(np.asarray(trained, dtype=float), model.spec.actions)):
            raise ConfigError(f"{path}: trained with the actions {trained!r:.80} (mm/s), but model {name} on this "
                              f"configuration's range has {list(model.spec.actions)} (motion.walking."
                              f"max_speed_forward_mm_s changed since training?)")
        return cls(model, Q, meta, interpolation)
