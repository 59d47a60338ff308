#!/usr/bin/env python3
"""Create a Unity .meta (fresh unique GUID) for every file and folder of the package that lacks one.

Unity ignores assets without a .meta in an immutable (git-installed) package, so every file and
folder outside `~` folders needs one. Idempotent: an existing .meta is never rewritten. Skips
hidden files/folders and anything inside a folder whose name ends in `~` (Unity does not import
those). Run from anywhere: `python3 tools/make_meta.py [package_dir]`; `--check` only reports.
"""
import argparse
import os
import subprocess
import sys
import uuid

PACKAGE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Packages", "com.geopose.avatar")

FOLDER = """fileFormatVersion: 2
guid: {guid}
folderAsset: yes
DefaultImporter:
  externalObjects: {{}}
  userData: 
  assetBundleName: 
  assetBundleVariant: 
"""

MONO = """fileFormatVersion: 2
guid: {guid}
MonoImporter:
  externalObjects: {{}}
  serializedVersion: 2
  defaultReferences: []
  executionOrder: 0
  icon: {{instanceID: 0}}
  userData: 
  assetBundleName: 
  assetBundleVariant: 
"""

TEXT = """fileFormatVersion: 2
guid: {guid}
TextScriptImporter:
  externalObjects: {{}}
  userData: 
  assetBundleName: 
  assetBundleVariant: 
"""

PACKAGE_MANIFEST = """fileFormatVersion: 2
guid: {guid}
PackageManifestImporter:
  externalObjects: {{}}
  userData: 
  assetBundleName: 
  assetBundleVariant: 
"""

ASMDEF = """fileFormatVersion: 2
guid: {guid}
AssemblyDefinitionImporter:
  externalObjects: {{}}
  userData: 
  assetBundleName: 
  assetBundleVariant: 
"""

DEFAULT = """fileFormatVersion: 2
guid: {guid}
DefaultImporter:
  externalObjects: {{}}
  userData: 
  assetBundleName: 
  assetBundleVariant: 
"""

TEXT_EXT = {".md", ".txt", ".json", ".csv", ".xml", ".html", ".htm", ".yaml", ".yml", ".bytes"}


def template_for(path):
    name = os.path.basename(path)
    ext = os.path.splitext(name)[1].lower()
    if name == "package.json":
        return PACKAGE_MANIFEST
    if ext == ".cs":
        return MONO
    if ext in (".asmdef", ".asmref"):
        return ASMDEF
    if ext == ".onnx":
        return None  # see below: let the importer write its own meta block
    if ext in TEXT_EXT:
        return TEXT
    return DEFAULT


def wanted(root):
    """Every file and folder under root that Unity imports (no hidden, no `~` folder, no .meta)."""
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith(".") and not d.endswith("~"))
        for d in dirnames:
            yield os.path.join(dirpath, d), True
        for f in sorted(filenames):
            if f.startswith(".") or f.endswith(".meta"):
                continue
            yield os.path.join(dirpath, f), False


def existing_guids(root):
    guids = set()
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames if not d.startswith(".") and not d.endswith("~")]
        for f in filenames:
            if f.endswith(".meta"):
                with open(os.path.join(dirpath, f), encoding="utf-8") as fh:
                    for line in fh:
                        if line.startswith("guid:"):
                            guids.add(line.split(":", 1)[1].strip())
    return guids


def fresh_guid(taken):
    while True:
        g = uuid.uuid4().hex
        if g not in taken:
            taken.add(g)
            return g


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("package", nargs="?", default=PACKAGE)
    ap.add_argument("--check", action="store_true", help="only list what lacks a .meta; exit 1 if any")
    ap.add_argument("--under", action="append", default=[], metavar="REL",
                    help="only paths under this package-relative path (repeatable); the folders above it get metas too")
    ap.add_argument("--tracked-only", action="store_true",
                    help="only files (and their folders) that git tracks: what a clean clone will contain")
    args = ap.parse_args(argv)
    root = os.path.abspath(args.package)
    if not os.path.isfile(os.path.join(root, "package.json")):
        print(f"make_meta: {root} has no package.json", file=sys.stderr)
        return 2
    taken = existing_guids(root)
    missing = []
    tracked = None
    if args.tracked_only:
        out = subprocess.run(["git", "ls-files", "-z", "."], cwd=root, capture_output=True, check=True).stdout
        tracked = set()
        for rel in out.decode("utf-8").split("\0"):
            if not rel:
                continue
            p = os.path.normpath(os.path.join(root, rel))
            while p.startswith(root + os.sep):
                tracked.add(p)
                p = os.path.dirname(p)
    limits = [os.path.normpath(os.path.join(root, u)) for u in args.under]
    for path, is_dir in wanted(root):
        if limits and not any(path == l or path.startswith(l + os.sep) or l.startswith(path + os.sep) for l in limits):
            continue
        if tracked is not None and os.path.normpath(path) not in tracked:
            continue
        meta = path + ".meta"
        if os.path.exists(meta):
            continue
        missing.append(meta)
        if args.check:
            continue
        template = FOLDER if is_dir else template_for(path)
        if template is None:
            template = ONNX_DEFAULT
        with open(meta, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(template.format(guid=fresh_guid(taken)))
    for m in missing:
        print(("missing " if args.check else "created ") + os.path.relpath(m, root))
    return 1 if (args.check and missing) else 0


# An .onnx meta written by hand cannot name the importer script's GUID (it belongs to the
# inference package), so the model gets a DefaultImporter-free minimal meta: guid only. Unity
# keeps the GUID and fills in the ScriptedImporter block when it imports the model.
ONNX_DEFAULT = """fileFormatVersion: 2
guid: {guid}
"""

if __name__ == "__main__":
    sys.exit(main())
