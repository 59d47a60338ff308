"""One progress bar helper for the long commands (tqdm on stderr, or nothing)."""
from __future__ import annotations

import sys


class _NoBar:
    def update(self, n=1):
        pass

    def close(self):
        pass


def bar(total: int, desc: str, unit: str, enabled: bool = True, initial: int = 0):
    if not enabled:
        return _NoBar()
    try:
        from tqdm import tqdm
    except ImportError:
        return _NoBar()
    return tqdm(total=total, initial=initial, desc=desc, unit=unit, file=sys.stderr, mininterval=2)
