"""Shared by the tests that compare logs: a log without its wall-clock
times."""


def Timeless(value):
    """The log without wall-clock durations (keys ending in time_s or
    _wall_s), at any depth."""
    if isinstance(value, dict):
        return {
            k: Timeless(v)
            for k, v in value.items()
            if not (k.endswith("time_s") or k.endswith("_wall_s"))
        }
    if isinstance(value, list):
        return [Timeless(v) for v in value]
    return value
