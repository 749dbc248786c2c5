"""A scriptable, stdlib-only fake of the Anthropic Messages API for tests (127.0.0.1 only).

Usage::

    with fake_anthropic(Reply('{"tasks": ["a"]}'), ErrorReply(429, headers={"retry-after": "0.05"})) as server:
        client = anthropic.Anthropic(base_url=server.base_url, api_key="test")
        ...
        server.requests[0].body["messages"]

Each ``POST /v1/messages`` consumes the next scripted behaviour (``default`` once the queue is empty) and
is recorded as a :class:`RecordedRequest` (headers lower-cased, JSON body parsed). The handler speaks
HTTP/1.1 with Content-Length and disables Nagle's algorithm (else every keep-alive call costs ~44 ms).
"""

from __future__ import annotations

import json
import threading
from collections import deque
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

__all__ = [
    "HELLO_WORLD",
    "TRUNCATED_JSON",
    "Behaviour",
    "Delay",
    "ErrorReply",
    "FakeAnthropicServer",
    "RawReply",
    "RecordedRequest",
    "Reply",
    "fake_anthropic",
]


@dataclass(frozen=True)
class Reply:
    """A 200 Messages API response whose single text block is ``text``."""

    text: str
    stop_reason: str = "end_turn"


@dataclass(frozen=True)
class ErrorReply:
    """An error status with an Anthropic-style error body (or ``raw_body`` verbatim)."""

    status: int
    error_type: str = "api_error"
    message: str = "fake server error"
    headers: Mapping[str, str] = field(default_factory=dict)
    raw_body: str | None = None


@dataclass(frozen=True)
class RawReply:
    """Exactly these body bytes, with this status and content type."""

    body: bytes
    status: int = 200
    content_type: str = "application/json"


@dataclass(frozen=True)
class Delay:
    """Wait ``seconds`` (to trigger client timeouts), then behave like ``then``."""

    seconds: float
    then: Behaviour


Behaviour = Reply | ErrorReply | RawReply | Delay

TRUNCATED_JSON = RawReply(b'{"id": "msg_truncated", "type": "message", "role": "assistant", "content": [{"ty')
"""A 200 response whose JSON body is cut off: the SDK raises a raw ``json.JSONDecodeError``."""
HELLO_WORLD = RawReply(b'{"hello":"world"}')
"""A 200 response that is valid JSON but not a message: the SDK returns a Message with ``content=None``."""


@dataclass(frozen=True)
class RecordedRequest:
    """One request the fake server received."""

    method: str
    path: str
    headers: dict[str, str]
    body: Any

    @property
    def messages(self) -> list[dict[str, Any]]:
        """The ``messages`` array of a Messages API request body."""
        return list(self.body.get("messages", [])) if isinstance(self.body, dict) else []


class FakeAnthropicServer:
    """The fake server; prefer the :func:`fake_anthropic` context manager."""

    def __init__(self, behaviours: tuple[Behaviour, ...] = (), default: Behaviour | None = None) -> None:
        self._queue: deque[Behaviour] = deque(behaviours)
        self.default: Behaviour = default or ErrorReply(
            500, message="fake server: no scripted behaviour left"
        )
        self.requests: list[RecordedRequest] = []
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._count = 0
        self._httpd = ThreadingHTTPServer(("127.0.0.1", 0), _make_handler(self))
        self._httpd.daemon_threads = True
        self._httpd.handle_error = lambda request, client_address: None  # type: ignore[method-assign]
        self._thread = threading.Thread(
            target=self._httpd.serve_forever,
            kwargs={"poll_interval": 0.02},
            name="fake-anthropic",
            daemon=True,
        )

    @property
    def base_url(self) -> str:
        """``http://127.0.0.1:<port>``, to pass as the client's ``base_url``."""
        host, port = self._httpd.server_address[:2]
        return f"http://{host}:{port}"

    def push(self, *behaviours: Behaviour) -> None:
        """Append behaviours to the script."""
        with self._lock:
            self._queue.extend(behaviours)

    @property
    def remaining(self) -> int:
        """Scripted behaviours not yet consumed."""
        with self._lock:
            return len(self._queue)

    def start(self) -> FakeAnthropicServer:
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        self._httpd.shutdown()
        self._httpd.server_close()
        self._thread.join(timeout=2)

    def _next(self, request: RecordedRequest) -> tuple[int, Behaviour]:
        with self._lock:
            self.requests.append(request)
            self._count += 1
            return self._count, (self._queue.popleft() if self._queue else self.default)


@contextmanager
def fake_anthropic(*behaviours: Behaviour, default: Behaviour | None = None) -> Iterator[FakeAnthropicServer]:
    """A running fake server scripted with ``behaviours``; stopped on exit."""
    server = FakeAnthropicServer(behaviours, default).start()
    try:
        yield server
    finally:
        server.stop()


def _message_body(number: int, model: str, reply: Reply) -> dict[str, Any]:
    return {
        "id": f"msg_fake_{number:04d}",
        "type": "message",
        "role": "assistant",
        "model": model,
        "content": [{"type": "text", "text": reply.text}],
        "stop_reason": reply.stop_reason,
        "stop_sequence": None,
        "usage": {"input_tokens": 10, "output_tokens": max(1, len(reply.text) // 4)},
    }


def _make_handler(server: FakeAnthropicServer) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"
        disable_nagle_algorithm = True

        def log_message(self, format: str, *args: Any) -> None:
            return

        def do_POST(self) -> None:
            length = int(self.headers.get("Content-Length") or 0)
            raw = self.rfile.read(length) if length else b""
            try:
                body: Any = json.loads(raw) if raw else None
            except ValueError:
                body = raw.decode("utf-8", "replace")
            request = RecordedRequest(
                "POST", self.path, {k.lower(): v for k, v in self.headers.items()}, body
            )
            number, behaviour = server._next(request)
            model = body.get("model", "claude-test") if isinstance(body, dict) else "claude-test"
            try:
                self._behave(number, model, behaviour)
            except (BrokenPipeError, ConnectionResetError):  # the client gave up (timeout)
                self.close_connection = True

        def _behave(self, number: int, model: str, behaviour: Behaviour) -> None:
            while isinstance(behaviour, Delay):
                if server._stop.wait(behaviour.seconds):
                    self.close_connection = True
                    return
                behaviour = behaviour.then
            headers = {"request-id": f"req_fake_{number:04d}"}
            if isinstance(behaviour, Reply):
                self._send(200, json.dumps(_message_body(number, model, behaviour)).encode(), headers)
            elif isinstance(behaviour, ErrorReply):
                payload = behaviour.raw_body
                if payload is None:
                    error = {"type": behaviour.error_type, "message": behaviour.message}
                    payload = json.dumps({"type": "error", "error": error})
                ctype = "application/json" if behaviour.raw_body is None else "text/html"
                self._send(behaviour.status, payload.encode(), {**headers, **behaviour.headers}, ctype)
            else:
                self._send(behaviour.status, behaviour.body, headers, behaviour.content_type)

        def _send(
            self, status: int, payload: bytes, headers: Mapping[str, str], ctype: str = "application/json"
        ) -> None:
            self.send_response(status)
            self.send_header("Content-Type", ctype)
            self.send_header("Content-Length", str(len(payload)))
            for name, value in headers.items():
                self.send_header(name, value)
            self.end_headers()
            self.wfile.write(payload)
            self.wfile.flush()

    return Handler
