"""The practice page's ASGI app: preview and check answers, store every attempt, show them to the teacher.

Every request body is bounded (64 KiB: 413), is declared ``application/json`` (415: a form on another site
cannot post without the browser asking first), must be a JSON object (400) with the required string fields
(422). Checks run in the answer checker's guarded workers, at most ``workers`` at a time, with at most
``queue`` more waiting; beyond that the answer is 503 with Retry-After. A class types the same answers
again and again: settled verdicts are remembered (the last ``remembered`` distinct answers), so a repeat
is answered without a worker; verdicts cut short by the time limit are not remembered. Teacher endpoints need
``Authorization: Bearer <token>`` (constant-time comparison; 401 otherwise).
"""

import asyncio
import contextlib
import functools
import hmac
import inspect
import json
import os
from collections import OrderedDict

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.responses import HTMLResponse, JSONResponse
from starlette.routing import Route

from ..answers import ParseError, check, names, read
from ..answers.context import context
from ..answers.limits import LimitError
from . import page, teacher
from .store import Attempts

MAX_BODY = 64 * 1024
TEXT_FIELD = 4096     # characters of one field; the answer's own limit is shorter and gives a parser message
RETRY_AFTER = "2"
CHECK_TAKES_VARIANT = "variant" in inspect.signature(check).parameters


class Rejected(Exception):
    """A request refused with a status and a JSON message."""

    def __init__(self, status, message):
        super().__init__(message)
        self.status, self.message = status, message


def create_app(db, token, *, workers=None, queue=64, remembered=4096):
    """The app storing attempts in the SQLite file ``db``; ``token`` opens the teacher's endpoints."""
    if not isinstance(token, str) or len(token) < 8:
        raise ValueError("token: expected a teacher token of at least 8 characters")
    attempts = Attempts(db)
    workers = workers or 2 * (os.cpu_count() or 1)
    gate, verdicts = _Gate(workers, queue), _Remembered(remembered)
    quantities = names()

    @functools.cache
    def practice_page():
        return page.html_page(_catalog(quantities))

    async def index(request):
        return HTMLResponse(practice_page())

    async def preview(request):
        body = await _body(request)
        quantity, answer = _field(body, "quantity", quantities), _field(body, "answer")
        for optional in ("variant", "student"):
            _field(body, optional, required=False)
        try:
            shown, notes = read(quantity, answer)
        except (ParseError, LimitError) as error:
            return JSONResponse({"interpreted": None, "message": str(error)})
        return JSONResponse({"interpreted": shown.to_json(), "notes": list(notes)})

    async def check_answer(request):
        body = await _body(request)
        quantity, answer = _field(body, "quantity", quantities), _field(body, "answer")
        variant, student = _field(body, "variant", required=False), _field(body, "student", required=False)
        options = {"variant": variant or None} if CHECK_TAKES_VARIANT else {}
        verdict = await verdicts.get((quantity, answer, variant), lambda: _checked(gate, quantity, answer, options))
        score = getattr(verdict, "score", None)  # Verdict.score, where the checker gives one
        result = {**verdict.to_json(), **({"score": score} if score is not None else {})}
        attempt = await run_in_threadpool(
            attempts.add, student=student, variant=variant, quantity=quantity, answer=answer,
            verdict=verdict.verdict, code=verdict.code, score=score, feedback=verdict.feedback)
        interpreted = verdict.interpreted.to_json() if verdict.interpreted is not None else None
        return JSONResponse({**result, "interpreted": interpreted, "attempt": attempt})

    async def list_attempts(request):
        _authorised(request, token)
        limit = _limit(request.query_params.get("limit", "200"))
        quantity = request.query_params.get("quantity") or None
        rows = await run_in_threadpool(attempts.recent, limit, quantity)
        counts = await run_in_threadpool(attempts.counts)
        return JSONResponse({"attempts": rows, "counts": counts})

    async def teacher_page(request):
        if not _bearer_matches(request, token):
            return HTMLResponse(teacher.sign_in(), status_code=401, headers={"WWW-Authenticate": "Bearer"})
        rows = await run_in_threadpool(attempts.recent, 200)
        counts = await run_in_threadpool(attempts.counts)
        total = await run_in_threadpool(attempts.total)
        return HTMLResponse(teacher.page(rows, counts, total))

    async def rejected(request, error):
        headers = {"Retry-After": RETRY_AFTER} if error.status == 503 else None
        if error.status == 401:
            headers = {"WWW-Authenticate": "Bearer"}
        return JSONResponse({"error": error.message}, status_code=error.status, headers=headers)

    async def failed(request, error):  # the last line: a bug becomes a JSON 500, and the server keeps running
        return JSONResponse({"error": f"internal error: {type(error).__name__}"}, status_code=500)

    routes = [Route("/", index), Route("/api/preview", preview, methods=["POST"]),
              Route("/api/check", check_answer, methods=["POST"]), Route("/api/attempts", list_attempts),
              Route("/teacher", teacher_page)]

    @contextlib.asynccontextmanager
    async def lifespan(app):
        await run_in_threadpool(_warm, quantities)
        await run_in_threadpool(practice_page)
        yield
        attempts.close()

    return Starlette(routes=routes, exception_handlers={Rejected: rejected, Exception: failed}, lifespan=lifespan)


