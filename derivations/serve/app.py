"""The practice page's ASGI app: preview and check answers, store every attempt, show them to the teacher.

Nothing but I/O runs on the event loop: parsing, MathML, variant builds and judging run in the thread pool or
in the answer checker's guarded workers. Checks and builds of a variant's questions share one gate: at most
``workers`` at a time and ``queue`` more waiting, beyond which the answer is 503 with Retry-After. Built
questions and settled verdicts are remembered (bounded, least recently used first out), so a class's repeats
cost no SymPy; a repeat of the same attempt within REPEAT_SECONDS is stored once. Rates (``rates.Rates``) are
per student and per client address; beyond them the answer is 429 with Retry-After.

Every request body is bounded (64 KiB: 413, and BODY_SECONDS to arrive: 408), is declared ``application/json``
(415: a form on another site cannot post without the browser asking first), must be a JSON object (400) with
the required string fields, each within its length and valid text (422); a ``working`` within the checker's
lines and their length (422, ``serve.working``). With a roster, ``/api/check`` needs
the student's ``code`` (401 otherwise) and stores the roster's name and variant. Teacher endpoints need
``Authorization: Bearer <token>`` (constant-time comparison; 401, and 429 after repeated failures).
"""

import asyncio
import contextlib
import functools
import hmac
import json
import os
import time
from dataclasses import fields

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.responses import HTMLResponse, JSONResponse, Response, StreamingResponse
from starlette.routing import Route

from ..answers import check, names, read
from ..answers import variant as variants
from ..answers.context import context
from ..answers.limits import LimitError
from ..answers.variant import CASE
from ..answers.working import SIZE
from ..sheet.variants import variant as variant_of
from . import export, page, teacher
from . import working as workings
from .admission import Gate, Questions, Remembered, Repeats
from .headers import SecurityHeaders
from .rates import CLASSROOM, Buckets, Rates
from .store import Attempts, Unwritable

MAX_BODY = 64 * 1024
BODY_SECONDS = 10
# characters of each field; the answer's parser has a shorter limit of its own, with a message
MOST = {"quantity": 100, "answer": 4096, "student": 100, "variant": 40, "code": 100, "working": SIZE}
REPEAT_SECONDS = 60
WORKINGS = 256  # checked workings remembered
CASE_ABOUT = "secant, tangent or miss: needs your variant, since the sheet's own ray has no numbers"
TOO_MANY = {"checks_per_student": "checks from this student", "checks_per_address": "checks from this address",
            "previews_per_student": "previews from this student", "previews_per_address": "previews from this address",
            "variants_per_address": "new variant ids from this address",
            "failures_per_address": "wrong tokens or codes from this address"}
STATIC = {"/page.js": (page.SCRIPT, "text/javascript"), "/page.css": (page.STYLE, "text/css"),
          "/teacher.js": (teacher.SCRIPT, "text/javascript"), "/teacher.css": (teacher.STYLE, "text/css")}


class Rejected(Exception):
    """A request refused with a status, a JSON message and any headers the status needs."""

    def __init__(self, status, message, headers=None):
        super().__init__(message)
        self.status, self.message, self.headers = status, message, headers


