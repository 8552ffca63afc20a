"""Runs benchmark jobs in child processes, so that a hang can be killed
and a crash cannot take the runner (or a Dask worker) with it.

A job carries its files (the task YAML and its scene, as text, so that a
cluster needs no shared folder); each job gets a temporary folder with
them. Two ways to run one:

- ``WorkerPool``: child processes that live across jobs (``python -m
  incapability.diagrams.bench.worker --serve``). Each imports pydrake and
  the planning and simulation modules once and then runs job after job,
  so a job no longer pays the interpreter's and Drake's start-up. The
  pool hands a job to an idle child (starting one when none is idle),
  waits for its answer up to the timeout, and kills and forgets a child
  that hung or died; the next job gets a fresh one. The timeout counts
  from the hand-over, so a fresh child's start-up counts against its
  first job (as it did when every job had its own process), unless
  ``WorkerPool.Start`` started it ahead (it waits for the child's
  ``ready`` line, written when its imports are done). ``RunJobPooled`` is
  the same on a pool that belongs to the calling process (what a Dask
  worker calls).
- ``RunJobIsolated``: one fresh child process for the one job (the
  reference the pool's results are checked against).

Both return the child's result, or a result with only a row of status
failed, timeout or crashed and its reason. Neither raises for a job's
fault.
"""

import atexit
import json
import logging
import math
import os
import select
import subprocess
import sys
import tempfile
import threading
import time
import traceback
from pathlib import Path

from incapability.diagrams.bench.results import EmptyRow

_MODULE = "incapability.diagrams.bench.worker"
# What the child answers on its protocol pipe when a job's result is
# written (its stdout is sent to stderr, so that nothing the job prints
# can be mistaken for it), and once, before its first job, when its
# imports are done.
_DONE = b"done\n"
_READY = b"ready\n"


def _FailedResult(job: dict, status: str, reason: str, wall: float) -> dict:
    row = EmptyRow(job)
    row.update(status=status, reason=reason, wall_time_s=wall)
    return {"row": row}


def _OneLine(text: str, limit: int = 300) -> str:
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _TimeoutResult(job: dict, timeout: float, wall: float) -> dict:
    return _FailedResult(
        job,
        "timeout",
        f"no result after {timeout:g} s; the job was killed",
        wall,
    )


def _CrashedResult(job: dict, code, stderr: str, wall: float) -> dict:
    return _FailedResult(
        job,
        "crashed",
        f"the job's process exited with code {code}: "
        f"{_OneLine(stderr[-2000:]) or 'no message'}",
        wall,
    )


def _WriteJobFiles(job: dict, tmp: Path) -> tuple[dict, Path, Path]:
    """Writes the job's files and the job (without them) into tmp; returns
    the job as the child sees it and the paths of job.json and out.json."""
    job = dict(job)
    for relative, text in job.pop("files", {}).items():
        path = tmp / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    if job.get("task_file"):
        job["task"] = str(tmp / job["task_file"])
    job_path, out_path = tmp / "job.json", tmp / "out.json"
    job_path.write_text(json.dumps(job), encoding="utf-8")
    return job, job_path, out_path


def RunJobIsolated(job: dict, timeout: float) -> dict:
    """The job's result from a fresh child process (see the module doc)."""
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="bench_job_") as tmp:
        tmp = Path(tmp)
        job, job_path, out_path = _WriteJobFiles(job, tmp)
        command = [sys.executable, "-m", _MODULE, str(job_path), str(out_path)]
        try:
            done = subprocess.run(
                command,
                capture_output=True,
                text=True,
                timeout=timeout,
                cwd=tmp,
            )
        except subprocess.TimeoutExpired:
            return _TimeoutResult(job, timeout, time.perf_counter() - start)
        wall = time.perf_counter() - start
        if out_path.is_file():
            return json.loads(out_path.read_text(encoding="utf-8"))
        return _CrashedResult(job, done.returncode, done.stderr, wall)


