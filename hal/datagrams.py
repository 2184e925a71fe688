"""An in-memory datagram link: two endpoints that behave like non-blocking UDP sockets towards each other, with no
network and no clock.

The GameController client (hal/gamecontroller.py) and the scripted GameController
(dribble/offline/fakes/fake_gamecontroller.py) take a socket-like transport; in a lockstep simulation both get one
end of a `memory_link`, so real encoded packets go through the real client code path in simulated time (no
wall-clock UDP in lockstep). The endpoint implements the few socket methods they use: `recvfrom` (raises
BlockingIOError when nothing is waiting; a longer datagram is cut to the buffer size, as UDP does), `recv`,
`sendto` (the address is ignored: the datagram goes to the peer, stamped with this end's address),
`getsockname`, `setblocking` and `close`. Each inbox is bounded like a socket's receive buffer: when it is full the
oldest datagram is dropped (and counted).
"""

from __future__ import annotations

from collections import deque
from typing import Optional


class MemoryEndpoint:
    def __init__(self, address: tuple[str, int], capacity: int) -> None:
        self.address = address
        self.peer: Optional["MemoryEndpoint"] = None
        self._inbox: deque[tuple[bytes, tuple[str, int]]] = deque()
        self._capacity = capacity
        self.dropped = 0
        self.closed = False

    def recvfrom(self, bufsize: int) -> tuple[bytes, tuple[str, int]]:
        if self.closed:
            raise OSError("endpoint closed")
        if not self._inbox:
            raise BlockingIOError("no datagram waiting")
        data, source = self._inbox.popleft()
        return data[:bufsize], source

    def recv(self, bufsize: int) -> bytes:
        return self.recvfrom(bufsize)[0]

    def sendto(self, data: bytes, address: tuple[str, int]) -> int:
        if self.closed:
            raise OSError("endpoint closed")
        peer = self.peer
        if peer is None or peer.closed:
            raise ConnectionRefusedError("no peer listening")
        if len(peer._inbox) >= peer._capacity:
            peer._inbox.popleft()
            peer.dropped += 1
        peer._inbox.append((bytes(data), self.address))
        return len(data)

    def getsockname(self) -> tuple[str, int]:
        return self.address

    def setblocking(self, flag: bool) -> None:
        if flag:
            raise ValueError("a memory endpoint is always non-blocking")

    def close(self) -> None:
        self.closed = True
        self._inbox.clear()


def memory_link(a: tuple[str, int], b: tuple[str, int], capacity: int = 64) -> tuple[MemoryEndpoint, MemoryEndpoint]:
    """Two connected endpoints with the addresses `a` and `b` (what the other end sees as the source)."""
    ea, eb = MemoryEndpoint(a, capacity), MemoryEndpoint(b, capacity)
    ea.peer, eb.peer = eb, ea
    return ea, eb
