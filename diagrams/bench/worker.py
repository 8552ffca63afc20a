"""Runs one benchmark job in a child process, so that a hang can be killed
and a crash cannot take the runner (or a Dask worker) with it.

``RunJobIsolated(job, timeout)`` is what the local pool's threads and the
Dask workers call: it writes the job's files (the task YAML and its scene,
carried in the job as text, so a cluster needs no shared folder) to a
temporary folder, runs ``python -m incapability.diagrams.bench.worker
JOB.json OUT.json`` with a timeout, and returns the child's result, or a
row saying why there is none. Never raises for a job's fault.
"""

import json
import logging
import math
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path

from incapability.diagrams.bench.results import EmptyRow


def _FailedResult(job: dict, status: str, reason: str, wall: float) -> dict:
    row = EmptyRow(job)
    row.update(status=status, reason=reason, wall_time_s=wall)
    return {"row": row}


def _OneLine(text: str, limit: int = 300) -> str:
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


def RunJobIsolated(job: dict, timeout: float) -> dict:
    """The job's result from a child process (see the module doc); a job
    that raises, times out or kills its process gives a result with only
    a row, of status failed, timeout or crashed, and its reason."""
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="bench_job_") as tmp:
        tmp = Path(tmp)
        job = dict(job)
        for relative, text in job.pop("files", {}).items():
            path = tmp / relative
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
        if job.get("task_file"):
            job["task"] = str(tmp / job["task_file"])
        job_path, out_path = tmp / "job.json", tmp / "out.json"
        job_path.write_text(json.dumps(job), encoding="utf-8")
        command = [
            sys.executable,
            "-m",
            "incapability.diagrams.bench.worker",
            str(job_path),
            str(out_path),
        ]
        try:
            done = subprocess.run(
                command,
                capture_output=True,
                text=True,
                timeout=timeout,
                cwd=tmp,
            )
        except subprocess.TimeoutExpired:
            return _FailedResult(
                job,
                "timeout",
                f"no result after {timeout:g} s; the job was killed",
                time.perf_counter() - start,
            )
        wall = time.perf_counter() - start
        if out_path.is_file():
            return json.loads(out_path.read_text(encoding="utf-8"))
        return _FailedResult(
            job,
            "crashed",
            f"the job's process exited with code {done.returncode}: "
            f"{_OneLine(done.stderr[-2000:]) or 'no message'}",
            wall,
        )


def _Main(job_path: str, out_path: str) -> int:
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
    return 0


if __name__ == "__main__":
    sys.exit(_Main(*sys.argv[1:]))
