"""The robots, the task scenes, and the scenario schema.

Everything here is data (SDFormat, YAML: a robot is its description in
``robots/``, see ``robot.py``) plus the few functions that locate it.
Model files are found through the package map: ``PackageXml()`` is the
``package.xml`` of the ROS-style package ``incapability``, so that
``package://incapability/pr2_like.sdf`` resolves offline.
"""

from pathlib import Path


class InputError(ValueError):
    """Bad input (a scenario, an option): the message says what is wrong.
    The command line reports these with exit code 2 and no traceback."""


_HERE = Path(__file__).resolve().parent


def PackageXml() -> str:
    """Returns the path of the ``package.xml`` that maps ``incapability``."""
    return str(_HERE / "package.xml")


def TasksFile() -> str:
    """Returns the path of the YAML file holding the built-in tasks."""
    return str(_HERE / "tasks.yaml")


def ResolveUrl(url: str) -> str:
    """Maps a ``package://incapability/...`` URL to a file path.

    Plain paths are returned unchanged.
    """
    prefix = "package://incapability/"
    if url.startswith(prefix):
        return str(_HERE / url[len(prefix) :])
    return url
