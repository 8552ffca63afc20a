"""The commands of ``incapability``, in the order ``--help`` lists them."""

import dataclasses as dc
import importlib


@dc.dataclass(frozen=True)
class CommandInfo:
    """One command: its name, the module that implements it (with
    ``Add(subparsers)`` and ``Run(args)``) and its one-line summary."""

    name: str
    module: str
    summary: str

    def Load(self):
        return importlib.import_module(
            f"incapability.diagrams.cli.{self.module}"
        )


COMMANDS = (
    CommandInfo("robots", "robots", "list the built-in robots"),
    CommandInfo("tasks", "tasks", "list the built-in tasks"),
    CommandInfo("show", "show", "write a Meshcat HTML of a task's poses"),
    CommandInfo("plan", "plan", "plan the expressive attempt of a task"),
    CommandInfo(
        "compare", "compare", "every cost × distance on tasks (paper Sec. 4)"
    ),
    CommandInfo(
        "simulate", "simulate", "simulate a task and the robot's reaction"
    ),
    CommandInfo(
        "video", "video", "simulate a task and render the run as a video"
    ),
    CommandInfo("study", "study", "make or analyze a user study"),
    CommandInfo(
        "report", "report", "reproduce the paper's results in simulation"
    ),
    CommandInfo("plot", "plot", "figures of a simulate log"),
    CommandInfo(
        "sweep", "sweep", "the paper's λ × α grid for one cost and distance"
    ),
    CommandInfo(
        "bench", "bench", "a benchmark of generated incompletable tasks"
    ),
)
