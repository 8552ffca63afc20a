"""``incapability study serve FOLDER``: the study's page, and its answers
received, over HTTP.

The server answers on 127.0.0.1 unless ``host`` says otherwise (exposing
it is the researcher's explicit choice, e.g. behind a reverse proxy with
TLS for Prolific). It serves:

- ``GET /`` (and ``/index.html``): the page of ``FOLDER/study.json``, made
  on the fly with ``post_url = "submit"`` and the ``completion_url``
  (Prolific's "complete" link), so the static ``index.html`` in the folder
  stays the ``file://`` export;
- ``GET /<path>``: a file under FOLDER (videos), never outside it, never
  the answers folder;
- ``POST /submit``: one participant's CSV (``text/plain``). It is refused
  with 411 without a length, 413 when larger than ``max_body`` bytes, 400
  when it is not a valid answers file for this study (``Validate``), 409
  when that participant's file already exists; nothing is written then.
  A valid one is written to ``answers/<pid>.csv`` atomically and never
  over another file (a temporary file hard-linked into place, which fails
  if the name exists), and answered with 201.
"""

import dataclasses as dc
import http.server
import json
import logging
import mimetypes
import os
import re
import tempfile
import threading
from pathlib import Path
from urllib.parse import unquote, urlsplit

from incapability.diagrams.studies import assignment
from incapability.diagrams.studies.analysis import DecodeResponses
from incapability.diagrams.studies.questionnaire import (
    LoadStudy,
    PageHtml,
    Study,
    StudyAssignment,
)
from incapability.models import InputError

_LOG = logging.getLogger(__name__)
# The largest POST body accepted, bytes (one participant is ~20 KB).
MAX_BODY = 1 << 20
# A meta value (Prolific's ids, the start time): short, no path separators.
_META = re.compile(r"^[A-Za-z0-9_.:+-]{0,64}$")


@dc.dataclass
class ServeOptions:
    """Where and how ``study serve`` listens."""

    # Address to listen on: loopback unless exposed on purpose.
    host: str = "127.0.0.1"
    # TCP port (0: any free port).
    port: int = 8000
    # Folder of the answers files (default FOLDER/answers).
    answers: Path | None = None
    # Where the end page sends the participant after the answers arrived.
    completion_url: str | None = None
    # The largest POST body accepted, bytes.
    max_body: int = MAX_BODY


def Validate(study: Study, data: bytes) -> tuple[str, bytes]:
    """The participant id of a submission that is a complete, consistent
    answers file of ``study``, with its bytes; else ``InputError``."""
    import csv
    import io

    blocks = DecodeResponses(data, where="submission")
    text = data.decode("utf-8-sig")
    pids = set()
    for row in csv.DictReader(io.StringIO(text, newline="")):
        pids.add(row["pid"])
        if row["question"] == "meta":
            if row["item"] not in (
                "started",
                "prolific_pid",
                "study_id",
                "session_id",
            ):
                raise InputError(f"submission: unknown meta {row['item']!r}")
            if not _META.match(row["value"]) or ".." in row["value"]:
                raise InputError(
                    f"submission: meta {row['item']!r}: not an id or a time"
                )
    if len(pids) != 1:
        raise InputError(
            f"submission: expected one participant id, got {len(pids)}"
        )
    pid = assignment.CheckPid(pids.pop())
    expected = {b.task: b for b in StudyAssignment(study, pid).blocks}
    got = {task: b for (_, task), b in blocks.items()}
    if set(got) != set(expected):
        raise InputError(
            f"submission: participant {pid} answered tasks "
            f"{sorted(got)}, expected {sorted(expected)}"
        )
    for task, b in got.items():
        want = expected[task]
        if b.condition != want.condition:
            raise InputError(
                f"submission: participant {pid} task {task!r}: condition "
                f"{b.condition!r}, but the study assigns {want.condition!r}"
            )
        q = study.questions[task]
        for question, n in (
            ("goal", len(q["goals"])),
            ("cause", len(q["causes"])),
        ):
            ranks = sorted(
                v for (k, _), v in b.values.items() if k == f"{question}_rank"
            )
            items = {i for (k, i) in b.values if k.startswith(question)}
            if ranks != list(range(1, n + 1)) or not items <= set(range(n)):
                raise InputError(
                    f"submission: participant {pid} task {task!r}: the "
                    f"{question} ranking is not a ranking of {n} statements"
                )
        for c, i in b.perception:
            if c not in study.conditions or not 0 <= i < len(q["perception"]):
                raise InputError(
                    f"submission: participant {pid} task {task!r}: no "
                    f"perception item {i} of {c!r}"
                )
        if set(b.watched) != set(want.rated_conditions):
            raise InputError(
                f"submission: participant {pid} task {task!r}: not every "
                "video was played to its end"
            )
    return pid, data


