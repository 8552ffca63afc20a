"""The benchmark's worker: a job's files are written where the child reads
them, a job that raises becomes a failed row, and one that hangs is killed
at its timeout and becomes a timeout row. (The pool's reuse and
replacement of children, on real planning jobs, is in
test_bench_runner.py, beside the runner's fixture that generates them.)"""

import json
import time

import incapability.diagrams.bench.worker as mut
from incapability.diagrams.bench.results import COLUMNS


def _Job(**fields):
    job = {
        "task_id": "t1",
        "family": "lift",
        "direction": "up",
        "variant": "plan",
        "kind": "task",
        "task_file": "tasks/t1.yaml",
        "files": {"tasks/t1.yaml": "a: 1\n", "scenes/s.yaml": "b: 2\n"},
    }
    return {**job, **fields}


def test_job_files_are_written_and_the_task_points_at_them(tmp_path):
    job, job_path, out_path = mut._WriteJobFiles(_Job(), tmp_path)
    assert (tmp_path / "tasks" / "t1.yaml").read_text() == "a: 1\n"
    assert (tmp_path / "scenes" / "s.yaml").read_text() == "b: 2\n"
    assert job["task"] == str(tmp_path / "tasks" / "t1.yaml")
    assert "files" not in job and json.loads(job_path.read_text()) == job
    assert out_path.parent == tmp_path and not out_path.exists()


def test_a_job_that_raises_is_a_failed_row_with_every_column(tmp_path):
    job_path = tmp_path / "job.json"
    job_path.write_text(json.dumps(_Job(kind="raise")))
    mut._RunOne(str(job_path), str(tmp_path / "out.json"))
    row = json.loads((tmp_path / "out.json").read_text())["row"]
    assert set(row) == set(COLUMNS)
    assert row["status"] == "failed"
    assert row["reason"].startswith("RuntimeError: injected failure")
    assert (row["task_id"], row["variant"]) == ("t1", "plan")


def test_a_hung_job_is_killed_at_its_timeout():
    start = time.perf_counter()
    row = mut.RunJobIsolated(_Job(kind="hang"), 0.5)["row"]
    assert time.perf_counter() - start < 5.0
    assert row["status"] == "timeout"
    assert "no result after 0.5 s" in row["reason"]
    assert row["task_id"] == "t1"
