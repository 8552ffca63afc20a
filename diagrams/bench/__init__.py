"""A benchmark of generated incompletable tasks (issue 14).

families.py samples tasks (sdf.py writes their scenes), generate.py keeps
the reachable ones in a bench folder, jobs.py plans or simulates one task
variant and measures it, worker.py runs a job in a child process under a
timeout, runner.py runs every job on a local pool or a Dask cluster and
collects results.py's table, report.py turns it into rates, plots and the
worst cases, and cli.py is `incapability bench`.
"""
