"""Looking ahead over the walk request latency (behaviour/latency_prediction.py) and the aim point behind the goal
line (behaviour/alignment.py): hand-computed values, and the cognition acting on the predicted world."""

import dataclasses
import math

import pytest

from behaviour.alignment import AlignmentBehaviour
from behaviour.latency_prediction import LatencyPredictor, rolled_distance, twist_displacement
from behaviour.odometry_history import compose, odometry_delta
from dribble.core.representations import BallModel, BallPercept, MotionMode, MotionRequest, RobotPose
from dribble.robot.configuration import load_settings
from dribble.robot.stack import build_cognition

MS = 1_000_000


def walk(t_ms, vx=0.0, vy=0.0, vtheta=0.0):
    return MotionRequest(t_ns=t_ms * MS, mode=MotionMode.WALK, vx=vx, vy=vy, vtheta=vtheta)


def ball(x, y, vx=0.0, vy=0.0):
    return BallModel(t_ns=0, x=x, y=y, vx=vx, vy=vy, position_std=10.0, last_seen_ns=0, valid=True)


def pose(x, y, theta):
    return RobotPose(t_ns=0, x=x, y=y, theta=theta, std_xy=10.0, std_theta=0.01)


def test_twist_displacement_straight_and_on_an_arc():
    assert twist_displacement(100.0, -20.0, 0.0, 2.0) == pytest.approx((200.0, -40.0, 0.0))
    # a quarter circle: 100 mm/s at pi/2 rad/s for 1 s -> radius 200/pi, ends at (r, r) turned by 90 deg
    r = 100.0 / (math.pi / 2)
    assert twist_displacement(100.0, 0.0, math.pi / 2, 1.0) == pytest.approx((r, r, math.pi / 2))
    # composing two halves of the arc gives the whole arc
    half = twist_displacement(100.0, 0.0, math.pi / 2, 0.5)
    assert compose(half, half) == pytest.approx((r, r, math.pi / 2))
    assert odometry_delta((0.0, 0.0, 0.0), compose((0.0, 0.0, 0.0), half)) == pytest.approx(half)


def test_rolled_distance_stops_without_rolling_back():
    assert rolled_distance(500.0, 0.0, 0.1) == pytest.approx(50.0)
    assert rolled_distance(500.0, 1000.0, 0.1) == pytest.approx(50.0 - 5.0)
    assert rolled_distance(100.0, 1000.0, 1.0) == pytest.approx(5.0)   # stopped after 0.1 s


def test_displacement_integrates_the_requests_still_on_their_way():
    p = LatencyPredictor(100.0, 0.0)
    p.record(walk(0, vx=100.0))
    p.record(MotionRequest.stand(50 * MS))
    # at t = 100 ms the window [100, 200] ms runs request 0 over [100, 150) and the stand over [150, 200)
    assert p.displacement(100 * MS) == pytest.approx((5.0, 0.0, 0.0))
    # at t = 150 ms only the stand is left
    assert p.displacement(150 * MS) == pytest.approx((0.0, 0.0, 0.0))
    # at t = 20 ms: [20, 100) standing (nothing issued before 0 - L), [100, 120] request 0 -> 2 mm
    assert p.displacement(20 * MS) == pytest.approx((2.0, 0.0, 0.0))


def test_old_requests_are_dropped_but_the_one_in_effect_is_kept():
    p = LatencyPredictor(100.0, 0.0)
    for k in range(100):
        p.record(walk(10 * k, vx=float(k)))
    assert len(p._requests) <= 12
    # window [990, 1090] ms runs the requests issued in [890, 990] ms: vx = 89 .. 99, 10 ms each
    assert p.displacement(990 * MS)[0] == pytest.approx(sum(range(89, 99)) * 0.01, abs=1e-9)


def test_predict_moves_ball_and_pose_to_the_future_frame():
    p = LatencyPredictor(100.0, 0.0)
    p.record(walk(-200, vx=100.0))
    b, q = p.predict(0, ball(500.0, 30.0, vx=200.0), pose(1000.0, -500.0, math.pi / 2))
    assert (b.x, b.y, b.vx, b.vy) == pytest.approx((500.0 + 20.0 - 10.0, 30.0, 200.0, 0.0))
    assert (q.x, q.y, q.theta) == pytest.approx((1000.0, -490.0, math.pi / 2))
    # friction slows the ball during the look-ahead
    p2 = LatencyPredictor(100.0, 1000.0)
    b2, _ = p2.predict(0, ball(500.0, 0.0, vx=200.0), pose(0.0, 0.0, 0.0))
    assert (b2.x, b2.vx) == pytest.approx((500.0 + 20.0 - 5.0, 100.0))
    # turning during the look-ahead rotates the ball into the new frame
    p3 = LatencyPredictor(100.0, 0.0)
    p3.record(walk(-200, vtheta=math.pi / 2))
    b3, q3 = p3.predict(0, ball(1000.0, 0.0), pose(0.0, 0.0, 0.0))
    a = math.pi / 20
    assert (b3.x, b3.y) == pytest.approx((1000.0 * math.cos(a), -1000.0 * math.sin(a)))
    assert q3.theta == pytest.approx(a)


def test_zero_lookahead_is_the_identity_and_bad_values_are_refused():
    p = LatencyPredictor(0.0, 150.0)
    p.record(walk(0, vx=100.0))
    b, q = ball(300.0, 0.0, vx=50.0), pose(0.0, 0.0, 0.0)
    assert p.predict(10 * MS, b, q) == (b, q)
    for bad in (float("nan"), -1.0, float("inf")):
        with pytest.raises(ValueError, match="lookahead_ms"):
            LatencyPredictor(bad, 0.0)


def _run_cognition(lookahead_ms):
    s = load_settings().settings
    s = dataclasses.replace(s, behaviour=dataclasses.replace(s.behaviour, latency_lookahead_ms=lookahead_ms))
    cog = build_cognition(s, provider="dribbling")
    rho = []
    for k in range(30):
        t = k * 33 * MS
        percepts = (BallPercept(t_ns=t, x=700.0, y=0.0, distance_std=5.0),
                    RobotPose(t_ns=t, x=-1000.0, y=0.0, theta=0.0, std_xy=5.0, std_theta=0.01))
        out = cog.update(t, None, None, percepts)
        rho.append(out.behaviour_state.rho)
    return rho


def test_the_cognition_acts_on_the_predicted_ball():
    plain, ahead = _run_cognition(0.0), _run_cognition(300.0)
    assert plain[0] == pytest.approx(ahead[0])           # nothing issued yet: nothing to look ahead
    # once it walks forward, the ball it acts on is closer by what the requests on their way will walk
    assert all(a < p - 1.0 for p, a in zip(plain[5:], ahead[5:]))


def test_the_behaviour_aims_behind_the_goal_line():
    s = load_settings().settings.behaviour
    assert s.aim_depth_mm > 0.0
    robot = pose(2700.0, 0.0, 0.0)
    near_line = ball(290.0, 5.0)   # field (2990, 5): 10 mm before the goal line, next to the goal centre
    goal = load_settings().settings.field.opponent_goal_mm
    assert goal == (3000.0, 0.0)
    out = AlignmentBehaviour(s, goal).step(near_line, robot)
    ref = AlignmentBehaviour(s, goal).step_robot_frame(290.0, 5.0, goal[0] + s.aim_depth_mm - 2700.0, 0.0)
    assert out.ball == ref.ball and out.command == ref.command
    # the direction ball -> aim point stays defined (about straight ahead) instead of following 10 mm offsets
    assert abs(out.ball.phi) < math.radians(5.0)
