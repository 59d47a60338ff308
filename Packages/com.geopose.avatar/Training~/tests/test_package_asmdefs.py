"""The package's assembly definitions are consistent with the code they compile.

Unity sets a `versionDefines` symbol only inside the assembly whose asmdef declares it, so a file
that tests `#if GEOPOSE_SENTIS` in an assembly that does not declare it silently compiles to
nothing. The dotnet facade check defines the symbols globally and cannot see that; this test can.
Self-contained: no fixtures, no imports from the geopose package.
"""
import json
import os
import re

PACKAGE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SYMBOL = re.compile(r"\b(GEOPOSE_[A-Z_]+)\b")
# Symbols set by the asmdefs' versionDefines; anything else GEOPOSE_* would be a typo.
KNOWN = {"GEOPOSE_INFERENCE_ENGINE", "GEOPOSE_SENTIS", "GEOPOSE_XR_CORE_UTILS", "GEOPOSE_NETCODE",
         "GEOPOSE_HAS_INFERENCE_ENGINE", "GEOPOSE_HAS_SENTIS"}  # the last two: any version (Editor/PackageCheck)


def _asmdefs():
    found = {}
    for dirpath, dirnames, filenames in os.walk(PACKAGE):
        dirnames[:] = [d for d in dirnames if not d.startswith(".") and d not in ("Training~", "Documentation~")]
        for f in filenames:
            if f.endswith(".asmdef"):
                with open(os.path.join(dirpath, f), encoding="utf-8") as fh:
                    found[dirpath] = (f, json.load(fh))
    return found


def _owner(path, asmdefs):
    d = os.path.dirname(path)
    while d.startswith(PACKAGE):
        if d in asmdefs:
            return d
        d = os.path.dirname(d)
    return None


def _sources():
    for dirpath, dirnames, filenames in os.walk(PACKAGE):
        dirnames[:] = [d for d in dirnames if not d.startswith(".") and d not in ("Training~",)]
        for f in filenames:
            if f.endswith(".cs"):
                yield os.path.join(dirpath, f)


def test_asmdefs_parse_and_names_are_unique():
    names = [a["name"] for _, a in _asmdefs().values()]
    assert names, "no asmdef found"
    assert len(names) == len(set(names)), names


def test_every_source_file_belongs_to_an_asmdef():
    asmdefs = _asmdefs()
    orphans = [os.path.relpath(p, PACKAGE) for p in _sources() if _owner(p, asmdefs) is None]
    assert not orphans, "C# files outside any asmdef (they would land in Assembly-CSharp): " + ", ".join(orphans)


def test_every_conditional_symbol_is_declared_by_the_files_own_assembly():
    asmdefs = _asmdefs()
    missing = []
    for path in _sources():
        with open(path, encoding="utf-8") as fh:
            used = set()
            for line in fh:
                s = line.strip()
                if s.startswith("#if") or s.startswith("#elif"):
                    used |= set(SYMBOL.findall(s))
        if not used:
            continue
        owner = _owner(path, asmdefs)
        asm = asmdefs[owner][1]
        declared = {v["define"] for v in asm.get("versionDefines", [])}
        for sym in sorted(used):
            assert sym in KNOWN, "%s: unknown symbol %s" % (os.path.relpath(path, PACKAGE), sym)
            if sym not in declared:
                missing.append("%s uses %s, %s does not declare it" % (os.path.relpath(path, PACKAGE), sym, asm["name"]))
    assert not missing, "\n".join(missing)


def test_files_using_the_inference_namespaces_are_in_assemblies_referencing_both():
    asmdefs = _asmdefs()
    wrong = []
    for path in _sources():
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
        if "using Unity.InferenceEngine;" not in text and "using Unity.Sentis;" not in text:
            continue
        asm = asmdefs[_owner(path, asmdefs)][1]
        declared = {v["define"] for v in asm.get("versionDefines", [])}
        if not ({"Unity.InferenceEngine", "Unity.Sentis"} <= set(asm["references"])
                and {"GEOPOSE_INFERENCE_ENGINE", "GEOPOSE_SENTIS"} <= declared):
            wrong.append("%s (%s)" % (os.path.relpath(path, PACKAGE), asm["name"]))
    assert not wrong, "inference code in an assembly without both references and both defines: " + ", ".join(wrong)


def test_core_has_no_engine_references():
    core = [a for _, a in _asmdefs().values() if a["name"] == "GeoPose.Core"]
    assert core and core[0].get("noEngineReferences") is True


def test_test_assemblies_use_the_test_framework_settings():
    for _, (f, asm) in _asmdefs().items():
        if ".Tests" not in asm["name"]:
            continue
        assert asm.get("overrideReferences") is True, f
        assert "nunit.framework.dll" in asm.get("precompiledReferences", []), f
        assert asm.get("autoReferenced") is False, f
        assert "UNITY_INCLUDE_TESTS" in asm.get("defineConstraints", []), f
        assert "UnityEngine.TestRunner" in asm["references"] and "UnityEditor.TestRunner" in asm["references"], f


def test_assemblies_using_netcode_reference_unity_collections():
    # FastBufferWriter.WriteBytesSafe has an overload taking Unity.Collections.NativeList<byte>:
    # any call resolves against it, so Unity fails with CS0012 without the reference.
    for _, (f, asm) in _asmdefs().items():
        if "Unity.Netcode.Runtime" in asm["references"]:
            assert "Unity.Collections" in asm["references"], f


def test_the_package_check_compiles_whatever_is_installed():
    # It must speak when the GeoPose assemblies do not compile: no references, no constraints.
    check = [a for _, a in _asmdefs().values() if a["name"] == "GeoPose.Avatar.Editor.PackageCheck"]
    assert check, "Editor/PackageCheck asmdef missing"
    assert check[0]["references"] == [] and check[0]["defineConstraints"] == []
    assert check[0]["includePlatforms"] == ["Editor"]
