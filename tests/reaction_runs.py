"""Reaction runs simulated once per test session (per pytest-xdist
worker) and shared by the tests that read them (``conftest.py``'s
``reaction_runs`` fixture; a module that calls from a helper or a
parametrization imports ``RUNS``)."""

import dataclasses as dc
import inspect

from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
from incapability.diagrams.reaction import (
    MakeReactionDiagram,
    ReactionOptions,
)
from incapability.diagrams.reaction_run import ReactionRun, RunReaction

# The xdist group of the tests that read the five tasks' default runs:
# ``make test`` distributes with ``--dist loadgroup``, so they run on one
# worker and share its runs.
DEFAULT_RUNS = "default_runs"


class ReactionRuns:
    """``RunReaction(scenario, **kwargs)``, simulated once per distinct
    (scenario, keywords) and kept for the session.

    The key is the ``repr`` of the scenario and of every argument of
    MakeReactionDiagram, defaults filled in: they are dataclasses, names
    and flags, whose ``repr`` lists every field, so two calls share a run
    only when they ask for the same one (``capable=False`` said or not,
    ``baseline=`` or the same baseline in ``options``).
    The records are shared: a test must not change the run it is given."""

    def __init__(self):
        self._runs: dict[str, ReactionRun] = {}
        self._logs: dict[str, dict] = {}

    @staticmethod
    def _Key(scenario, kwargs) -> str:
        arguments = inspect.signature(MakeReactionDiagram).bind(
            scenario, **kwargs
        )
        arguments.apply_defaults()
        named = arguments.arguments
        # As MakeReactionDiagram reads them: options default to
        # ReactionOptions(), and a baseline overrides the sequencer's.
        options = named["options"] or ReactionOptions()
        if named["baseline"] is not None:
            options = dc.replace(
                options,
                sequencer=dc.replace(
                    options.sequencer, baseline=named["baseline"]
                ),
            )
        named.update(options=options, baseline=None)
        return repr(sorted(named.items()))

    def Run(self, scenario, **kwargs) -> ReactionRun:
        """The run of ``scenario`` (a Scenario) with MakeReactionDiagram's
        keywords ``kwargs``."""
        key = self._Key(scenario, kwargs)
        if key not in self._runs:
            self._runs[key] = RunReaction(scenario, **kwargs)
        return self._runs[key]

    def Log(self, scenario, **kwargs) -> dict:
        """The run's simulate log (``ReactionRunToJson``), written once."""
        key = self._Key(scenario, kwargs)
        if key not in self._logs:
            self._logs[key] = ReactionRunToJson(self.Run(scenario, **kwargs))
        return self._logs[key]


RUNS = ReactionRuns()
