"""The 1-D ball-pushing task as a `gymnasium.Env`, in the kinematic model or the pybullet simulator.

One `step(action)` is one agent period (200 ms): the action is applied as in the MDP model (M1: the action's vx;
M2: vx + Δvx), the full dribbling cognition runs (world model; the FLC holds vy and vθ) and the world advances;
the reward is R1 or R2 on the observed ρ and the requested vx. `terminated` when the robot crosses the goal line
(success) or a failing ending (ball out of the field with `episode.end_on_ball_out`, robot or ball off the carpet,
a fall) ends the episode; `truncated` at the timeout. A failing step (terminated or truncated without success)
adds the failure reward (dribble/offline/training/rewards.py), as in `dribble train`; episodes start from the
scene jittered by the episode seed when training.yaml says so.

Observations: `observation="discrete"` gives the model's state index (Discrete, for tabular learners);
`"continuous"` gives float32 [ρ (mm), ball speed vb (mm/s), requested vx (mm/s)] (Box).

    env = BallPushingEnv(sim="kinematic", model="M1", reward="R1")
    obs, info = env.reset(seed=0)
"""

from __future__ import annotations

import dataclasses
from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from behaviour.dribbling_cognition import DribblingCognition
from behaviour.push_control import PushDecision, check_speed_range
from behaviour.rl.models import DiscreteModel, Observation, load_mdp
from dribble.core.errors import DribbleError
from dribble.offline.scenes.definitions import NO_JITTER, jittered, load_scenes
from dribble.offline.training.pushing_task import PushingTask
from dribble.offline.training.rewards import failure_reward
from dribble.offline.training.rewards import reward as reward_fn
from dribble.offline.training.sarsa import load_training_setup
from dribble.robot.stack import build_cognition


class _ExternalPush:
    """PushController whose vx is set from outside (the environment's action)."""

    def __init__(self, vx: float):
        self.vx = vx
        self.last_obs: Optional[Observation] = None

    def reset(self) -> None:
        self.last_obs = None

    def decide(self, t_ns: int, obs: Observation) -> PushDecision:
        self.last_obs = obs
        return PushDecision(self.vx, -1, -1)


class _KinematicWorld:
    def __init__(self, settings, cognition: DribblingCognition):
        from dribble.offline.kinematic_model import KinematicSim, for_speed_range, load_kinematic_params
        self.sim = KinematicSim(for_speed_range(load_kinematic_params(), settings))
        self.cognition = cognition
        self.steps_per_period = max(1, int(round(load_training_setup().agent_period_ms * 1e-3 / self.sim.p.step_s)))

    def reset(self, scene, seed: int):
        import math

        from dribble.offline.kinematic_model import KinematicScene
        st = self.sim.reset(KinematicScene(scene.robot_x_mm, scene.robot_y_mm, scene.robot_theta, scene.ball_x_mm,
                                           scene.ball_y_mm), seed)
        self.cognition.reset()
        self.start = (st.robot_x, st.robot_y, st.robot_theta, math.cos(st.robot_theta), math.sin(st.robot_theta))
        self.t_ns = 0
        self.state = st

    def truth(self):
        st = self.state
        return st.t_s, st.robot_x, st.robot_y, st.ball_x, st.ball_y

    def advance(self, end) -> Optional[str]:
        from behaviour.geometry import wrap_angle
        from dribble.core.representations import Odometry
        x0, y0, th0, c0, s0 = self.start
        step_ns = int(round(self.sim.p.step_s * 1e9))
        for _ in range(self.steps_per_period):
            st = self.state
            dx, dy = st.robot_x - x0, st.robot_y - y0
            odo = Odometry(t_ns=self.t_ns, x=c0 * dx + s0 * dy, y=-s0 * dx + c0 * dy,
                           theta=wrap_angle(st.robot_theta - th0))
            req = self.cognition.update(self.t_ns, None, odo, self.sim.percepts(self.t_ns)).motion_request
            self.state = self.sim.step(req.vx, req.vy, req.vtheta)
            self.t_ns += step_ns
            reason = end(*self.truth())
            if reason:
                return reason
        return None

    def close(self) -> None:
        pass


class _PybulletWorld:
    def __init__(self, settings, cognition: DribblingCognition):
        from dribble.offline.sim.session import SimSession
        self.session = SimSession(settings, cognition)
        self.session.open()
        self.cognition = cognition
        self.frames_per_period = int(round(load_training_setup().agent_period_ms * 1e-3 * self.session.backend.rate_hz))
        self.stepper = None

    def reset(self, scene, seed: int):
        from sim_backend.placement import Scene
        if self.stepper is not None:
            self.stepper.finish(settle=False)
        self.session.backend.reset(Scene(scene.robot_x_mm, scene.robot_y_mm, scene.robot_theta, scene.ball_x_mm,
                                         scene.ball_y_mm), seed)
        self.cognition.reset()
        self.stepper = self.session.loop.lockstep()

    def truth(self):
        gt = self.session.backend.ground_truth()
        return gt.t_ns * 1e-9, gt.robot_x, gt.robot_y, gt.ball_x, gt.ball_y

    def advance(self, end) -> Optional[str]:
        from dribble.offline.sim.session import FALL_TILT_RAD
        for _ in range(self.frames_per_period):
            self.stepper.step()
            if self.session.backend.torso_tilt() > FALL_TILT_RAD:
                return "fell"
            reason = end(*self.truth())
            if reason:
                return reason
        return None

    def close(self) -> None:
        if self.stepper is not None:
            self.stepper.finish(settle=False)
            self.stepper = None
        self.session.close()


