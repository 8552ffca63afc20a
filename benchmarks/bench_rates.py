"""The method's rates on generated tasks (issue 14's targets).

Generates ``--n`` tasks for ``--robot`` (skipped when the folder has them),
plans all of them, simulates the reactions of a seeded random
``--reaction-sample`` of them (and of the five built-in tasks), and prints
the rates table of ``incapability bench report``. Resumable: rerun it to
finish an interrupted run.

    python benchmarks/bench_rates.py --n 500 --reaction-sample 50 \\
        --out /tmp/bench500

``--variants`` and ``--families`` choose the reactions (e.g. every capable
reaction, for the false-detection rate, and the incapable open-hand pushes,
for their drift).
"""

import argparse
import sys
from pathlib import Path

from incapability.diagrams.bench.generate import MANIFEST, GenerateBench
from incapability.diagrams.bench.report import MakeBenchReport
from incapability.diagrams.bench.runner import RunBench


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--n", type=int, default=500)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--robot", default="pr2_like")
    parser.add_argument("--reaction-sample", type=int, default=50)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--out", required=True)
    parser.add_argument(
        "--variants",
        nargs="+",
        default=["incapable", "capable"],
        help="the reaction variants to simulate (default: both)",
    )
    parser.add_argument(
        "--families",
        nargs="+",
        default=None,
        help="simulate the reactions of these families only (default: all)",
    )
    args = parser.parse_args()
    out = Path(args.out)
    if not (out / MANIFEST).is_file():
        GenerateBench(n=args.n, seed=args.seed, out=out, robot=args.robot)

    def Progress(line):
        print(line, file=sys.stderr, flush=True)

    RunBench(out, workers=args.workers, variants=("plan",), progress=Progress)
    RunBench(
        out,
        workers=args.workers,
        variants=tuple(args.variants),
        reaction_sample=args.reaction_sample,
        families=args.families,
        progress=Progress,
    )
    report = MakeBenchReport(out, out / "report")
    print(report.read_text().split("## Per family")[0])
    print(f"wrote {report}")


if __name__ == "__main__":
    main()
