"""The teaching page's web server: a Starlette app around a :class:`TeachingSession`.

``GET /`` is the page (static files in the package), ``/ws`` its websocket. A ticker steps
the session at the chosen pace while it is not paused, and sends every connected page the
session's :meth:`~uwl.teach.session.TeachingSession.snapshot` after each step. The page
sends JSON messages::

    {"type": "click", "value": 1}      # reward the move just made (-1 penalises)
    {"type": "pause"} / {"type": "play"}
    {"type": "pace", "value": 4.0}     # steps per second, PACE_RANGE
    {"type": "new_start"}              # end the walk, start from a new point
    {"type": "satisfied"}              # end the session: statistics and figures

A message that is not one of these (not JSON, an unknown type, a value out of range), a
comment the session refuses, or more than ``FLOOD_LIMIT`` messages in a second is answered
``{"type": "error", "message": ...}`` and changes nothing. The flood's error also carries
``"clear_after_s"``: the page takes the warning down when that long has passed without
another, the rate being back under the limit by then.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import math
import time
from collections import deque
from collections.abc import AsyncIterator
from importlib import resources
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import FileResponse, JSONResponse, Response
from starlette.routing import Mount, Route, WebSocketRoute
from starlette.staticfiles import StaticFiles
from starlette.websockets import WebSocket, WebSocketDisconnect

from uwl.errors import UwlInputError
from uwl.teach.report import FIGURES, write_report
from uwl.teach.session import TeachingSession

PACE_RANGE = (0.25, 20.0)
"""The slowest and fastest pace, steps per second."""
FLOOD_LIMIT = 30
"""The most messages a page may send in one second; more are refused."""
FLOOD_WINDOW_S = 1.0
"""The window, in seconds, over which :data:`FLOOD_LIMIT` counts a page's messages."""
MESSAGE_LIMIT = 1000
"""The longest message accepted, in characters."""
STATIC = Path(str(resources.files("uwl.teach") / "static"))


class Live:
    """The session as the server runs it: pace, pause, the pages connected.

    Parameters
    ----------
    session
        The session taught.
    pace
        Steps per second, within :data:`PACE_RANGE`.
    """

    def __init__(self, session: TeachingSession, pace: float = 2.0):
        self.session = session
        self.pace = check_pace(pace)
        self.paused = True
        """The page opens paused: the person presses play when ready."""
        self.finished = False
        self.summary: dict[str, Any] | None = None
        self.clients: set[WebSocket] = set()
        if not session.open:
            session.begin_walk()

    def view(self) -> dict[str, Any]:
        """The snapshot the page draws, with the pace and the pause."""
        return {"type": "state", **self.session.snapshot(), "pace": self.pace,
                "paused": self.paused, "finished": self.finished}

    def hello(self) -> dict[str, Any]:
        """What a page needs once: the map, the region and the person."""
        plant = self.session.plant
        lo, hi = plant.bounds()
        return {"type": "hello", "map_low": plant.state_low.tolist(),
                "map_high": plant.state_high.tolist(), "region_low": lo.tolist(),
                "region_high": hi.tolist(), "plant": self.session.plant_kind,
                "scored": self.session.reference is not None, "pace_range": PACE_RANGE,
                "flood_limit": FLOOD_LIMIT}

    def step(self) -> None:
        """One step of the session; a walk that ends is followed by a new one."""
        if not self.session.tick():
            self.session.begin_walk()

    def handle(self, message: dict[str, Any]) -> dict[str, Any] | None:
        """Apply one checked message from a page.

        Parameters
        ----------
        message
            The parsed message.

        Returns
        -------
        dict or None
            A reply for the sender only (the comment's step), or ``None``.

        Raises
        ------
        UwlInputError
            On a message that is not one of the page's, or one the session refuses.
        """
        kind = message.get("type")
        if self.finished and kind != "hello":
            raise UwlInputError("the session is over: start uwl teach again (or --resume)")
        if kind == "click":
            step = self.session.click(message.get("value"))  # type: ignore[arg-type]
            return {"type": "ack", "step": step, "value": message["value"]}
        if kind == "pause":
            self.paused = True
        elif kind == "play":
            self.paused = False
        elif kind == "pace":
            self.pace = check_pace(message.get("value"))
        elif kind == "new_start":
            self.session.begin_walk()
        elif kind == "satisfied":
            self.paused, self.finished = True, True
            self.summary = write_report(self.session)
        else:
            raise UwlInputError(f"unknown message type {kind!r}: expected click, pause, play, "
                                f"pace, new_start or satisfied")
        return None

    async def broadcast(self, message: dict[str, Any]) -> None:
        """Send ``message`` to every page connected; a page gone is forgotten."""
        text = json.dumps(message)
        for ws in list(self.clients):
            try:
                await ws.send_text(text)
            except Exception:  # a closed socket raises its own kind; the page is gone
                self.clients.discard(ws)

    async def run(self) -> None:
        """Step at the pace while not paused, and tell the pages after each step."""
        while True:
            await asyncio.sleep(1.0 / self.pace)
            if self.paused or self.finished:
                continue
            try:
                self.step()
            except UwlInputError as exc:  # the plant refused a step: stop, and say why
                self.paused = True
                await self.broadcast({"type": "error", "message": f"paused: {exc}"})
            await self.broadcast(self.view())