def create_app(db, token, *, workers=None, queue=64, remembered=4096, roster=None, rates=CLASSROOM,
               clock=time.monotonic):
    """The app storing attempts in the SQLite file ``db``; ``token`` opens the teacher's endpoints; ``roster`` is
    {code: roster.Student} or None (practice: names as typed, attempts unverified)."""
    if not isinstance(token, str) or len(token) < 8:
        raise ValueError("token: expected a teacher token of at least 8 characters")
    attempts = Attempts(db)
    workers = workers or 2 * (os.cpu_count() or 1)
    gate = Gate(workers, queue, busy=lambda n: Rejected(503, f"the checker is busy ({n} answers in line); try "
                                                             "again in a moment", {"Retry-After": "2"}))
    verdicts, repeats = Remembered(remembered), Repeats(REPEAT_SECONDS, remembered, clock)
    worked = Remembered(min(remembered, WORKINGS), settled=workings.settled)  # a working's JSON is up to 40 lines
    limits = _Limits(rates, clock)
    questions = Questions(gate, _question, remembered, fresh=lambda address: limits.allow("variants_per_address",
                                                                                           address))
    quantities = names() + [CASE]

    @functools.cache
    def practice_page():
        return page.html_page(_catalog(quantities), roster=roster is not None)

    async def index(request):
        return HTMLResponse(practice_page())

    async def static(request):
        text, kind = STATIC[request.url.path]
        return Response(text, media_type=f"{kind}; charset=utf-8")

    def student_of(request, body):
        """(name, variant, verified) of a check: the roster's, when there is one, else as the body claims."""
        variant, student = _field(body, "variant", required=False), _field(body, "student", required=False)
        code = _field(body, "code", required=False)
        if roster is None:
            return student, variant, False
        address = _address(request)
        limits.failing(address)
        found = roster.get(code)
        if found is None:
            if code:
                limits.failed(address)
            raise Rejected(401, "code: " + ("unknown; check the code your teacher gave you" if code else
                                            "this class needs the code your teacher gave you"))
        return found.name, found.variant if found.variant is not None else variant, True

    async def preview(request):  # the roster plays no part: a preview must not tell a known code from an unknown
        limits.allow("previews_per_address", _address(request))
        body = await _body(request)
        quantity, answer = _field(body, "quantity", quantities), _field(body, "answer")
        variant, student = _field(body, "variant", required=False), _field(body, "student", required=False)
        _field(body, "code", required=False)  # checked as every field is, and not used
        if student:
            limits.allow("previews_per_student", student)
        reason = await questions.ready(quantity, variant or None, _address(request))
        if reason is not None:
            return JSONResponse({"interpreted": None, "message": reason})
        try:
            shown, notes = await run_in_threadpool(read, quantity, answer, variant=variant or None)
        except (ValueError, LimitError) as error:  # ValueError: the parser's ParseError, or the variant's reason
            return JSONResponse({"interpreted": None, "message": str(error)})
        return JSONResponse({"interpreted": shown.to_json(), "notes": list(notes)})

    async def preview_working(request):  # as preview: the same rates, the variant built off the loop
        limits.allow("previews_per_address", _address(request))
        body = await _body(request)
        quantity, text = _field(body, "quantity", quantities), _working(body, required=True)
        variant, student = _field(body, "variant", required=False), _field(body, "student", required=False)
        _field(body, "code", required=False)
        if student:
            limits.allow("previews_per_student", student)
        reason = await questions.ready(quantity, variant or None, _address(request))
        if reason is not None:
            return JSONResponse({"lines": [], "message": reason})
        try:
            shown = await run_in_threadpool(workings.read, quantity, text, variant or None)
        except (ValueError, LimitError) as error:
            return JSONResponse({"lines": [], "message": str(error)})
        return JSONResponse({"lines": shown})

    async def check_answer(request):
        address = _address(request)
        limits.allow("checks_per_address", address)
        body = await _body(request)
        quantity, answer = _field(body, "quantity", quantities), _field(body, "answer")
        text = _working(body)
        student, variant, verified = student_of(request, body)
        extra = workings.cost(text)
        if extra:
            limits.allow("checks_per_address", address, extra)
        if student:
            limits.allow("checks_per_student", student, 1 + extra)
        reason = await questions.ready(quantity, variant or None, address)
        if reason is not None:  # a mistyped variant is the form's error, not an attempt
            raise Rejected(422, reason)
        options = {"variant": variant or None}
        verdict = await verdicts.get((quantity, answer, variant), lambda: _checked(gate, quantity, answer, options))
        lines, summary, digest = None, None, workings.digest(text)  # a digest keeps the memories' keys short
        if text:
            lines, summary = await worked.get((quantity, digest, variant), lambda: _checked_working(
                gate, quantity, text, variant or None))
        score = getattr(verdict, "score", None)  # Verdict.score, where the checker gives one
        result = {**verdict.to_json(), **({"score": score} if score is not None else {})}
        feedback = verdict.feedback + (" " + summary if summary else "")  # as grade writes it
        attempt = await repeats.get((student, variant, quantity, answer, verified, digest), lambda: run_in_threadpool(
            _stored, attempts, student=student, variant=variant, quantity=quantity, answer=answer,
            verdict=verdict.verdict, code=verdict.code, score=score, feedback=feedback, verified=verified,
            working=text or None))
        interpreted = verdict.interpreted.to_json() if verdict.interpreted is not None else None
        who = {"student": student, "variant": variant} if roster is not None else {}
        return JSONResponse({**result, "interpreted": interpreted, "attempt": attempt, **who,
                             **({"working": lines} if text else {})})

    def authorised(request):
        address = _address(request)
        limits.failing(address)
        if not _bearer_matches(request, token):
            if "authorization" in request.headers:
                limits.failed(address)
            raise Rejected(401, "this endpoint needs the header Authorization: Bearer <teacher token>",
                           {"WWW-Authenticate": "Bearer"})

    async def list_attempts(request):
        authorised(request)
        limit = _whole(request.query_params.get("limit", "200"), "limit", 10_000)
        before = request.query_params.get("before")
        before = None if before is None else _whole(before, "before", 2**62)
        quantity = request.query_params.get("quantity") or None
        if quantity is not None and quantity not in quantities:
            raise Rejected(422, f"quantity: unknown quantity {quantity[:60]!r}")
        rows = await run_in_threadpool(attempts.recent, limit, quantity, before)
        counts = await run_in_threadpool(attempts.counts)
        older = rows[-1]["id"] if len(rows) == limit else None
        return JSONResponse({"attempts": rows, "counts": counts, "older": older})

    async def attempts_csv(request):
        authorised(request)
        return StreamingResponse(export.lines(attempts.every()), media_type="text/csv; charset=utf-8",
                                 headers={"Content-Disposition": 'attachment; filename="attempts.csv"'})

    async def teacher_page(request):
        try:
            authorised(request)
        except Rejected as error:
            if error.status != 401:
                raise
            return HTMLResponse(teacher.sign_in(), status_code=401, headers=error.headers)
        before = request.query_params.get("before")
        before = None if before is None else _whole(before, "before", 2**62)
        rows = await run_in_threadpool(attempts.recent, teacher.PAGE, None, before)
        counts = await run_in_threadpool(attempts.counts)
        total = await run_in_threadpool(attempts.total)
        older = rows[-1]["id"] if len(rows) == teacher.PAGE else None
        return HTMLResponse(teacher.page(rows, counts, total, older=older, paged=before is not None))

    async def rejected(request, error):
        return JSONResponse({"error": error.message}, status_code=error.status, headers=error.headers)

    async def failed(request, error):  # the last line: a bug becomes a JSON 500, and the server keeps running
        return JSONResponse({"error": f"internal error: {type(error).__name__}"}, status_code=500)

    routes = [Route("/", index), *(Route(path, static) for path in STATIC),
              Route("/api/preview", preview, methods=["POST"]), Route("/api/check", check_answer, methods=["POST"]),
              Route("/api/preview-working", preview_working, methods=["POST"]),
              Route("/api/attempts", list_attempts), Route("/api/attempts.csv", attempts_csv),
              Route("/teacher", teacher_page)]

    @contextlib.asynccontextmanager
    async def lifespan(app):
        await run_in_threadpool(_warm, quantities)
        await run_in_threadpool(practice_page)
        yield
        attempts.close()

    app = Starlette(routes=routes, exception_handlers={Rejected: rejected, Exception: failed}, lifespan=lifespan)
    app.router.redirect_slashes = False  # a redirect would be built from the request's Host header
    return SecurityHeaders(app)


