"""The benchmark's runner (local pool and Dask) and its report."""

import dataclasses as dc
import json

import pytest

import incapability.diagrams.bench.runner as mut
from incapability.diagrams.bench.generate import (
    BenchTask,
    GenerateBench,
    LoadManifest,
    WriteManifest,
)
from incapability.diagrams.bench.report import MakeBenchReport
from incapability.diagrams.bench.results import COLUMNS, LoadResultsCsv
from incapability.diagrams.bench.worker import RunJobIsolated, WorkerPool
from incapability.diagrams.cli.main import main

# Columns that differ between two runs of the same jobs.
_TIMINGS = ("wall_time_s", "plan_time_s")


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    """Six generated tasks, one of each of six families, no built-ins."""
    folder = tmp_path_factory.mktemp("generated")
    GenerateBench(n=6, seed=3, out=folder, builtin=False)
    return folder


def _Copy(source, target):
    import shutil

    shutil.copytree(source, target)
    return target


def _Rows(folder):
    return sorted(
        (
            {k: v for k, v in r.items() if k not in _TIMINGS}
            for r in LoadResultsCsv(folder / mut.RESULTS_CSV)
        ),
        key=lambda r: (r["task_id"], r["variant"]),
    )


def test_dask_cluster_gives_the_serial_rows_and_a_rerun_resumes(
    generated, tmp_path
):
    from distributed import LocalCluster

    serial = _Copy(generated, tmp_path / "serial")
    summary = mut.RunBench(serial, variants=("plan",))
    assert (summary.ran, summary.failed) == (6, 0)
    rows = _Rows(serial)
    assert len(rows) == 6 and all(r["status"] == "ok" for r in rows)
    assert all(r["plan_success"] for r in rows)
    with LocalCluster(
        n_workers=2,
        processes=True,
        threads_per_worker=1,
        dashboard_address=None,
    ) as cluster:
        dask = _Copy(generated, tmp_path / "dask")
        summary = mut.RunBench(
            dask, scheduler=cluster.scheduler_address, variants=("plan",)
        )
        assert (summary.ran, summary.failed) == (6, 0)
    assert _Rows(dask) == rows
    # Each row's plan JSON is stored, in the schema of `plan --json`.
    for row in rows:
        plan = json.loads((serial / row["plan_json"]).read_text())
        assert plan["task"] == row["task_id"] and plan["schema_version"] == 2
    # A rerun skips every finished row.
    lines = []
    again = mut.RunBench(serial, variants=("plan",), progress=lines.append)
    assert (again.ran, again.skipped, lines) == (0, 6, [])
    assert _Rows(serial) == rows


def test_variants_and_families_choose_the_jobs(generated, tmp_path):
    from incapability.models import InputError

    folder = _Copy(generated, tmp_path / "chosen")
    summary = mut.RunBench(
        folder, variants=("plan",), families=["cup_lift", "drawer_pull"]
    )
    assert (summary.ran, summary.failed) == (2, 0)
    assert {(r["family"], r["variant"]) for r in _Rows(folder)} == {
        ("cup_lift", "plan"),
        ("drawer_pull", "plan"),
    }
    with pytest.raises(InputError, match="--families: nope not in .*cup_lift"):
        mut.RunBench(folder, families=["nope"])
    with pytest.raises(InputError, match="--variants: unknown twice"):
        mut.RunBench(folder, variants=("plan", "twice"))


def _Untimed(value):
    """A job's result without what differs between two runs of it (its
    timings: every key ending in time_s)."""
    if isinstance(value, dict):
        return {
            k: _Untimed(v) for k, v in value.items() if not k.endswith("time_s")
        }
    if isinstance(value, list):
        return [_Untimed(v) for v in value]
    return value


def test_the_pool_reuses_its_process_and_replaces_a_dead_or_hung_one(
    generated,
):
    manifest = LoadManifest(generated)
    first, second = mut.MakeJobs(
        generated, dc.replace(manifest, tasks=manifest.tasks[:2]), ("plan",)
    )
    fresh = RunJobIsolated(second, 120.0)
    assert fresh["row"]["status"] == "ok", fresh["row"]
    with WorkerPool() as pool:
        assert pool.Run(first, 120.0)["row"]["status"] == "ok"
        (pid,) = pool.Pids()
        # The second job, in the process that ran the first, gives what a
        # fresh process gives: nothing of a job stays for the next.
        assert _Untimed(pool.Run(second, 120.0)) == _Untimed(fresh)
        raised = pool.Run({**first, "kind": "raise"}, 60.0)["row"]
        assert raised["status"] == "failed"
        assert "injected failure" in raised["reason"]
        assert pool.Pids() == [pid] and pool.started == 1
        exited = pool.Run({**first, "kind": "exit"}, 60.0)["row"]
        assert exited["status"] == "crashed" and "code 3" in exited["reason"]
        assert pool.Pids() == []
        assert _Untimed(pool.Run(second, 120.0)) == _Untimed(fresh)
        (replaced,) = pool.Pids()
        assert replaced != pid and pool.started == 2
        hung = pool.Run({**first, "kind": "hang"}, 3.0)["row"]
        assert hung["status"] == "timeout" and "3 s" in hung["reason"]
        assert pool.Pids() == []
        assert pool.Run(first, 120.0)["row"]["status"] == "ok"
        assert pool.started == 3
    assert pool.Pids() == []


