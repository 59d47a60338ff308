"""The one error type the mocap readers raise: it names the file, the line (when known) and why."""
from __future__ import annotations

from typing import Optional


class MocapError(Exception):
    """A mocap file that cannot be read. ``str()`` is ``FILE:LINE: REASON`` (``FILE: REASON``
    when no line applies, for example a missing skeleton file)."""

    def __init__(self, file: str, line: Optional[int], reason: str):
        self.file = str(file)
        self.line = line
        self.reason = reason
        super().__init__(str(self))

    def __str__(self) -> str:
        if self.line is None:
            return f"{self.file}: {self.reason}"
        return f"{self.file}:{self.line}: {self.reason}"

    def __reduce__(self):  # picklable across worker processes
        return (MocapError, (self.file, self.line, self.reason))


# Exit codes of `python3 -m geopose` (the same meanings as the replay CLI's; Documentation~/index.md,
# "Exit codes"). argparse's own usage errors are 2 as well.
EXIT_REFUSED = 2    # input, argument or output place that cannot give a true result: named, nothing written
EXIT_WARNING = 3    # the outputs were written, but a WARNING line says why they are doubtful
EXIT_INTERNAL = 70  # a bug: a traceback, never a refusal
