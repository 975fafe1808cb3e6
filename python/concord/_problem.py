"""A problem given to the design and simulation calls: a path or a dict, with overrides."""

import json
import math
import os


def _flow(value):
    """A Python value as YAML flow text for a --set override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError(f"set: values must be finite, got {value!r}")
        return repr(value)
    if hasattr(value, "tolist"):
        value = value.tolist()
    return json.dumps(value)


def problem_source(problem, sets, extra=None):
    """(source, is_path, sets) for _concord._design: a path or the JSON text of a dict."""
    if isinstance(problem, (str, os.PathLike)):
        source, is_path = os.fspath(problem), True
    elif isinstance(problem, dict):
        try:
            source = json.dumps(problem, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise ValueError(f"problem: the dict must be JSON data (numbers, strings, lists, dicts): {e}") from None
        is_path = False
    else:
        raise TypeError(f"problem must be a path (str, os.PathLike) or a dict, got {type(problem).__name__}")
    overrides = []
    if sets is not None:
        if not isinstance(sets, dict):
            raise TypeError(f"set must be a dict {{path: value}}, got {type(sets).__name__}")
        for k, v in sets.items():
            if not isinstance(k, str):
                raise TypeError(f"set: keys must be field paths (str), got {type(k).__name__}")
            overrides.append(f"{k}={_flow(v)}")
    for k, v in (extra or {}).items():
        if v is not None:
            overrides.append(f"{k}={_flow(v)}")
    return source, is_path, overrides
