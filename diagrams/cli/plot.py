"""``incapability plot``: figures of a simulate log's run."""

from pathlib import Path


def Add(parser):
    parser.add_argument("log", help="a JSON log from simulate --log")
    parser.add_argument("--out", required=True, help="output directory")


def Run(args) -> int:
    from incapability.diagrams.outputs.io import (
        WriteAtomically,
        WrittenTogether,
    )
    from incapability.diagrams.outputs.plots import BodyPathsPng, TimelinePng
    from incapability.diagrams.outputs.reaction_log import LoadReactionRun
    from incapability.models import InputError

    run = LoadReactionRun(args.log)
    out = Path(args.out)
    try:
        pngs = (
            ("timeline.png", TimelinePng(run)),
            ("body_paths.png", BodyPathsPng(run)),
        )
    except InputError as e:
        raise InputError(f"{args.log}: {e}") from None
    with WrittenTogether():
        paths = [WriteAtomically(out / name, png) for name, png in pngs]
    for path in paths:
        print(f"wrote {path}")
    return 0