class _Limits:
    """The Rates as buckets; ``allow`` raises the 429 itself."""

    def __init__(self, rates, clock):
        self.buckets = {f.name: Buckets(getattr(rates, f.name), clock=clock) for f in fields(Rates)}

    def allow(self, name, key, cost=1):
        wait = self.buckets[name].take(key, cost)
        if wait:
            raise Rejected(429, f"too many {TOO_MANY[name]}; try again in {wait} s", {"Retry-After": str(wait)})

    def failing(self, address):
        """429 while the address has no failures left (even for the right token: guessing must stay slow)."""
        wait = self.buckets["failures_per_address"].wait(address)
        if wait:
            raise Rejected(429, f"too many {TOO_MANY['failures_per_address']}; try again in {wait} s",
                           {"Retry-After": str(wait)})

    def failed(self, address):
        self.buckets["failures_per_address"].take(address)


async def _checked(gate, quantity, answer, options):
    """The verdict from a guarded worker; a question the checker cannot pose (an unknown variant) is 422."""
    async with gate:
        try:
            return await run_in_threadpool(check, quantity, answer, **options)
        except ValueError as error:
            raise Rejected(422, str(error)) from None


async def _checked_working(gate, quantity, text, variant):
    """(JSON, summary) of a working from the guarded workers, one line after another in one of the gate's places."""
    async with gate:
        try:
            return await run_in_threadpool(workings.checked, quantity, text, variant)
        except ValueError as error:
            raise Rejected(422, str(error)) from None