class _Child:
    """One long-lived worker process and the file its stderr goes to."""

    def __init__(self):
        self.stderr = tempfile.TemporaryFile(prefix="bench_worker_")
        self.process = subprocess.Popen(
            [sys.executable, "-m", _MODULE, "--serve"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self.stderr,
        )

    @property
    def pid(self) -> int:
        return self.process.pid

    def StderrSince(self, offset: int) -> str:
        self.stderr.seek(offset)
        return self.stderr.read().decode("utf-8", "replace")

    def StderrEnd(self) -> int:
        self.stderr.seek(0, os.SEEK_END)
        return self.stderr.tell()

    def Send(self, job_path: Path, out_path: Path, cwd: Path):
        line = json.dumps(
            {"job": str(job_path), "out": str(out_path), "cwd": str(cwd)}
        )
        self.process.stdin.write(line.encode() + b"\n")
        self.process.stdin.flush()

    def Wait(self, deadline: float, answer: bytes = _DONE) -> str:
        """ "done", "timeout" or "died": how the job ended (or, with
        ``answer`` _READY, the start-up)."""
        fd = self.process.stdout.fileno()
        received = b""
        while True:
            left = deadline - time.perf_counter()
            if left <= 0:
                return "timeout"
            ready, _, _ = select.select([fd], [], [], left)
            if not ready:
                continue
            chunk = os.read(fd, 64)
            if not chunk:
                return "died"
            received += chunk
            if received.endswith(answer):
                return "done"

    def Kill(self):
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()
        for stream in (self.process.stdin, self.process.stdout):
            try:
                stream.close()
            except OSError:
                pass
        self.stderr.close()

    def Close(self):
        """Asks the child to exit (end of its input), then makes sure."""
        try:
            self.process.stdin.close()
            self.process.wait(timeout=5.0)
        except (OSError, subprocess.TimeoutExpired):
            pass
        self.Kill()


class WorkerPool:
    """Long-lived worker processes (see the module doc). ``Run`` may be
    called from several threads at once; each call uses one child, so
    there are as many children as concurrent calls. ``Close`` ends them.
    """

    def __init__(self):
        self._lock = threading.Lock()
        self._idle: list[_Child] = []
        self._busy: set[_Child] = set()
        self.started = 0  # How many children were started, in all.

    def _Take(self) -> _Child:
        with self._lock:
            while self._idle:
                child = self._idle.pop()
                if child.process.poll() is None:
                    self._busy.add(child)
                    return child
                child.Kill()
            child = _Child()
            self.started += 1
            self._busy.add(child)
            return child

    def _Give(self, child: _Child, alive: bool):
        with self._lock:
            self._busy.discard(child)
            if alive:
                self._idle.append(child)
        if not alive:
            child.Kill()

    def Start(self, n: int, timeout: float = 120.0) -> int:
        """Starts children until ``n`` are idle and waits until each has
        imported what a job needs, so that the next ``n`` concurrent jobs
        pay no start-up (what a throughput measurement of the steady state
        needs). Returns how many it started; raises RuntimeError if one
        dies or is not ready within ``timeout`` s."""
        with self._lock:
            missing = max(0, n - len(self._idle))
            fresh = [_Child() for _ in range(missing)]
            self.started += missing
        deadline = time.perf_counter() + timeout
        for child in fresh:
            ended = child.Wait(deadline, answer=_READY)
            if ended != "done":
                why = child.StderrSince(0)
                for c in fresh:
                    c.Kill()
                raise RuntimeError(
                    f"a worker process did not start ({ended}): "
                    f"{_OneLine(why[-2000:]) or 'no message'}"
                )
        with self._lock:
            self._idle.extend(fresh)
        return missing

    def Pids(self) -> list[int]:
        """The process ids of the children alive now."""
        with self._lock:
            return [c.pid for c in [*self._idle, *self._busy]]

    def Run(self, job: dict, timeout: float) -> dict:
        """The job's result from one of the pool's children."""
        start = time.perf_counter()
        child = self._Take()
        alive = False
        try:
            with tempfile.TemporaryDirectory(prefix="bench_job_") as tmp:
                tmp = Path(tmp)
                job, job_path, out_path = _WriteJobFiles(job, tmp)
                offset = child.StderrEnd()
                try:
                    child.Send(job_path, out_path, tmp)
                except OSError:
                    pass  # It died before the job: Wait says so.
                ended = child.Wait(start + timeout)
                wall = time.perf_counter() - start
                if ended == "timeout":
                    return _TimeoutResult(job, timeout, wall)
                if ended == "died" or not out_path.is_file():
                    try:
                        code = child.process.wait(timeout=5.0)
                    except subprocess.TimeoutExpired:
                        child.process.kill()
                        code = child.process.wait()
                    return _CrashedResult(
                        job, code, child.StderrSince(offset), wall
                    )
                alive = True
                return json.loads(out_path.read_text(encoding="utf-8"))
        finally:
            self._Give(child, alive)

    def Close(self):
        with self._lock:
            children = [*self._idle, *self._busy]
            self._idle, self._busy = [], set()
        for child in children:
            child.Close()

    def __enter__(self):
        return self

    def __exit__(self, *_):
        self.Close()


_SHARED: WorkerPool | None = None
_SHARED_LOCK = threading.Lock()


def RunJobPooled(job: dict, timeout: float) -> dict:
    """``WorkerPool.Run`` on a pool that lives as long as this process
    (what a Dask worker calls, so that its jobs share warm children)."""
    global _SHARED
    with _SHARED_LOCK:
        if _SHARED is None:
            _SHARED = WorkerPool()
            atexit.register(_SHARED.Close)
    return _SHARED.Run(job, timeout)


def _RunOne(job_path: str, out_path: str):
    """Runs the job of job_path in this process and writes its result (a
    job's exception becomes a failed row)."""
    from incapability.diagrams.bench.jobs import RunJob
    from incapability.diagrams.outputs.io import WriteJson

    job = json.loads(Path(job_path).read_text(encoding="utf-8"))
    start = time.perf_counter()
    try:
        result = RunJob(job)
    except Exception as e:  # noqa: BLE001 - every failure becomes a row.
        logging.getLogger(__name__).debug(traceback.format_exc())
        result = _FailedResult(
            job,
            "failed",
            _OneLine(f"{type(e).__name__}: {e}"),
            time.perf_counter() - start,
        )
    result["row"] = {
        k: None if isinstance(v, float) and not math.isfinite(v) else v
        for k, v in result["row"].items()
    }
    WriteJson(out_path, result)


def _Preload():
    """Imports what every job needs, once per child."""
    import incapability.diagrams.bench.jobs  # noqa: F401
    import incapability.diagrams.outputs.plan_json  # noqa: F401
    import incapability.diagrams.outputs.reaction_log  # noqa: F401
    import incapability.diagrams.planning  # noqa: F401
    import incapability.diagrams.reaction_run  # noqa: F401
    import incapability.diagrams.studies.comparison  # noqa: F401
    import incapability.diagrams.studies.report  # noqa: F401


def _WatchParent():
    """Ends this child when the process that started it is gone (a hung
    job would otherwise outlive a killed runner)."""
    parent = os.getppid()
    while True:
        time.sleep(1.0)
        if os.getppid() != parent:
            os._exit(1)


def _Serve() -> int:
    """The long-lived child: one request per line on stdin (the job's and
    the result's paths and the folder to run it in), one ``done`` line
    on the protocol pipe per result written; exits at the end of stdin."""
    protocol = os.fdopen(os.dup(1), "wb", buffering=0)
    os.dup2(2, 1)  # What a job prints goes to stderr.
    threading.Thread(target=_WatchParent, daemon=True).start()
    _Preload()
    protocol.write(_READY)
    home = os.getcwd()
    for line in sys.stdin:
        request = json.loads(line)
        os.chdir(request["cwd"])
        try:
            _RunOne(request["job"], request["out"])
        finally:
            os.chdir(home)
        protocol.write(_DONE)
    return 0


def _Main(*argv: str) -> int:
    if argv == ("--serve",):
        return _Serve()
    _RunOne(*argv)
    return 0


if __name__ == "__main__":
    sys.exit(_Main(*sys.argv[1:]))
