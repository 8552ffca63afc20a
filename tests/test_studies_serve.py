"""`study serve`: the page and its answers over HTTP, on loopback."""

import csv
import http.client
import io
import json
import socket
import threading

import pytest
from network import NonLoopbackAddress
from study_answers import AnswersCsv
from study_browser import LaunchOrSkip
from study_videos import VIDEOS, WriteTinyVideos

import incapability.diagrams.studies.serve as mut
from incapability.diagrams.studies.fill import FillQuestionnaire
from incapability.diagrams.studies.participant import Answers
from incapability.diagrams.studies.questionnaire import (
    LoadStudy,
    StudyAssignment,
    WriteStudy,
)

# Two tasks: the assignment gives each participant both, in some order.
TASKS = ["lift", "push"]


@pytest.fixture
def served(tmp_path):
    """(study folder, server) of a study served on a free loopback port."""
    folder = tmp_path / "study"
    WriteTinyVideos(folder)
    WriteStudy(tasks=TASKS, videos=VIDEOS, out_dir=folder)
    server = mut.MakeServer(
        folder,
        mut.ServeOptions(port=0, completion_url="https://example.org/done"),
    )
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield folder, server
    server.shutdown()
    server.server_close()
    thread.join()


def _Post(server, body: bytes, headers=None):
    host, port = server.server_address[:2]
    c = http.client.HTTPConnection(host, port, timeout=10)
    try:
        try:
            c.request("POST", "/submit", body=body, headers=headers or {})
        except (BrokenPipeError, ConnectionResetError):
            # The server answered (413) and closed before the body was
            # sent; its answer is still in the socket.
            pass
        r = c.getresponse()
        return r.status, r.read()
    finally:
        c.close()


def _Files(folder):
    """Every file under the study's parent folder, with its bytes."""
    return {
        p: p.read_bytes()
        for p in sorted(folder.parent.rglob("*"))
        if p.is_file()
    }


def test_listens_on_loopback_by_default(served):
    folder, server = served
    assert mut.ServeOptions().host == "127.0.0.1"
    assert server.server_address[0] == "127.0.0.1"
    port = server.server_address[1]
    socket.create_connection(("127.0.0.1", port), timeout=2).close()
    address = NonLoopbackAddress()
    if address is None:
        pytest.skip("this machine has no non-loopback IPv4 address")
    with pytest.raises(OSError):
        socket.create_connection((address, port), timeout=2).close()


def test_a_valid_submission_is_stored_once(served):
    folder, server = served
    body = AnswersCsv(LoadStudy(folder), "p1").encode()
    status, reply = _Post(server, body)
    assert status == 201, reply
    stored = folder / "answers" / "p1.csv"
    assert stored.read_bytes() == body
    before = _Files(folder)
    # The same participant again, even with other answers: refused.
    other = AnswersCsv(LoadStudy(folder), "p1", value=5).encode()
    status, reply = _Post(server, other)
    assert status == 409, reply
    assert _Files(folder) == before
    assert [p.name for p in (folder / "answers").iterdir()] == ["p1.csv"]


def _Refused(served, body: bytes, code: int, headers=None):
    folder, server = served
    before = _Files(folder)
    status, reply = _Post(server, body, headers)
    assert status == code, reply
    assert _Files(folder) == before
    assert not (folder / "answers").exists()
    return json.loads(reply)["error"] if reply else ""


def test_refused_submissions_write_nothing(served):
    folder, _ = served
    study = LoadStudy(folder)
    good = AnswersCsv(study, "p2")
    # Oversized: refused on its Content-Length, before the body is read.
    folder, server = served
    host, port = server.server_address[:2]
    with socket.create_connection((host, port), timeout=5) as s:
        s.sendall(
            b"POST /submit HTTP/1.1\r\nHost: x\r\nContent-Length: "
            + str(mut.MAX_BODY + 1).encode()
            + b"\r\n\r\n"
            + good.encode()
        )
        assert b" 413 " in s.recv(200).split(b"\r\n")[0]
    assert not (folder / "answers").exists()
    assert "not UTF-8" in _Refused(served, b"pid\n\xff\xfe\n", 400)
    assert "missing columns" in _Refused(served, b"just text", 400)
    lines = good.splitlines()
    rating = next(i for i, x in enumerate(lines) if ",goal_rating," in x)
    bad_value = lines[:]
    bad_value[rating] = bad_value[rating].rsplit(",", 3)[0] + ",seven,t,t"
    assert "column 'value'" in _Refused(
        served, "\r\n".join(bad_value).encode(), 400
    )
    # Paths in fields: the participant id, the task, a meta value.
    (block,) = StudyAssignment(study, "p2").blocks
    task = f",{block.task},"
    assert task in good
    for old, new in (("p2,", "../../p2,"), (task, ",../x,")):
        assert old in good
        _Refused(served, good.replace(old, new).encode(), 400)
    _Refused(served, good.replace(",t0,", ",../../etc/passwd,").encode(), 400)
    # A condition the study did not assign to this participant.
    rows = list(csv.DictReader(io.StringIO(good)))
    other = {"attempt": "repeated_failure", "repeated_failure": "attempt"}
    for row in rows:
        row["condition"] = other.get(row["condition"], row["condition"])
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    swapped = out.getvalue()
    assert "assigns" in _Refused(served, swapped.encode(), 400)
    # No length: refused before anything is read.
    with socket.create_connection((host, port), timeout=5) as s:
        s.sendall(b"POST /submit HTTP/1.1\r\nHost: x\r\n\r\n")
        assert b" 411 " in s.recv(200).split(b"\r\n")[0]
    assert not (folder / "answers").exists()


def test_the_page_posts_its_answers_and_goes_to_the_completion_url(served):
    """A participant fills the served page in Chromium: the answers are
    stored once, with Prolific's ids, and the page leaves for the
    completion URL."""
    folder, server = served
    host, port = server.server_address[:2]
    done = []

    def Setup(page):
        def Complete(route):
            done.append(route.request.url)
            route.fulfill(status=200, body="done")

        page.route("https://example.org/**", Complete)

    def Answer(task, condition, rated):
        return Answers(
            goal_ranking=[0, 1, 2, 3],
            cause_ranking=[0, 1, 2, 3, 4],
            goal_ratings=[5, 1, 1, 1],
            cause_ratings=[5, 4, 1, 1, 1],
            perception={c: [3] * 8 for c in rated},
            goal_text="lift the cup",
            cause_text="too heavy",
        )

    with LaunchOrSkip() as browser:
        status = FillQuestionnaire(
            browser=browser,
            page_path=None,
            url=f"http://{host}:{port}/",
            pid="abc123",
            query="&PROLIFIC_PID=abc123&STUDY_ID=s1&SESSION_ID=z9",
            answer=Answer,
            setup=Setup,
            download=False,
            leaves_to="https://example.org/done",
        )
    assert status == 201
    assert done == ["https://example.org/done"]
    stored = (folder / "answers" / "abc123.csv").read_text()
    assert ",meta,,prolific_pid,,abc123," in stored
    assert ",meta,,session_id,,z9," in stored
    assert [p.name for p in (folder / "answers").iterdir()] == ["abc123.csv"]
