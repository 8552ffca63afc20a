"""`incapability bench run`: every task's plan and reactions, in parallel.

Per task there are three jobs (results.py): ``plan``, ``incapable`` and
``capable``. Each job runs in a child process under a timeout (worker.py);
the children live across jobs, so pydrake and the planning and simulation
modules are imported once per child, not once per job. ``workers``
threads each drive one child at a time (a local process pool), or, with
``scheduler``, the same jobs go to a Dask distributed cluster, where each
Dask worker keeps its own children the same way. Jobs and results are
plain data: a job carries its task's YAML and scene as text.

The folder gains::

    results/<id>.<variant>.json   one row per finished job (written when
                                  it finishes: a rerun skips it)
    plans/<id>.json               the plan (``incapability plan --json``)
    logs/<id>.<variant>.json      the run (``incapability simulate --log``)
    results.csv                   every row (results.COLUMNS)
"""

import concurrent.futures
import contextlib
import dataclasses as dc
import json
import os
import time
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_load

from incapability.diagrams.bench.generate import LoadManifest
from incapability.diagrams.bench.results import VARIANTS, RowsToCsv
from incapability.diagrams.bench.worker import (
    RunJobIsolated,
    RunJobPooled,
    WorkerPool,
)
from incapability.diagrams.outputs.io import WriteAtomically, WriteJson
from incapability.diagrams.outputs.progress import FormatProgress
from incapability.models import InputError

RESULTS_CSV = "results.csv"
# Statuses that a rerun with retry_failed runs again.
_RETRIED = ("failed", "timeout", "crashed")


@dc.dataclass
class RunSummary:
    total: int
    skipped: int
    ran: int
    failed: int
    wall_time_s: float
    csv: Path


def _RowPath(folder: Path, task_id: str, variant: str) -> Path:
    return folder / "results" / f"{task_id}.{variant}.json"


def ReproduceCommand(task, variant: str, robot: str | None) -> str:
    """The one command that reproduces a job, from the bench folder."""
    where = task.task
    robot_flag = f" --robot {robot}" if task.family == "builtin" else ""
    if variant == "plan":
        return (
            f"incapability plan {where}{robot_flag} --json "
            f"plans/{task.task_id}.json"
        )
    capable = " --capable" if variant == "capable" else ""
    return (
        f"incapability simulate {where}{robot_flag}{capable} --log "
        f"logs/{task.task_id}.{variant}.json"
    )


def _Read(path: Path, task_id: str) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(
            f"{path}: the file of task {task_id!r} of the manifest cannot "
            f"be read ({getattr(e, 'strerror', None) or e})"
        ) from None


def _TaskFiles(folder: Path, task) -> dict[str, str]:
    """The task's YAML and the scene file it names (when relative), by
    their paths relative to the bench folder."""
    text = _Read(folder / task.task, task.task_id)
    files = {task.task: text}
    try:
        raw = yaml_load(data=text)
    except RuntimeError:
        # A malformed task: its job fails with LoadScenario's message.
        return files
    scene = raw.get("scene") if isinstance(raw, dict) else None
    if (
        isinstance(scene, str)
        and not scene.startswith("package://")
        and not Path(scene).is_absolute()
    ):
        relative = os.path.normpath(Path(task.task).parent / scene)
        files[relative] = _Read(folder / relative, task.task_id)
    return files


def MakeJobs(folder, manifest, variants, reaction_tasks=None) -> list[dict]:
    """The jobs of the manifest's tasks (plain dicts). A generated task's
    job carries its YAML and scene as text; ``reaction_tasks`` (a set of
    ids, or None for all) limits the reaction variants."""
    folder = Path(folder)
    jobs = []
    for task in manifest.tasks:
        builtin = task.family == "builtin"
        files = {} if builtin else _TaskFiles(folder, task)
        for variant in variants:
            if (
                variant != "plan"
                and reaction_tasks is not None
                and task.task_id not in reaction_tasks
            ):
                continue
            jobs.append(
                {
                    "task_id": task.task_id,
                    "family": task.family,
                    "direction": task.direction,
                    "variant": variant,
                    "kind": task.kind,
                    "builtin": task.task if builtin else None,
                    "task": task.task if builtin else None,
                    "task_file": None if builtin else task.task,
                    "robot": manifest.robot if builtin else None,
                    "files": files,
                    "reachable": task.reachable,
                    "command": ReproduceCommand(task, variant, manifest.robot),
                }
            )
    return jobs


def ReactionSample(manifest, n: int | None) -> set[str] | None:
    """A seeded random subset of n task ids (the built-in tasks always in
    it) for the reactions; None: every task."""
    if n is None:
        return None
    builtin = [t.task_id for t in manifest.tasks if t.family == "builtin"]
    generated = [t.task_id for t in manifest.tasks if t.family != "builtin"]
    rng = np.random.default_rng([manifest.seed, 14])
    k = min(n, len(generated))
    chosen = rng.choice(len(generated), size=k, replace=False)
    return set(builtin) | {generated[i] for i in sorted(chosen)}


def _Store(folder: Path, job: dict, result: dict) -> dict:
    """Writes a job's plan or log, then its row (last: a row on disk means
    the job's files are complete). Returns the row."""
    row = dict(result["row"])
    row["command"] = job["command"]
    if "plan" in result:
        path = f"plans/{job['task_id']}.json"
        WriteJson(folder / path, result["plan"])
        row["plan_json"] = path
    if "log" in result:
        path = f"logs/{job['task_id']}.{job['variant']}.json"
        WriteJson(folder / path, result["log"])
        row["log_json"] = path
    WriteJson(_RowPath(folder, job["task_id"], job["variant"]), row)
    return row