def check_pace(value: object) -> float:
    """A pace in steps per second, checked.

    Parameters
    ----------
    value
        The pace asked for.

    Returns
    -------
    float
        The pace.

    Raises
    ------
    UwlInputError
        If it is not a number within :data:`PACE_RANGE`.
    """
    lo, hi = PACE_RANGE
    if (isinstance(value, bool) or not isinstance(value, int | float)
            or not math.isfinite(value) or not lo <= value <= hi):
        raise UwlInputError(f"pace {value!r}: expected steps per second in [{lo}, {hi}]")
    return float(value)


def parse_message(text: str) -> dict[str, Any]:
    """A page's message as a dict, or a clear error.

    Parameters
    ----------
    text
        The websocket text.

    Returns
    -------
    dict
        The parsed message.

    Raises
    ------
    UwlInputError
        If it is too long, not JSON or not a JSON object with a ``type``.
    """
    if len(text) > MESSAGE_LIMIT:
        raise UwlInputError(f"message of {len(text)} characters: at most {MESSAGE_LIMIT}")
    try:
        message = json.loads(text)
    except json.JSONDecodeError as exc:
        raise UwlInputError(f"message is not JSON ({exc.msg}): {text[:80]!r}") from None
    if not isinstance(message, dict) or not isinstance(message.get("type"), str):
        raise UwlInputError(f"message must be a JSON object with a 'type', got {text[:80]!r}")
    return message


def create_app(live: Live) -> Starlette:
    """The Starlette app serving the page and its websocket for ``live``.

    Parameters
    ----------
    live
        The session as the server runs it; ``app.state.live`` holds it.

    Returns
    -------
    Starlette
        The app; its lifespan runs the ticker.
    """

    @contextlib.asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        task = asyncio.create_task(live.run())
        try:
            yield
        finally:
            task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await task

    async def page(request: Request) -> Response:
        return FileResponse(STATIC / "index.html")

    async def figure(request: Request) -> Response:
        name = request.path_params["name"]
        path = live.session.folder / name
        if name not in FIGURES or not path.is_file():
            return JSONResponse({"error": f"no figure {name!r}"}, status_code=404)
        return FileResponse(path, headers={"Cache-Control": "no-store"})

    async def socket(ws: WebSocket) -> None:
        await ws.accept()
        live.clients.add(ws)
        recent: deque[float] = deque()
        await ws.send_text(json.dumps(live.hello()))
        await ws.send_text(json.dumps(live.view()))
        try:
            while True:
                text = await ws.receive_text()
                now = time.monotonic()
                recent.append(now)
                while recent and now - recent[0] > FLOOD_WINDOW_S:
                    recent.popleft()
                if len(recent) > FLOOD_LIMIT:
                    # the page clears the warning once a window has passed without one
                    await ws.send_text(json.dumps({
                        "type": "error", "clear_after_s": FLOOD_WINDOW_S,
                        "message": f"more than {FLOOD_LIMIT} messages in a second: this "
                                   f"one was ignored"}))
                    continue
                try:
                    reply = live.handle(parse_message(text))
                except UwlInputError as exc:
                    await ws.send_text(json.dumps({"type": "error", "message": str(exc)}))
                    continue
                if reply is not None:
                    await ws.send_text(json.dumps(reply))
                if live.summary is not None and reply is None and live.finished:
                    await live.broadcast({"type": "summary", **live.summary})
                await live.broadcast(live.view())
        except WebSocketDisconnect:
            pass
        finally:
            live.clients.discard(ws)

    app = Starlette(routes=[Route("/", page), Route("/figures/{name}", figure),
                            WebSocketRoute("/ws", socket),
                            Mount("/static", StaticFiles(directory=STATIC), name="static")],
                    lifespan=lifespan)
    app.state.live = live
    return app
