"""Ball-pushing training episodes in the pybullet simulator, through the full stack (walking engine, loop,
dribbling cognition with the learning agent setting vx)."""

from __future__ import annotations

from dribble.offline.sim.session import SimSession
from dribble.offline.training.agent_push import AgentPushController
from dribble.offline.training.indices import EpisodeIndices, IndexAccumulator
from dribble.offline.training.pushing_task import PushingTask, training_settings
from dribble.robot.stack import build_cognition


class PybulletRunner:
    def __init__(self, settings, controller: AgentPushController, task: PushingTask):
        s = training_settings(settings)
        self.task = task
        self.cognition = build_cognition(s, provider="dribbling", push=controller)
        self.acc: IndexAccumulator | None = None
        self._last_t = 0.0
        self.session = SimSession(s, self.cognition, frame_hooks=[self._sample])
        self.session.open()

    def _sample(self, gt) -> None:
        t = gt.t_ns * 1e-9
        if self.acc is not None:
            self.acc.sample(t, t - self._last_t, (gt.robot_x, gt.robot_y), (gt.ball_x, gt.ball_y))
        self._last_t = t

    def run(self, controller, scene, seed, epsilon, learning=True) -> EpisodeIndices:
        self.acc = IndexAccumulator(self.task.target, self.task.rho_fault_mm)
        self._last_t = 0.0
        self.acc.sample(0.0, 0.0, (scene.robot_x_mm, scene.robot_y_mm), (scene.ball_x_mm, scene.ball_y_mm))
        controller.start_episode(epsilon, self.acc, learning)
        task = self.task

        def end(gt):
            return task.end_reason(gt.t_ns * 1e-9, gt.robot_x, gt.robot_y, gt.ball_x, gt.ball_y)

        run = self.session.episode(scene, seed, end, task.timeout_s)
        ok = task.success(run.reason)
        controller.finish(failed=not ok)
        return self.acc.result(ok, run.reason)

    def close(self) -> None:
        self.session.close()
