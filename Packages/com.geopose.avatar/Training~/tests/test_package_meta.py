"""Every file and folder Unity imports from the package has a .meta with a unique, well-formed GUID.

An installed (git) package is immutable: Unity ignores an asset without a .meta, and two assets
with one GUID break references. Folders ending in `~` and hidden entries are not imported and
need none. Self-contained: no fixtures, no imports from the geopose package.
"""
import os
import re

PACKAGE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
GUID = re.compile(r"^guid: ([0-9a-f]{32})\s*$", re.M)


def _imported(root):
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames if not d.startswith(".") and not d.endswith("~")]
        for d in dirnames:
            yield os.path.join(dirpath, d)
        for f in filenames:
            if not f.startswith(".") and not f.endswith(".meta"):
                yield os.path.join(dirpath, f)


def _metas(root):
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames if not d.startswith(".") and not d.endswith("~")]
        for f in filenames:
            if f.endswith(".meta"):
                yield os.path.join(dirpath, f)


def test_package_root_is_found():
    assert os.path.isfile(os.path.join(PACKAGE, "package.json")), PACKAGE


def test_every_imported_file_and_folder_has_a_meta():
    missing = [os.path.relpath(p, PACKAGE) for p in _imported(PACKAGE) if not os.path.isfile(p + ".meta")]
    assert not missing, "no .meta for (run tools/make_meta.py): " + ", ".join(sorted(missing))


def test_guids_are_well_formed_and_unique():
    seen = {}
    bad = []
    for meta in _metas(PACKAGE):
        with open(meta, encoding="utf-8") as fh:
            found = GUID.findall(fh.read())
        rel = os.path.relpath(meta, PACKAGE)
        if len(found) != 1:
            bad.append(rel)
            continue
        seen.setdefault(found[0], []).append(rel)
    assert not bad, "no single 32-hex guid line in: " + ", ".join(sorted(bad))
    dup = {g: p for g, p in seen.items() if len(p) > 1}
    assert not dup, "duplicate GUIDs: " + repr(dup)


def test_no_orphan_metas():
    orphans = [os.path.relpath(m, PACKAGE) for m in _metas(PACKAGE) if not os.path.exists(m[: -len(".meta")])]
    assert not orphans, "orphan .meta files: " + ", ".join(sorted(orphans))


def test_folder_metas_say_folder_asset():
    wrong = []
    for meta in _metas(PACKAGE):
        target = meta[: -len(".meta")]
        with open(meta, encoding="utf-8") as fh:
            is_folder_meta = "folderAsset: yes" in fh.read()
        if os.path.isdir(target) != is_folder_meta:
            wrong.append(os.path.relpath(meta, PACKAGE))
    assert not wrong, "folderAsset flag disagrees with the target: " + ", ".join(sorted(wrong))


def test_no_meta_inside_tilde_folders_is_needed_or_shipped():
    # Unity never imports `~` folders; a .meta there is a leftover that confuses readers.
    stray = []
    for dirpath, dirnames, filenames in os.walk(PACKAGE):
        dirnames[:] = [d for d in dirnames if d not in (".git", "__pycache__")]
        parts = os.path.relpath(dirpath, PACKAGE).split(os.sep)
        if any(p.endswith("~") for p in parts):
            stray += [os.path.join(dirpath, f) for f in filenames if f.endswith(".meta")]
    assert not stray, "metas inside ~ folders: " + ", ".join(sorted(os.path.relpath(s, PACKAGE) for s in stray))


def test_the_package_carries_no_training_checkpoints():
    # A git-URL install downloads the whole package folder: the checkpoints live in the repository's
    # top-level checkpoints/ (README), the package keeps what Unity runs and what reproduces it.
    heavy = [os.path.relpath(os.path.join(d, f), PACKAGE) for d, _, files in os.walk(PACKAGE) for f in files
             if f.endswith((".pt", ".pth", ".ckpt"))]
    assert not heavy, "checkpoints inside the package: " + ", ".join(sorted(heavy))