class BallPushingEnv(gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, sim: str = "kinematic", model: str = "M1", reward: str = "R1",
                 observation: str = "discrete", scene: str = "scene1", timeout_s: Optional[float] = None,
                 settings=None):
        from dribble.robot.configuration import load_settings
        mdp = load_mdp()
        if reward not in mdp.rewards:
            raise DribbleError(f"unknown reward '{reward}' (known: {', '.join(mdp.rewards)})")
        if observation not in ("discrete", "continuous"):
            raise DribbleError(f"observation must be 'discrete' or 'continuous', not {observation!r}")
        settings = settings or load_settings().settings
        self.model = DiscreteModel.named(model, mdp, settings.motion.walking.max_speed_forward_mm_s)
        check_speed_range(self.model, settings.behaviour.speed_range, f"BallPushingEnv(model={model!r})")
        self.reward_spec = mdp.rewards[reward]
        self.observation_mode = observation
        scenes = load_scenes()
        self.scene = scenes.scene(scene)
        settings = dataclasses.replace(settings, dribbling=dataclasses.replace(settings.dribbling, mode="push_only"))
        setup = load_training_setup()
        self.task = PushingTask.on(settings, scenes, timeout_s or self.scene.timeout_s, setup.episode.end_on_ball_out)
        self.jitter = scenes.jitter if setup.episode.jitter else NO_JITTER
        self.failure_reward = failure_reward(self.reward_spec, self.task.horizon_steps(setup.agent_period_ms * 1e-3),
                                             self.task.rho_max_mm, self.model.spec.vx_min_mm_s)
        self.push = _ExternalPush(self.model.spec.vx_min_mm_s)
        cognition = build_cognition(settings, provider="dribbling", push=self.push)
        if sim == "kinematic":
            self.world = _KinematicWorld(settings, cognition)
        elif sim == "pybullet":
            self.world = _PybulletWorld(settings, cognition)
        else:
            raise DribbleError(f"unknown simulator '{sim}' (choose kinematic or pybullet)")
        self.action_space = spaces.Discrete(self.model.n_actions)
        if observation == "discrete":
            self.observation_space = spaces.Discrete(self.model.n_states)
        else:
            self.observation_space = spaces.Box(low=np.array([0.0, -5000.0, 0.0], dtype=np.float32),
                                                high=np.array([10000.0, 5000.0, 1000.0], dtype=np.float32),
                                                dtype=np.float32)

    def _end(self, t_s, robot_x, robot_y, ball_x, ball_y) -> Optional[str]:
        return self.task.end_reason(t_s, robot_x, robot_y, ball_x, ball_y)

    def _observation(self):
        o = self.push.last_obs or Observation(rho=0.0, vb=0.0, vx=self.push.vx)
        o = Observation(rho=o.rho, vb=o.vb, vx=self.push.vx)
        if self.observation_mode == "discrete":
            return int(self.model.state(o)), o
        box = np.clip(np.array([o.rho, o.vb, o.vx], dtype=np.float32), self.observation_space.low,
                      self.observation_space.high)
        return box, o

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict[str, Any]] = None):
        super().reset(seed=seed)
        episode_seed = int(self.np_random.integers(0, 2**31 - 1))
        self.world.reset(jittered(self.scene, episode_seed, self.jitter), episode_seed)
        self.push.vx = self.model.spec.vx_min_mm_s
        reason = self.world.advance(self._end)     # one period to get the first observation
        obs, o = self._observation()
        return obs, {"rho_mm": o.rho, "episode_seed": episode_seed, "end_reason": reason}

    def step(self, action):
        if not self.action_space.contains(action):
            raise DribbleError(f"action {action!r} is not in {self.action_space}")
        self.push.vx = self.model.next_vx(int(action), self.push.vx)
        reason = self.world.advance(self._end)
        obs, o = self._observation()
        r = float(reward_fn(self.reward_spec, o.rho, self.push.vx, self.task.rho_max_mm))
        truncated = reason == "timeout"
        terminated = reason is not None and not truncated
        if reason is not None and not self.task.success(reason):
            r += self.failure_reward
        return obs, r, terminated, truncated, {"rho_mm": o.rho, "vx_mm_s": self.push.vx, "end_reason": reason}

    def close(self) -> None:
        self.world.close()