def _stored(attempts, **attempt):
    """The new attempt's id; 503 when the database cannot take it (read-only, full, or removed)."""
    try:
        return attempts.add(**attempt)
    except Unwritable as error:
        raise Rejected(503, f"the attempt could not be saved (the attempts file {error}); tell your teacher",
                       {"Retry-After": "30"}) from None


def _question(quantity, variant):
    """Build (and cache, in answers.variant) the question of ``quantity`` in ``variant``: None, or why there is none."""
    try:
        variant_of(variant) if quantity == CASE else variants.question(quantity, variant)
    except ValueError as error:
        return str(error)
    return None


def _warm(quantities):
    """Build every question's context once at start, so the first student does not wait for it."""
    for quantity in quantities:
        if quantity != CASE:
            context(quantity)


def _catalog(quantities):
    """[(exercise, [(quantity, description)])] for the page's grouped select."""
    grouped = {}
    for quantity in quantities:
        described = CASE_ABOUT if quantity == CASE else context(quantity).describe().partition(": ")[2]
        grouped.setdefault(quantity.partition(".")[0], []).append((quantity, described))
    return list(grouped.items())


def _address(request):
    return request.client.host if request.client else "unknown"


async def _body(request):
    """The JSON object of a request, read to at most MAX_BODY bytes within BODY_SECONDS."""
    if request.headers.get("content-type", "").partition(";")[0].strip().lower() != "application/json":
        raise Rejected(415, "send the body as JSON, with the header Content-Type: application/json")
    declared = request.headers.get("content-length")
    if declared is not None and (not (declared.isascii() and declared.isdigit()) or int(declared) > MAX_BODY):
        raise Rejected(413, f"the request body is larger than {MAX_BODY} bytes")
    data = bytearray()
    try:
        async with asyncio.timeout(BODY_SECONDS):
            async for chunk in request.stream():
                data += chunk
                if len(data) > MAX_BODY:
                    raise Rejected(413, f"the request body is larger than {MAX_BODY} bytes")
    except TimeoutError:
        raise Rejected(408, f"the request body did not arrive within {BODY_SECONDS} s") from None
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
    """A string field of the body: 422 when a required one is missing, is not text (or not valid text: a lone
    surrogate), is longer than MOST allows, or is not among ``choices``."""
    value = body.get(name)
    if value is None:
        if required:
            raise Rejected(422, f"{name}: this field is required")
        return ""
    if not isinstance(value, str):
        raise Rejected(422, f"{name}: expected a string, got {type(value).__name__}")
    if len(value) > MOST[name]:
        raise Rejected(422, f"{name}: at most {MOST[name]} characters, got {len(value)}")
    try:
        value.encode("utf-8")
    except UnicodeEncodeError:
        raise Rejected(422, f"{name}: not valid text (a lone surrogate such as \\ud800)") from None
    if choices is not None and value not in choices:
        raise Rejected(422, f"{name}: unknown quantity {value[:60]!r}; one of {', '.join(choices)}")
    return value


def _working(body, *, required=False):
    """The body's ``working`` ("" when absent or blank): a string field within the checker's bounds, else 422."""
    text = _field(body, "working", required=required)
    reason = workings.bad(text)
    if reason is not None:
        raise Rejected(422, reason)
    return text if text.strip() else ""


def _bearer_matches(request, token):
    scheme, _, given = request.headers.get("authorization", "").partition(" ")
    return scheme.lower() == "bearer" and hmac.compare_digest(given.strip().encode(), token.encode())


def _whole(text, name, most):
    """A query parameter that must be a whole number from 1 to ``most`` (ASCII digits only: '²' is not 2)."""
    if not (text.isascii() and text.isdigit()) or not 1 <= int(text) <= most:
        raise Rejected(422, f"{name}: expected an integer from 1 to {most}, got {text[:20]!r}")
    return int(text)