def test_a_started_pool_runs_a_bench_without_starting_more(
    generated, tmp_path, monkeypatch
):
    folder = _Copy(generated, tmp_path / "warm")
    with WorkerPool() as pool:
        assert pool.Start(2) == 2 and len(pool.Pids()) == 2
        # Start returned after the children's imports (their ready line):
        # pydrake is loaded in each already.
        for pid in pool.Pids():
            with open(f"/proc/{pid}/maps", encoding="utf-8") as maps:
                assert "pydrake" in maps.read(), pid
        assert pool.Start(1) == 0  # Two are idle already.
        summary = mut.RunBench(folder, workers=2, variants=("plan",), pool=pool)
        assert (summary.ran, summary.failed) == (6, 0)
        # The bench ran on the two warm children and left them open.
        assert pool.started == 2 and len(pool.Pids()) == 2
    assert pool.Pids() == []
    # A child that dies before it is ready is an error that says so.
    monkeypatch.setattr("sys.executable", "/bin/false")
    with WorkerPool() as pool, pytest.raises(RuntimeError, match="died"):
        pool.Start(1)
    assert pool.Pids() == []


def test_a_job_that_raises_hangs_crashes_or_is_malformed_is_a_row(
    generated, tmp_path
):
    folder = _Copy(generated, tmp_path / "bad")
    manifest = LoadManifest(folder)
    good = manifest.tasks[0]
    # A malformed task: a field that is not in the schema.
    broken = folder / "tasks" / "broken.yaml"
    broken.write_text((folder / good.task).read_text() + "no_such_field: 1\n")
    manifest.tasks = [
        good,
        dc.replace(good, task_id="t_raise", kind="raise"),
        dc.replace(good, task_id="t_hang", kind="hang"),
        dc.replace(good, task_id="t_exit", kind="exit"),
        BenchTask("broken", "x", "up", "tasks/broken.yaml"),
    ]
    WriteManifest(folder, manifest)
    lines = []
    summary = mut.RunBench(
        folder,
        variants=("plan",),
        timeout=15.0,
        workers=2,
        progress=lines.append,
    )
    assert (summary.ran, summary.failed) == (5, 4)
    rows = {r["task_id"]: r for r in LoadResultsCsv(folder / "results.csv")}
    assert rows[good.task_id]["status"] == "ok"
    assert rows["t_raise"]["status"] == "failed"
    assert "injected failure" in rows["t_raise"]["reason"]
    assert rows["t_hang"]["status"] == "timeout"
    assert "15 s" in rows["t_hang"]["reason"]
    assert rows["t_exit"]["status"] == "crashed"
    assert "code 3" in rows["t_exit"]["reason"]
    assert rows["broken"]["status"] == "failed"
    assert "no_such_field" in rows["broken"]["reason"]
    assert len(lines) == 5 and "ETA" in lines[-1] and "5/5" in lines[-1]
    # The report lists the failures, each with its command.
    report = MakeBenchReport(folder, tmp_path / "report").read_text()
    assert "Jobs that failed (4)" in report
    assert "incapability plan tasks/broken.yaml" in report


@pytest.mark.slow
def test_reactions_through_the_runner_capable_succeeds_incapable_fails(
    generated, tmp_path
):
    """Two families in physics: a grasped cup lifted (a free body, too
    heavy when incapable) and a drawer pulled by its handle (a prismatic
    joint, locked when incapable)."""
    folder = _Copy(generated, tmp_path / "physics")
    manifest = LoadManifest(folder)
    chosen = {"cup_lift", "drawer_pull"}
    manifest.tasks = [t for t in manifest.tasks if t.family in chosen]
    assert len(manifest.tasks) == 2
    WriteManifest(folder, manifest)
    summary = mut.RunBench(folder, workers=2)
    assert (summary.ran, summary.failed) == (6, 0)
    rows = LoadResultsCsv(folder / "results.csv")
    for row in rows:
        if row["variant"] == "plan":
            continue
        assert row["physics_ok"], row
        log = json.loads((folder / row["log_json"]).read_text())
        assert log["variant"] == row["variant"]
        if row["variant"] == "incapable":
            assert row["detected"] and row["latency_s"] > 0
            assert row["object_moved_m"] < 0.02
            assert row["hand_drift_m"] is not None
        else:
            assert not row["detected"]
            assert row["final_error_m"] < 0.03
    report = MakeBenchReport(
        folder, tmp_path / "report", against=folder
    ).read_text()
    assert "incapable detected | 2/2" in report
    assert "0 changed outcomes" in report
    assert (tmp_path / "report" / "distributions.png").stat().st_size > 1000


def test_report_bad_input_exits_2(generated, tmp_path, capsys):
    assert (
        main(
            [
                "bench",
                "report",
                str(tmp_path / "nope"),
                "--out",
                str(tmp_path / "r"),
            ]
        )
        == 2
    )
    assert "nope" in capsys.readouterr().err
    folder = _Copy(generated, tmp_path / "corrupt")
    (folder / "results.csv").write_text(
        ",".join(COLUMNS) + "\nonly,three,cells\n"
    )
    assert (
        main(["bench", "report", str(folder), "--out", str(tmp_path / "r")])
        == 2
    )
    assert "results.csv: line 2" in capsys.readouterr().err
    (folder / "results.csv").write_text("a,b\n1,2\n")
    assert (
        main(["bench", "report", str(folder), "--out", str(tmp_path / "r")])
        == 2
    )
    assert "not a bench results table" in capsys.readouterr().err
    assert main(["bench", "run", str(tmp_path / "nope")]) == 2
    assert "no such bench folder" in capsys.readouterr().err
    try:
        code = main(["bench", "run", str(folder), "--workers", "0"])
    except SystemExit as e:
        code = e.code
    assert code == 2