def _WriteNew(folder: Path, name: str, data: bytes) -> Path:
    """Writes ``folder/name`` atomically, failing with FileExistsError if
    it exists (a hard link never replaces a file)."""
    folder.mkdir(parents=True, exist_ok=True)
    final = folder / name
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".incoming-", suffix=".csv")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.link(tmp, final)
    finally:
        os.unlink(tmp)
    return final


class _StudyHandler(http.server.BaseHTTPRequestHandler):
    """The study's requests (module doc). MakeServer makes a subclass per
    server that sets the class attributes below."""

    server_version = "incapability-study"
    # The study's folder and the answers' folder (resolved), the page's
    # bytes, the study, the options, and the lock of the answers' folder.
    folder: Path
    answers: Path
    page: bytes
    study: object
    options: ServeOptions
    lock: threading.Lock

    def log_message(self, fmt, *args):
        _LOG.info("%s %s", self.address_string(), fmt % args)

    def _Reply(self, code: int, body: bytes, kind="text/plain"):
        self.send_response(code)
        self.send_header("Content-Type", f"{kind}; charset=utf-8")
        self.send_header("Content-Length", str(len(body)))
        self.send_header("X-Content-Type-Options", "nosniff")
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _Refuse(self, code: int, message: str):
        _LOG.warning("refused (%d): %s", code, message)
        self.close_connection = True
        self._Reply(
            code,
            json.dumps({"error": message}).encode(),
            "application/json",
        )

    def do_GET(self):  # noqa: N802 (http.server's name)
        path = unquote(urlsplit(self.path).path)
        if path in ("/", "/index.html"):
            return self._Reply(200, self.page, "text/html")
        target = (self.folder / path.lstrip("/")).resolve()
        inside = target.is_relative_to(self.folder) and not (
            target.is_relative_to(self.answers)
        )
        if not inside or not target.is_file() or target.name == "study.json":
            return self._Reply(404, b"not found\n")
        kind = (
            mimetypes.guess_type(target.name)[0] or "application/octet-stream"
        )
        data = target.read_bytes()
        self.send_response(200)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(data)

    do_HEAD = do_GET  # noqa: N815

    def do_POST(self):  # noqa: N802 (http.server's name)
        if urlsplit(self.path).path != "/submit":
            return self._Refuse(404, "POST only to /submit")
        length = self.headers.get("Content-Length")
        if length is None or not length.isdigit():
            return self._Refuse(411, "a Content-Length is required")
        max_body = self.options.max_body
        if int(length) > max_body:
            return self._Refuse(413, f"more than {max_body} bytes")
        data = self.rfile.read(int(length))
        try:
            pid, data = Validate(self.study, data)
        except InputError as e:
            return self._Refuse(400, str(e))
        with self.lock:
            try:
                path = _WriteNew(self.answers, f"{pid}.csv", data)
            except FileExistsError:
                return self._Refuse(
                    409, f"participant {pid} has already submitted"
                )
        _LOG.info("stored %s", path)
        self._Reply(
            201, json.dumps({"stored": pid}).encode(), "application/json"
        )


def MakeServer(folder, options: ServeOptions | None = None):
    """A ``ThreadingHTTPServer`` serving the study in ``folder`` (module
    doc); call ``serve_forever``. ``server.server_address`` is where it
    listens."""
    options = options or ServeOptions()
    folder = Path(folder).resolve()
    study = LoadStudy(folder)
    page = PageHtml(
        dc.replace(
            study, post_url="submit", completion_url=options.completion_url
        )
    ).encode("utf-8")
    handler = type(
        "Handler",
        (_StudyHandler,),
        {
            "folder": folder,
            "answers": Path(options.answers or folder / "answers").resolve(),
            "page": page,
            "study": study,
            "options": options,
            "lock": threading.Lock(),
        },
    )
    server = http.server.ThreadingHTTPServer(
        (options.host, options.port), handler
    )
    server.daemon_threads = True
    return server
