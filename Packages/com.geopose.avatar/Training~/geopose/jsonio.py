"""Strict JSON for every file the training side writes: never the bare NaN / Infinity tokens
Python's json module emits by default (other parsers, C#'s among them, reject them).

Two writers, one per meaning of a non-finite number:
  dumps         refuses it (ValueError naming the field): golden vectors, dataset files —
                where a NaN is a bug upstream, it must stop the command, not travel in a file.
  dumps_report  writes it as null, "undefined": a metric over no frames (foot sliding of a
                clip without floor contact), the training loss before the first step.
"""
from __future__ import annotations

import json
import math

import numpy as np


def _plain(obj, path, null):
    if isinstance(obj, dict):
        return {k: _plain(v, f"{path}.{k}" if path else str(k), null) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v, f"{path}[{i}]", null) for i, v in enumerate(obj)]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist(), path, null)
    if isinstance(obj, (np.floating, float)) and not isinstance(obj, bool):
        v = float(obj)
        if not math.isfinite(v):
            if null:
                return None
            raise ValueError(f"{path or 'value'} is {v}: refusing to write a non-finite number")
        return v
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def dumps(obj, **kw) -> str:
    """json.dumps that raises ValueError naming the first non-finite number's field."""
    return json.dumps(_plain(obj, "", False), allow_nan=False, **kw)


def dumps_report(obj, **kw) -> str:
    """json.dumps with every non-finite number written as null (undefined)."""
    return json.dumps(_plain(obj, "", True), allow_nan=False, **kw)
