"""Episode runners: one ball-pushing episode in a chosen simulator, through the same cognition and agent code.

`run(controller, scene, seed, epsilon, learning)` plays one episode from `scene` (a SceneSpec, already jittered by
the caller) with noise seed `seed`; `controller` is the one the runner was built with (its cognition holds it).
"""

from __future__ import annotations

from typing import Protocol

from behaviour.rl.models import DiscreteModel, RewardSpec
from dribble.core.errors import DribbleError
from dribble.offline.scenes.definitions import SceneSpec, load_scenes
from dribble.offline.training.agent_push import AgentPushController
from dribble.offline.training.indices import EpisodeIndices
from dribble.offline.training.pushing_task import PushingTask, training_settings
from dribble.offline.training.rewards import failure_reward
from dribble.robot.stack import build_cognition


class EpisodeRunner(Protocol):
    def run(self, controller: AgentPushController, scene: SceneSpec, seed: int, epsilon: float,
            learning: bool = True) -> EpisodeIndices: ...

    def close(self) -> None: ...


def pushing_task(settings, timeout_s: float, setup) -> PushingTask:
    """The 1-D task on the configured field with training.yaml's episode settings."""
    return PushingTask.on(settings, load_scenes(), timeout_s, setup.episode.end_on_ball_out)


def make_controller(agent, model: DiscreteModel, reward_spec: RewardSpec, task: PushingTask,
                    setup) -> AgentPushController:
    """The pushing controller of an agent (learning or constant) with the task's reward bound and failure reward."""
    period_s = setup.agent_period_ms * 1e-3
    p = failure_reward(reward_spec, task.horizon_steps(period_s), task.rho_max_mm, model.spec.vx_min_mm_s)
    return AgentPushController(agent, model, reward_spec, int(round(setup.agent_period_ms * 1e6)),
                               rho_max_mm=task.rho_max_mm, failure_reward=p)


class KinematicRunner:
    def __init__(self, settings, controller: AgentPushController, task: PushingTask):
        from dribble.offline.kinematic_model import KinematicSim, for_speed_range, load_kinematic_params
        s = training_settings(settings)
        self.task = task
        self.sim = KinematicSim(for_speed_range(load_kinematic_params(), settings))
        self.cognition = build_cognition(s, provider="dribbling", push=controller)

    def run(self, controller, scene, seed, epsilon, learning=True) -> EpisodeIndices:
        from dribble.offline.training.kinematic_pushing import run_kinematic_episode
        return run_kinematic_episode(self.sim, self.cognition, controller, self.task, scene, seed, epsilon, learning)

    def close(self) -> None:
        pass


def make_runner(sim: str, settings, controller: AgentPushController, task: PushingTask) -> EpisodeRunner:
    if sim == "kinematic":
        return KinematicRunner(settings, controller, task)
    if sim == "pybullet":
        from dribble.offline.training.pybullet_push_episodes import PybulletRunner
        return PybulletRunner(settings, controller, task)
    raise DribbleError(f"unknown simulator '{sim}' (choose kinematic or pybullet)")