def LoadRows(folder) -> list[dict]:
    """Every stored row of a bench folder."""
    rows = []
    for path in sorted((Path(folder) / "results").glob("*.json")):
        try:
            rows.append(json.loads(path.read_text(encoding="utf-8")))
        except (OSError, json.JSONDecodeError) as e:
            raise InputError(f"{path}: not a result row ({e})") from None
    return rows


def _Unreachable(job: dict) -> dict:
    from incapability.diagrams.bench.results import EmptyRow

    row = EmptyRow(job)
    row.update(
        status="failed",
        reason="unreachable: no draw of the generator was reachable",
    )
    return {"row": row}


def _Submit(
    jobs, timeout, workers, scheduler, fresh_processes=False, pool=None
):
    """Yields (job, result) as jobs finish, on threads or on Dask; on
    ``pool``'s children if given (left open), else on a pool of its own."""
    if scheduler:
        from distributed import Client, as_completed

        try:
            client = Client(scheduler, timeout="20s")
        except OSError as e:
            raise InputError(
                f"--scheduler {scheduler}: cannot connect ({e})"
            ) from None
        try:
            futures = {
                client.submit(RunJobPooled, job, timeout, pure=False): job
                for job in jobs
            }
            for future in as_completed(futures):
                job = futures[future]
                try:
                    yield job, future.result()
                except Exception as e:  # noqa: BLE001 - a lost worker.
                    yield job, _LostResult(job, e)
        finally:
            client.close()
        return
    with (
        (
            contextlib.nullcontext(pool) if pool is not None else WorkerPool()
        ) as children,
        concurrent.futures.ThreadPoolExecutor(workers) as threads,
    ):
        run = RunJobIsolated if fresh_processes else children.Run
        futures = {threads.submit(run, job, timeout): job for job in jobs}
        for future in concurrent.futures.as_completed(futures):
            yield futures[future], future.result()


def _LostResult(job: dict, error: Exception) -> dict:
    from incapability.diagrams.bench.results import EmptyRow

    row = EmptyRow(job)
    row.update(
        status="crashed",
        reason=f"the cluster lost the job: {type(error).__name__}: {error}",
    )
    return {"row": row}


def RunBench(
    folder,
    *,
    workers: int = 1,
    scheduler: str | None = None,
    timeout: float = 300.0,
    variants=VARIANTS,
    reaction_sample: int | None = None,
    families=None,
    retry_failed: bool = False,
    progress=None,
    fresh_processes: bool = False,
    pool: WorkerPool | None = None,
) -> RunSummary:
    """Runs the jobs of the bench folder that have no stored row yet (see
    the module doc), writes results.csv, and returns a summary.
    ``variants``: which of VARIANTS to run; ``families``: the tasks'
    families to run (None: all; "builtin" is the built-in tasks').
    ``fresh_processes``: each local job in a new process, as before the
    pool (what benchmarks/bench_throughput.py compares the pool with).
    ``pool``: a WorkerPool to run the local jobs on, left open (its
    children, already started, then serve the next run too); None: a pool
    of this call's own."""
    folder = Path(folder)
    manifest = LoadManifest(folder)
    unknown = set(variants) - set(VARIANTS)
    if unknown:
        raise InputError(
            f"--variants: unknown {', '.join(sorted(unknown))}; expected "
            f"some of {', '.join(VARIANTS)}"
        )
    if families is not None:
        known = {t.family for t in manifest.tasks}
        unknown = set(families) - known
        if unknown:
            raise InputError(
                f"--families: {', '.join(sorted(unknown))} not in "
                f"{folder}; its families: {', '.join(sorted(known))}"
            )
    jobs = MakeJobs(
        folder, manifest, variants, ReactionSample(manifest, reaction_sample)
    )
    if families is not None:
        jobs = [j for j in jobs if j["family"] in set(families)]
    todo = []
    for job in jobs:
        path = _RowPath(folder, job["task_id"], job["variant"])
        if path.is_file():
            if not retry_failed:
                continue
            if json.loads(path.read_text())["status"] not in _RETRIED:
                continue
        todo.append(job)
    start = time.perf_counter()
    failed = 0
    reachable = [j for j in todo if j["reachable"]]
    for job in todo:
        if not job["reachable"]:
            _Store(folder, job, _Unreachable(job))
            failed += 1
    last_csv = time.perf_counter()
    for done, (job, result) in enumerate(
        _Submit(reachable, timeout, workers, scheduler, fresh_processes, pool),
        start=1,
    ):
        row = _Store(folder, job, result)
        failed += row["status"] != "ok"
        if progress is not None:
            reason = f" ({row['reason'][:80]})" if row["reason"] else ""
            progress(
                "bench "
                + FormatProgress(
                    done,
                    len(reachable),
                    time.perf_counter() - start,
                    f"{job['task_id']} {job['variant']}: {row['status']}"
                    f"{reason}",
                )
            )
        if time.perf_counter() - last_csv > 30.0:
            WriteAtomically(folder / RESULTS_CSV, RowsToCsv(LoadRows(folder)))
            last_csv = time.perf_counter()
    csv = WriteAtomically(folder / RESULTS_CSV, RowsToCsv(LoadRows(folder)))
    return RunSummary(
        total=len(jobs),
        skipped=len(jobs) - len(todo),
        ran=len(todo),
        failed=failed,
        wall_time_s=time.perf_counter() - start,
        csv=csv,
    )