class _Gate:
    """At most ``workers`` checks at once and ``queue`` waiting; a request beyond both is refused at once (503)."""

    def __init__(self, workers, queue):
        self.workers, self.bound = workers, workers + queue
        self.semaphore, self.admitted = None, 0

    async def __aenter__(self):
        if self.admitted >= self.bound:
            raise Rejected(503, f"the checker is busy ({self.admitted} answers in line); try again in a moment")
        self.semaphore = self.semaphore or asyncio.Semaphore(self.workers)
        self.admitted += 1
        try:
            await self.semaphore.acquire()
        except BaseException:
            self.admitted -= 1
            raise

    async def __aexit__(self, *exc):
        self.semaphore.release()
        self.admitted -= 1


async def _checked(gate, quantity, answer, options):
    """The verdict from a guarded worker; a question the checker cannot pose (an unknown variant) is 422."""
    async with gate:
        try:
            return await run_in_threadpool(check, quantity, answer, **options)
        except ValueError as error:
            raise Rejected(422, str(error)) from None


class _Remembered:
    """The verdicts of the last ``size`` distinct answers (those a rerun would give again: not time-limited);
    an answer already being checked is waited for, not checked twice."""

    def __init__(self, size):
        self.size, self.verdicts, self.running = size, OrderedDict(), {}

    async def get(self, key, compute):
        verdict = self.verdicts.get(key)
        if verdict is not None:
            self.verdicts.move_to_end(key)
            return verdict
        if key not in self.running:
            task = self.running[key] = asyncio.ensure_future(compute())
            task.add_done_callback(lambda done: self._settled(key, done))
        return await asyncio.shield(self.running[key])

    def _settled(self, key, task):
        self.running.pop(key, None)
        if task.cancelled() or task.exception() is not None:
            return
        verdict = task.result()
        if self.size and "time limit" not in verdict.method and "limit: seconds" not in verdict.method:
            self.verdicts[key] = verdict
            while len(self.verdicts) > self.size:
                self.verdicts.popitem(last=False)


def _warm(quantities):
    """Build every question's context once at start, so the first student does not wait for it."""
    for quantity in quantities:
        context(quantity)


def _catalog(quantities):
    """[(exercise, [(quantity, description)])] for the page's grouped select."""
    grouped = {}
    for quantity in quantities:
        described = context(quantity).describe().partition(": ")[2]
        grouped.setdefault(quantity.partition(".")[0], []).append((quantity, described))
    return list(grouped.items())


async def _body(request):
    """The JSON object of a request, read to at most MAX_BODY bytes."""
    if request.headers.get("content-type", "").partition(";")[0].strip().lower() != "application/json":
        raise Rejected(415, "send the body as JSON, with the header Content-Type: application/json")
    declared = request.headers.get("content-length")
    if declared is not None and (not declared.isdigit() or int(declared) > MAX_BODY):
        raise Rejected(413, f"the request body is larger than {MAX_BODY} bytes")
    data = bytearray()
    async for chunk in request.stream():
        data += chunk
        if len(data) > MAX_BODY:
            raise Rejected(413, f"the request body is larger than {MAX_BODY} bytes")
    try:
        body = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as error:
        raise Rejected(400, f"the body is not JSON: {str(error)[:100]}") from None
    except RecursionError:
        raise Rejected(400, "the body is not JSON this server reads: it nests too deeply") from None
    if not isinstance(body, dict):
        raise Rejected(400, f"the body must be a JSON object, got {type(body).__name__}")
    return body


def _field(body, name, choices=None, *, required=True):
    """A string field of the body: 422 when a required one is missing, is not text, or is not among ``choices``."""
    value = body.get(name)
    if value is None:
        if required:
            raise Rejected(422, f"{name}: this field is required")
        return ""
    if not isinstance(value, str):
        raise Rejected(422, f"{name}: expected a string, got {type(value).__name__}")
    if len(value) > TEXT_FIELD:
        raise Rejected(422, f"{name}: at most {TEXT_FIELD} characters, got {len(value)}")
    if choices is not None and value not in choices:
        raise Rejected(422, f"{name}: unknown quantity {value[:60]!r}; one of {', '.join(choices)}")
    return value


def _bearer_matches(request, token):
    scheme, _, given = request.headers.get("authorization", "").partition(" ")
    return scheme.lower() == "bearer" and hmac.compare_digest(given.strip().encode(), token.encode())


def _authorised(request, token):
    if not _bearer_matches(request, token):
        raise Rejected(401, "this endpoint needs the header Authorization: Bearer <teacher token>")


def _limit(text):
    if not text.isdigit() or not 1 <= int(text) <= 10_000:
        raise Rejected(422, f"limit: expected an integer from 1 to 10000, got {text[:20]!r}")
    return int(text)
