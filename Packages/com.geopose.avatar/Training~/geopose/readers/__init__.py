"""Mocap readers: BVH (cgspeed MotionBuilder / 3ds Max / Daz namings) and ASF+AMC (CMU, HDM05)
into SourceMotion on the 22 canonical points, Unity space, metres, resampled to 60 Hz."""
from __future__ import annotations

from pathlib import Path

from ..errors import MocapError
from .motion import SourceMotion
from .namings import CANONICAL, detect_naming

__all__ = ["load_motion", "SourceMotion", "detect_naming", "MocapError", "CANONICAL"]


def load_motion(path, asf_path=None, target_fps: float = 60.0, keep_tpose: bool = False,
                amc_fps: float = 120.0) -> SourceMotion:
    """Read one clip (.bvh / .amc, plain or .gz). An AMC's skeleton is ``asf_path`` or the ASF
    found beside it (see asf_amc.find_asf). Raises MocapError (file, line, reason) on bad input,
    including input beyond the bounds in readers.motion (text size, rate, duration, values)."""
    from .motion import check_rate
    check_rate(str(path), None, target_fps, "target rate")
    name = Path(path).name.lower()
    if name.endswith(".gz"):
        name = name[:-3]
    try:
        if name.endswith(".bvh"):
            from .bvh import load_bvh
            return load_bvh(path, target_fps=target_fps, keep_tpose=keep_tpose)
        if name.endswith(".amc"):
            from .asf_amc import load_asf_amc
            return load_asf_amc(path, asf_path=asf_path, target_fps=target_fps,
                                keep_tpose=keep_tpose, amc_fps=amc_fps)
    except MocapError:
        raise
    except Exception as e:  # never a bare exception out of a reader
        raise MocapError(str(path), None, f"{type(e).__name__}: {e}") from e
    raise MocapError(str(path), None, "unknown mocap format (expected .bvh or .amc, maybe .gz)")
