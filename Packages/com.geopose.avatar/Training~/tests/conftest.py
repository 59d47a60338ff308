import os
import sys
from pathlib import Path

import pytest

TRAINING = Path(__file__).resolve().parents[1]          # Training~
REPO = TRAINING.parents[2]                               # the repository root
sys.path.insert(0, str(TRAINING))


@pytest.fixture(scope="session")
def mocap_dir() -> Path:
    d = Path(os.environ.get("GEOPOSE_DATA", REPO / ".." / "shared" / "mocap"))
    if not (d / "MANIFEST.tsv").is_file():
        pytest.skip(f"mocap data not found at {d} (set GEOPOSE_DATA)")
    return d
