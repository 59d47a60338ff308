"""tools/docs.py fails on a stale measured number, on an unlisted number and on a stale ledger
line, and `make docs` rewrites spans from their sources (a temporary repository layout)."""
import importlib.util
import json
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


@pytest.fixture()
def docs(tmp_path, monkeypatch):
    spec = importlib.util.spec_from_file_location("docs_under_test", HERE / "docs.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    root = tmp_path
    pkg = root / "Packages" / "com.geopose.avatar"
    (pkg / "Documentation~" / "evaluation").mkdir(parents=True)
    (root / "tools").mkdir()
    (pkg / "Documentation~" / "evaluation" / "report-heldout.json").write_text(
        json.dumps({"frames": 25828, "methods": {"geopose-streaming": {"all": {"mpjpe": 7.8947}}}}))
    (pkg / "Settings.cs").write_text("public float ControllerToWrist = 0.08f;\n")
    (pkg / "Documentation~" / "benchmarks.md").write_text(f"Command: `{mod.GENERATED['benchmarks.md']}`\n\n"
                                                         "| backend | mode | ms |\n|---|---|---|\n| managed | streaming | 0.0862 |\n")
    monkeypatch.setattr(mod, "ROOT", root)
    monkeypatch.setattr(mod, "DOCS", pkg / "Documentation~")
    monkeypatch.setattr(mod, "LEDGER", root / "tools" / "docs-ledger.txt")
    monkeypatch.setattr(mod, "ALIASES", {"heldout": (pkg / "Documentation~" / "evaluation" / "report-heldout.json", "make evaluate")})
    mod._cache.clear()
    return mod, root


def write(root, text, ledger=""):
    (root / "README.md").write_text(text)
    (root / "tools" / "docs-ledger.txt").write_text(ledger)


def test_a_page_of_sourced_and_ledgered_numbers_passes(docs):
    mod, root = docs
    write(root, "MPJPE <!--m:heldout:methods.geopose-streaming.all.mpjpe:.2f-->7.89<!--/m--> cm over "
                "<!--m:heldout:frames:,-->25,828<!--/m--> frames; a command's setting is `code 12`\n"
                "A 40-byte packet.\n"
                "Wrist <!--m:code:Packages/com.geopose.avatar/Settings.cs:ControllerToWrist-->0.08<!--/m--> m, "
                "<!--m:table:benchmarks.md:managed|streaming:3-->0.0862<!--/m--> ms\n",
          "README.md\tA 40-byte packet.\n")
    assert mod.check() == []


def test_a_stale_measurement_fails_and_make_docs_rewrites_it(docs):
    mod, root = docs
    write(root, "MPJPE <!--m:heldout:methods.geopose-streaming.all.mpjpe:.2f-->7.52<!--/m--> cm\n")
    problems = mod.check()
    assert problems == ["README.md:1: '7.52' is stale: heldout:methods.geopose-streaming.all.mpjpe:.2f is now '7.89' (run `make docs`)"]
    mod.regenerate()
    assert "-->7.89<!--" in (root / "README.md").read_text()
    assert mod.check() == []


def test_an_unsourced_number_fails(docs):
    mod, root = docs
    write(root, "The eyes are 0.62 cm from the HMD.\n")
    assert mod.check() == ["README.md:1: a number outside a measured span on a line the ledger does not list: "
                           "'The eyes are 0.62 cm from the HMD.'"]


def test_a_ledger_line_no_longer_on_its_page_fails(docs):
    mod, root = docs
    write(root, "No numbers here.\n", "README.md\tThe SDK 8+ is required.\n")
    assert mod.check() == ["tools/docs-ledger.txt:1: no longer on README.md: 'The SDK 8+ is required.'"]


def test_a_bad_source_is_named(docs):
    mod, root = docs
    write(root, "x <!--m:heldout:methods.nope.all.mpjpe:.2f-->1<!--/m-->\n")
    assert mod.check()[0].startswith("README.md:1: span source 'heldout:methods.nope.all.mpjpe:.2f': ")


def test_the_repositorys_pages_pass():
    spec = importlib.util.spec_from_file_location("docs_repo", HERE / "docs.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.check() == []
