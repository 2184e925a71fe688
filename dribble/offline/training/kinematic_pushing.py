"""Ball-pushing episodes in the fast kinematic model (dribble.offline.kinematic_model), through the same dribbling
cognition
(world model, FLC for vy/vθ, the agent for vx) that runs in the pybullet simulator and on the robot."""

from __future__ import annotations

import math

from behaviour.dribbling_cognition import DribblingCognition
from behaviour.geometry import wrap_angle
from dribble.core.representations import Odometry
from dribble.offline.kinematic_model import KinematicScene, KinematicSim
from dribble.offline.scenes.definitions import SceneSpec
from dribble.offline.training.agent_push import AgentPushController
from dribble.offline.training.indices import EpisodeIndices, IndexAccumulator
from dribble.offline.training.pushing_task import PushingTask


def run_kinematic_episode(sim: KinematicSim, cognition: DribblingCognition, controller: AgentPushController,
                          task: PushingTask, scene: SceneSpec, seed: int, epsilon: float,
                          learning: bool = True) -> EpisodeIndices:
    start = KinematicScene(scene.robot_x_mm, scene.robot_y_mm, scene.robot_theta, scene.ball_x_mm, scene.ball_y_mm)
    st = sim.reset(start, seed)
    cognition.reset()
    acc = IndexAccumulator(task.target, task.rho_fault_mm)
    controller.start_episode(epsilon, acc, learning)
    step_s = sim.p.step_s
    step_ns = int(round(step_s * 1e9))
    x0, y0, th0 = st.robot_x, st.robot_y, st.robot_theta
    c0, s0 = math.cos(th0), math.sin(th0)
    t_ns = 0
    acc.sample(0.0, 0.0, (st.robot_x, st.robot_y), (st.ball_x, st.ball_y))
    while True:
        dx, dy = st.robot_x - x0, st.robot_y - y0   # odometry: displacement in the start frame
        odo = Odometry(t_ns=t_ns, x=c0 * dx + s0 * dy, y=-s0 * dx + c0 * dy, theta=wrap_angle(st.robot_theta - th0))
        out = cognition.update(t_ns, None, odo, sim.percepts(t_ns))
        req = out.motion_request
        st = sim.step(req.vx, req.vy, req.vtheta)
        t_ns += step_ns
        acc.sample(st.t_s, step_s, (st.robot_x, st.robot_y), (st.ball_x, st.ball_y))
        reason = task.end_reason(st.t_s, st.robot_x, st.robot_y, st.ball_x, st.ball_y)
        if reason is not None:
            ok = task.success(reason)
            controller.finish(failed=not ok)
            return acc.result(ok, reason)
