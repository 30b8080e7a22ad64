"""Run the teaching page's server: in the foreground for ``uwl teach``, or in a thread.

The server binds to 127.0.0.1 only: the page steers a learner and writes files, so it is
not offered to the network.
"""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

import uvicorn

from uwl.teach.app import Live, create_app
from uwl.teach.session import TeachingSession

HOST = "127.0.0.1"


def _bound(port: int) -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind((HOST, port))
    return sock


def _server(live: Live) -> uvicorn.Server:
    config = uvicorn.Config(create_app(live), log_level="warning", ws="websockets-sansio",
                            lifespan="on")
    return uvicorn.Server(config)


def serve(session: TeachingSession, port: int = 8765, pace: float = 2.0) -> int:
    """Serve the page for ``session`` until interrupted; print the address to open.

    Parameters
    ----------
    session
        The session taught.
    port
        The port on 127.0.0.1; 0 takes any free one.
    pace
        Steps per second to begin with.

    Returns
    -------
    int
        The exit code, 0.
    """
    live = Live(session, pace)
    sock = _bound(port)
    print(f"uwl teach: open http://{HOST}:{sock.getsockname()[1]}/ in a browser "
          f"(Ctrl-C ends; the session is in {session.folder})", flush=True)
    _server(live).run(sockets=[sock])
    session.end_walk()
    return 0


@contextmanager
def running(live: Live, timeout: float = 10.0) -> Iterator[str]:
    """Serve ``live`` on a free port in a thread; shut it down on leaving.

    Parameters
    ----------
    live
        The session as the server runs it.
    timeout
        Seconds to wait for the server to start and to stop.

    Yields
    ------
    str
        The page's address.
    """
    sock = _bound(0)
    server = _server(live)
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + timeout
    while not server.started:
        if not thread.is_alive() or time.monotonic() > deadline:
            raise RuntimeError("the teaching server did not start")
        time.sleep(0.02)
    try:
        yield f"http://{HOST}:{sock.getsockname()[1]}/"
    finally:
        server.should_exit = True
        thread.join(timeout)
        sock.close()
