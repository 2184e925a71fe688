"""The GameController client over the in-memory datagram link (hal/datagrams.py), as a percept source and a report
observer (hal/gamecontroller_source.py), and against the scripted GameController on the other end."""

from __future__ import annotations

import pytest

from dribble.core import topics
from dribble.core.game_state import GameState, RobotStatusReport
from dribble.core.representations import BallPercept
from dribble.offline.fakes.fake_gamecontroller import FakeGameController, S, load_script
from dribble.offline.sim.match_settings import DEFAULT_MATCH_SCRIPT
from hal.datagrams import memory_link
from hal.gamecontroller import GameControllerClient
from hal.gamecontroller_protocol import decode_return
from hal.gamecontroller_source import GameControllerSource, MergedPercepts
from tests.support.gamecontroller import OUR_TEAM, PLAYER, control_bytes, loopback_settings


def test_memory_link_behaves_like_a_nonblocking_udp_pair():
    a, b = memory_link(("10.0.0.1", 3939), ("10.0.0.2", 3838), capacity=2)
    with pytest.raises(BlockingIOError):
        b.recvfrom(100)
    a.sendto(b"abcdef", ("ignored", 1))
    assert b.recvfrom(4) == (b"abcd", ("10.0.0.1", 3939))          # cut to the buffer, stamped with the source
    for d in (b"1", b"2", b"3"):
        a.sendto(d, ("x", 0))
    assert b.dropped == 1 and b.recv(10) == b"2" and b.recv(10) == b"3"   # bounded: the oldest was dropped
    b.close()
    with pytest.raises(ConnectionRefusedError):
        a.sendto(b"x", ("x", 0))


def test_client_on_the_link_polls_packets_and_sends_reports():
    gc_end, robot_end = memory_link(("127.0.0.1", 3939), ("127.0.0.1", 3838))
    source = GameControllerSource(GameControllerClient(loopback_settings(), transport=robot_end))
    assert source.poll(0) == ()
    gc_end.sendto(control_bytes(state=3), ("127.0.0.1", 3838))
    gc_end.sendto(b"RGme garbage", ("127.0.0.1", 3838))
    (state,) = source.poll(5 * S)
    assert state.state is GameState.PLAYING and state.t_ns == 5 * S and source.stats()["size"] == 1
    report = RobotStatusReport(t_ns=5 * S, fallen=True, x=1.0, y=2.0, theta=0.5, ball_age_s=None, ball_x=0.0,
                               ball_y=0.0)
    source(topics.MOTION_REQUEST, report)                               # other topics are not reports
    with pytest.raises(BlockingIOError):
        gc_end.recv(100)
    source(topics.GAME_REPORT, report)
    r = decode_return(gc_end.recv(100))
    assert (r.team_number, r.player_number, r.fallen, r.ball_age) == (OUR_TEAM, PLAYER, True, -1.0)
    merged = MergedPercepts((None, ListSource([BallPercept(t_ns=1, x=1.0, y=0.0, distance_std=1.0)]), source))
    gc_end.sendto(control_bytes(state=1), ("127.0.0.1", 3838))
    got = merged.poll(6 * S)
    assert [type(p).__name__ for p in got] == ["BallPercept", "GameControllerState"]   # camera first
    source.close()
    assert robot_end.closed


class ListSource:
    def __init__(self, percepts):
        self.percepts = percepts

    def poll(self, now_ns):
        return list(self.percepts)


def test_scripted_gamecontroller_to_the_client_in_simulated_time():
    """The fake GameController's packets reach the client through the link at 2 Hz of simulated time."""
    import dataclasses
    script = load_script(DEFAULT_MATCH_SCRIPT)
    cfg = dataclasses.replace(loopback_settings(), team_number=0, player_number=2)
    gc_end, robot_end = memory_link(("127.0.0.1", cfg.return_port), ("127.0.0.1", cfg.data_port))
    fake = FakeGameController(script, cfg, data_port=cfg.data_port, return_port=cfg.return_port, transport=gc_end)
    client = GameControllerClient(cfg, transport=robot_end)
    states = []
    for k in range(0, 1000):                                            # 10 s at 100 Hz
        t = k * 10_000_000
        fake.step(t)
        s = client.poll(t)
        if s is not None:
            states.append((t, s.state))
            client.report(t, RobotStatusReport(t_ns=t, fallen=False, x=0.0, y=0.0, theta=0.0, ball_age_s=None,
                                               ball_x=0.0, ball_y=0.0))
    assert len(states) == 20 and states[0] == (0, GameState.INITIAL)
    assert [s for _, s in states if _ >= 4 * S][0] is GameState.READY        # the script's READY at 4 s
    fake.step(10 * S)
    assert fake.stats.packets_sent == 21 and fake.stats.returns == 10     # reports at 1 Hz
