"""The LoLA backend end to end against `dribble fake-lola` in another process, including injected faults."""

from __future__ import annotations

import time

import pytest

from dribble.core.errors import BackendError, BackendTimeout
from dribble.core.nao_model import JOINT_INDEX, NUM_JOINTS, STAND_ANGLES, TOTAL_MASS_KG
from dribble.core.representations import JointRequest
from hal.lola_backend import LolaBackend
from tests.support.lola import FakeLolaProcess, lola_settings


def _drive(backend: LolaBackend, frames: int, angles=STAND_ANGLES, max_s: float = 15.0):
    """Read/write cycles until `frames` good frames were read; returns (good frames, error messages)."""
    good, errors = [], []
    t_end = time.monotonic() + max_s
    while len(good) < frames and time.monotonic() < t_end:
        try:
            good.append(backend.read(0.05))
        except BackendError as exc:
            errors.append(exc)
        backend.write(JointRequest(t_ns=0, angles=tuple(angles), stiffness=(0.6,) * NUM_JOINTS))
    return good, errors


@pytest.fixture
def sock(tmp_path):
    return tmp_path / "robocup"


def test_round_trip_300_frames_joints_follow_commands(sock):
    server = FakeLolaProcess(sock, frames=400)
    backend = LolaBackend(lola_settings(sock))
    backend.open("realtime")
    target = list(STAND_ANGLES)
    target[JOINT_INDEX["HeadYaw"]] = 0.5
    try:
        frames, errors = _drive(backend, 300, target)
    finally:
        backend.close()
    stats = server.stop()
    assert len(frames) == 300 and not errors
    assert [f.frame for f in frames] == list(range(300))
    last = frames[-1]
    assert last.joint_angles[JOINT_INDEX["HeadYaw"]] == pytest.approx(0.5, abs=1e-3)
    assert last.accelerometer[2] == pytest.approx(9810.0, rel=1e-3)       # LoLA -9.81 m/s^2, sign -1, x1000
    assert sum(last.fsr) == pytest.approx(TOTAL_MASS_KG * 9.81, rel=1e-3)   # the model's mass, kg -> N
    assert 0.0 <= last.battery_charge <= 1.0
    periods = [(b.t_ns - a.t_ns) * 1e-6 for a, b in zip(frames, frames[1:])]
    assert sorted(periods)[len(periods) // 2] == pytest.approx(12.0, abs=1.5)  # paced by the server at 83 Hz
    assert stats["replies"] >= 299 and stats["bad_replies"] == 0
    assert backend.stats().get("unanswered_writes", 0) == 0


@pytest.mark.parametrize("fault, kind", [("oversized", "bad_oversized"), ("truncated", "bad_truncated"),
                                         ("malformed", "bad_malformed"), ("garbage", "bad_malformed"),
                                         ("nan", "bad_nan")])
def test_bad_frame_is_counted_answered_safely_and_reported(sock, fault, kind):
    server = FakeLolaProcess(sock, frames=200, fault=fault, fault_after=30)
    backend = LolaBackend(lola_settings(sock))
    backend.open("realtime")
    try:
        frames, errors = _drive(backend, 100)
    finally:
        backend.close()
    served = server.stop()
    stats = backend.stats()
    assert len(frames) == 100                       # frames flow again after the bad one
    assert stats[kind] == 1 and stats["safe_replies"] == 1
    assert len(errors) == 1 and "answered with the loop's safe command" in str(errors[0])
    assert not isinstance(errors[0], BackendTimeout)
    assert served["faults_injected"] == 1 and served["bad_replies"] == 0
    assert stats.get("disconnects", 0) == 0


def test_the_bad_frame_is_answered_by_the_next_command_once(sock, monkeypatch):
    server = FakeLolaProcess(sock, frames=200, fault="nan", fault_after=30)
    backend = LolaBackend(lola_settings(sock))
    sent = []
    real_send = backend._send
    monkeypatch.setattr(backend, "_send", lambda p, s, e: (sent.append((list(p), list(s))), real_send(p, s, e)))
    backend.open("realtime")
    try:
        frames, errors = _drive(backend, 60)
    finally:
        backend.close()
    server.stop()
    assert len(errors) == 1
    # frames 0..29 answered, the 31st send answers the NaN frame with what the loop wrote (its guarded safe
    # command; here the driver's stand request), never the measured posture the backend read
    assert len(sent) == 60 + 1
    assert sent[30][0] == pytest.approx(list(STAND_ANGLES), abs=1e-6)
    assert sent[30][1] == pytest.approx([0.6] * NUM_JOINTS)


def test_disconnect_mid_frame_reconnects(sock):
    server = FakeLolaProcess(sock, frames=300, fault="disconnect-mid-frame", fault_after=30)
    backend = LolaBackend(lola_settings(sock))
    backend.open("realtime")
    try:
        frames, errors = _drive(backend, 100)
    finally:
        backend.close()
    served = server.stop()
    stats = backend.stats()
    assert len(frames) == 100
    assert stats["disconnects"] == 1 and stats["connects"] == 2 and served["connections"] == 2
    assert "connection lost" in str(errors[0]) and "mid-frame" in str(errors[0])
    assert any("reconnected" in e["reason"] for e in stats["events"])


def test_silent_server_times_out_then_reconnects(sock):
    server = FakeLolaProcess(sock, frames=300, fault="silent", fault_after=30, silent_ms=1500)
    backend = LolaBackend(lola_settings(sock, silence_reconnect_ms=500.0))
    backend.open("realtime")
    try:
        frames, errors = _drive(backend, 80)
    finally:
        backend.close()
    server.stop()
    stats = backend.stats()
    assert len(frames) == 80
    assert stats["timeouts"] >= 5 and any(isinstance(e, BackendTimeout) for e in errors)
    # dropped after 500 ms of silence (again while the server still sleeps), then served again
    assert stats["disconnects"] >= 1 and stats["connects"] == stats["disconnects"] + 1
    assert any("no data from LoLA" in e["reason"] for e in stats["events"])


def test_no_server_is_a_clear_error(sock):
    backend = LolaBackend(lola_settings(sock, connect_timeout_ms=100.0))
    with pytest.raises(BackendError, match="cannot connect to LoLA at .*robocup"):
        backend.open("realtime")
    with pytest.raises(BackendError, match="realtime"):
        backend.open("lockstep")
