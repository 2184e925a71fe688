"""Representations round-trip exactly through JSON and validate against their own JSON Schemas."""

import json
import math

import jsonschema
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dribble.core.errors import RepresentationError
from dribble.core.game_state import (
    CompetitionPhase,
    CompetitionType,
    GameControllerState,
    GamePhase,
    GameState,
    KickingTeam,
    MatchAction,
    MatchState,
    Penalty,
    RefereeEvent,
    RefereeEventKind,
    RobotStatusReport,
    SetPlay,
)
from dribble.core.representations import (
    ALL_REPRESENTATIONS,
    BallModel,
    BallPercept,
    BehaviourMode,
    BehaviourState,
    CognitionInput,
    EpisodeSummary,
    Foot,
    GroundTruth,
    JointRequest,
    LoopTiming,
    MotionMode,
    MotionRequest,
    Odometry,
    RobotPose,
    SafetyEvent,
    SensorFrame,
)

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
t_ns = st.integers(min_value=0, max_value=2**62)


def joints(n=25):
    return st.tuples(*([finite] * n))


sensor_frames = st.builds(
    SensorFrame, t_ns=t_ns, frame=st.integers(0, 2**40), joint_angles=joints(), joint_currents=joints(),
    joint_temperatures=joints(), gyroscope=joints(3), accelerometer=joints(3), torso_angles=joints(2),
    fsr=joints(8), battery_charge=st.floats(0.0, 1.0))
behaviour_states = st.builds(
    BehaviourState, t_ns=t_ns, mode=st.sampled_from(BehaviourMode), rho=finite, gamma=finite, phi=finite,
    alpha=finite, psi=finite, selected_foot=st.sampled_from(Foot), virtual_ball=joints(2),
    rl_state=st.integers(-1, 1000), rl_action=st.integers(-1, 100))
motion_requests = st.builds(MotionRequest, t_ns=t_ns, mode=st.sampled_from(MotionMode), vx=finite, vy=finite,
                            vtheta=finite, head_yaw=finite, head_pitch=finite)


def examples():
    z = (0.0,) * 25
    return [
        SensorFrame(t_ns=1, frame=2, joint_angles=z, joint_currents=z, joint_temperatures=z, gyroscope=(0.1, 0, 0),
                    accelerometer=(0, 0, 9806.65), torso_angles=(0.0, 0.0), fsr=(1.0,) * 8, battery_charge=0.5),
        JointRequest(t_ns=3, angles=z, stiffness=(1.0,) * 25),
        MotionRequest(t_ns=4, mode=MotionMode.WALK, vx=100.0, vy=-40.0, vtheta=0.7, head_yaw=0.1, head_pitch=0.2),
        Odometry(t_ns=5, x=1.5, y=-2.25, theta=math.pi),
        BallPercept(t_ns=6, x=300.0, y=12.5, distance_std=15.0),
        RobotPose(t_ns=7, x=-300.0, y=0.0, theta=0.1, std_xy=20.0, std_theta=0.05),
        BallModel(t_ns=8, x=1.0, y=2.0, vx=3.0, vy=4.0, position_std=5.0, last_seen_ns=7, valid=True),
        BehaviourState(t_ns=9, mode=BehaviourMode.PUSH, rho=120.0, gamma=0.1, phi=-0.2, alpha=0.0, psi=3000.0,
                       selected_foot=Foot.RIGHT, virtual_ball=(100.0, -50.0), rl_state=2, rl_action=1),
        SafetyEvent(t_ns=10, source="watchdog", reason="cognition silent"),
        LoopTiming(t_ns=11, frame=3, compute_us=12.5, period_us=10000.0, deadline_miss=False),
        GroundTruth(t_ns=12, robot_x=1.0, robot_y=2.0, robot_theta=0.3, ball_x=4.0, ball_y=5.0, ball_vx=0.0,
                    ball_vy=0.0, torso_tilt=0.01),
        EpisodeSummary(t_ns=13, episode=0, scene="paper_6x4", outcome="success", success=True, time_s=31.5,
                       faults_pct=12.5, final_psi=150.0),
        CognitionInput(t_ns=14, frame=2, sensor_t_ns=None, odometry_t_ns=13, percepts=1),
        GameControllerState(
            t_ns=15, packet_number=42, state=GameState.PLAYING, phase=GamePhase.NORMAL, set_play=SetPlay.KICK_IN,
            kicking_team=KickingTeam.THEIRS, first_half=True, half_remaining_s=-7, secondary_time_s=21,
            penalty=Penalty.NONE, penalty_remaining_s=0, our_team_number=5, their_team_number=70, our_score=1,
            their_score=2, our_goalkeeper=1, players_per_team=7, competition_phase=CompetitionPhase.PLAYOFF,
            competition_type=CompetitionType.NORMAL, our_message_budget=987),
        RobotStatusReport(t_ns=16, fallen=False, x=-3000.0, y=12.5, theta=-3.0, ball_age_s=None, ball_x=0.0,
                          ball_y=0.0),
        MatchState(t_ns=17, connected=True, state=GameState.PLAYING, set_play=SetPlay.NONE,
                   kicking_team=KickingTeam.THEIRS, penalty=Penalty.NONE, action=MatchAction.KEEP_AWAY,
                   ball_free=False, our_score=1, their_score=0, packet_number=7, packet_t_ns=16),
        RefereeEvent(t_ns=18, kind=RefereeEventKind.KICK_IN, detail="kick-in for team 70", x=1200.0, y=3000.0),
    ]


