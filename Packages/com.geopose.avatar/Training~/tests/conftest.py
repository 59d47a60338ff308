import os
import sys
from pathlib import Path

import pytest

TRAINING = Path(__file__).resolve().parents[1]          # Training~
REPO = TRAINING.parents[2]                               # the repository root
sys.path.insert(0, str(TRAINING))

# On a developer's machine a test whose data is missing skips; in CI (CI=true, as CI services
# set it) nothing may pass silently: every skip is reported as a failure with its reason.
IN_CI = os.environ.get("CI", "").strip().lower() in ("1", "true", "yes")


def pytest_configure(config):
    config.addinivalue_line("markers", "limit(seconds): time limit of one hostile-input case (test_hostile.py)")
    config.addinivalue_line("markers", "slow: runs over every shared file (minutes); only with --slow")


def pytest_addoption(parser):
    parser.addoption("--slow", action="store_true", help="also run the tests marked slow")


def pytest_collection_modifyitems(config, items):
    """Slow tests are deselected (not skipped, which CI=true would fail) unless --slow is given."""
    if config.getoption("--slow"):
        return
    slow = [i for i in items if i.get_closest_marker("slow")]
    if slow:
        config.hook.pytest_deselected(items=slow)
        items[:] = [i for i in items if not i.get_closest_marker("slow")]


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    rep = outcome.get_result()
    if IN_CI and rep.skipped and not hasattr(rep, "wasxfail"):
        reason = rep.longrepr[2] if isinstance(rep.longrepr, tuple) else str(rep.longrepr)
        rep.outcome = "failed"
        rep.longrepr = f"skipped under CI=true, where every test must run: {reason}"


@pytest.fixture(scope="session")
def mocap_dir() -> Path:
    d = Path(os.environ.get("GEOPOSE_DATA", REPO / ".." / "shared" / "mocap"))
    if not (d / "MANIFEST.tsv").is_file():
        why = f"mocap data not found at {d} (set GEOPOSE_DATA to the mocap folder)"
        if IN_CI:
            pytest.fail(why, pytrace=False)
        pytest.skip(why)
    return d


SMALL_FILES = ["cmu/asf-amc/08/08_01.amc.gz", "cmu/asf-amc/08/08.asf", "cmu/bvh-cgspeed/08/08_01.bvh.gz",
               "cmu/bvh-daz/08_01.bvh.gz", "cmu/asf-amc/08/08_02.amc.gz", "cmu/bvh-cgspeed/02/02_01.bvh.gz",
               "hdm05/asf/HDM_bd.asf", "hdm05/amc/HDM_bd_depositFloorR_001_120.amc.gz"]


@pytest.fixture(scope="session")
def small_mocap(mocap_dir, tmp_path_factory) -> Path:
    """A few real clips (one trial in three formats) plus one broken file, in a temporary folder."""
    import gzip
    import shutil
    root = tmp_path_factory.mktemp("mocap")
    for f in SMALL_FILES:
        (root / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(mocap_dir / f, root / f)
    shutil.copy(mocap_dir / "MANIFEST.tsv", root / "MANIFEST.tsv")
    text = gzip.open(mocap_dir / "cmu/bvh-cgspeed/02/02_02.bvh.gz", "rt").read()
    (root / "cmu/bvh-cgspeed/02/02_02.bvh").write_text(text[: len(text) // 2] + "\n1.0 2.0 abc\n")
    return root


@pytest.fixture(scope="session")
def small_dataset(small_mocap, tmp_path_factory):
    """(folder, summary) of `prepare` over small_mocap."""
    from geopose.dataset import prepare
    out = tmp_path_factory.mktemp("dataset")
    return out, prepare(small_mocap, out, workers=1, progress=False)