def test_every_representation_has_an_example():
    assert {type(e) for e in examples()} == set(ALL_REPRESENTATIONS)


@pytest.mark.parametrize("rep", examples(), ids=lambda r: type(r).__name__)
def test_round_trip_and_schema(rep):
    schema = type(rep).json_schema()
    jsonschema.Draft7Validator.check_schema(schema)
    text = rep.to_json()
    jsonschema.validate(json.loads(text), schema)
    back = type(rep).from_json(text)
    assert back == rep
    assert back.to_json() == text


@settings(max_examples=60, deadline=None)
@given(st.one_of(sensor_frames, behaviour_states, motion_requests))
def test_round_trip_is_bit_exact_for_any_finite_values(rep):
    back = type(rep).from_json(rep.to_json())
    assert back == rep
    for a, b in zip(json.loads(rep.to_json()).values(), json.loads(back.to_json()).values()):
        assert a == b


def test_schema_rejects_what_from_json_rejects():
    good = json.loads(examples()[2].to_json())
    schema = MotionRequest.json_schema()
    for bad in ({**good, "vx": "fast"}, {**good, "extra": 1}, {k: v for k, v in good.items() if k != "vy"},
                {**good, "mode": "run"}):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(bad, schema)
        with pytest.raises(RepresentationError):
            MotionRequest.from_json_dict(bad)


def test_wrong_array_length_is_named():
    d = json.loads(examples()[1].to_json())
    d["angles"] = d["angles"][:24]
    with pytest.raises(RepresentationError, match=r"JointRequest.angles: expected an array of 25 numbers"):
        JointRequest.from_json_dict(d)


def test_nan_has_no_json_form():
    r = MotionRequest(t_ns=0, mode=MotionMode.WALK, vx=float("nan"), vy=0.0, vtheta=0.0)
    with pytest.raises(RepresentationError, match="non-finite"):
        r.to_json()
    with pytest.raises(RepresentationError, match="not valid JSON|finite"):
        MotionRequest.from_json('{"t_ns": 0, "mode": "walk", "vx": NaN, "vy": 0, "vtheta": 0,'
                                ' "head_yaw": 0, "head_pitch": 0}')


def test_representations_are_immutable():
    r = examples()[2]
    with pytest.raises(Exception):
        r.vx = 3.0  # type: ignore[misc]


def test_non_finite_fields_names_each_bad_field_and_passes_huge_finite_values():
    import dataclasses
    good = examples()[0]
    assert good.non_finite_fields() == []
    bad = dataclasses.replace(good, fsr=(1.0,) * 7 + (float("inf"),), battery_charge=float("nan"))
    assert bad.non_finite_fields() == ["fsr", "battery_charge"]
    huge = dataclasses.replace(good, joint_currents=(1e308,) * 25)   # the sums overflow; the values are finite
    assert huge.non_finite_fields() == []
