"""Hostile input for the training side, generated here (nothing big is committed): mocap mutated
from a hand-written clip (tests/synthetic_mocap.py: channels, frame times, units, values,
truncation, damaged and bomb gzip), prepare's output folder, damaged checkpoints (a pickle that
runs code, a non-dict, missing or mistyped keys, NaN weights) and the JSON the commands write.

Each case asserts the exact outcome: a MocapError naming the file and the line the mutation is on
(found by searching the mutated text, not by asking the reader), or a SystemExit naming the
checkpoint and the tensor or field. Every case is time-bounded (SIGALRM; the memory-hungry ones
also run in a subprocess under an address-space cap), so a hang or a runaway allocation fails
the test instead of stalling CI. Needs no mocap data.
"""
import gzip
import json
import math
import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

import synthetic_mocap as S
from geopose.errors import MocapError
from geopose.readers import load_motion
from geopose.readers import motion as M

TRAINING = Path(__file__).resolve().parents[1]
LIMIT_S = 30


@pytest.fixture(autouse=True)
def time_limit(request):
    """Fail a case that runs longer than its limit (default LIMIT_S, or @pytest.mark.limit(s))."""
    if not hasattr(signal, "SIGALRM"):
        yield
        return
    mark = request.node.get_closest_marker("limit")
    limit = mark.args[0] if mark else LIMIT_S

    def on_alarm(signum, frame):
        raise TimeoutError(f"{request.node.name}: no outcome within {limit} s (a hang?)")

    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(limit)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


# --- mocap ------------------------------------------------------------------------------------

BVH = S.bvh_lines()
FIRST = S.first_frame_index(BVH)            # 0-based index of the first frame line
FRAME_TIME = FIRST - 1                      # 0-based index of "Frame Time:"
FRAMES_LINE = FIRST - 2


def _index(lines, start):
    return next(i for i, l in enumerate(lines) if l.strip().startswith(start))


def _set(lines, k, text):
    out = list(lines)
    out[k] = text
    return out


def _frame_value(lines, k, col, text):
    toks = lines[k].split()
    toks[col] = text
    return _set(lines, k, " ".join(toks))


def expect(path, line, *words, **kw):
    """load_motion(path) raises MocapError at FILE:LINE whose reason holds every word."""
    with pytest.raises(MocapError) as e:
        load_motion(path, **kw)
    err = e.value
    assert err.file == str(path), str(err)
    assert err.line == line, str(err)
    assert str(err).startswith(f"{path}:{line}: " if line is not None else f"{path}: "), str(err)
    for w in words:
        assert w in err.reason, str(err)
    assert str(err).isprintable(), repr(str(err))        # never raw control characters
    return err


def _scale_offsets(lines, f):
    out = []
    for l in lines:
        if l.strip().startswith("OFFSET"):
            indent = l[: len(l) - len(l.lstrip())]
            l = indent + "OFFSET " + " ".join(f"{float(v) * f:.5f}" for v in l.split()[1:])
        out.append(l)
    return out


N_CHANNELS = len(BVH[FIRST].split())
CHANNELS_ROOT = _index(BVH, "CHANNELS 6")
CHANNELS_JOINT = _index(BVH, "CHANNELS 3")
OFFSET_JOINT = [i for i, l in enumerate(BVH) if l.strip().startswith("OFFSET")][3]

# (case, mutated lines, 1-based line of the error, words of the reason)
BVH_CASES = [
    ("negative-channel-count", _set(BVH, CHANNELS_JOINT, "CHANNELS -2 Zrotation Yrotation"), CHANNELS_JOINT + 1,
     ["channel count -2"]),
    ("root-negative-channels", _set(BVH, CHANNELS_ROOT, "CHANNELS -6"), CHANNELS_ROOT + 1, ["channel count -6"]),
    ("seven-channels", _set(BVH, CHANNELS_JOINT, "CHANNELS 7 Zrotation Yrotation Xrotation Xposition Yposition "
                                                 "Zposition Zrotation"), CHANNELS_JOINT + 1, ["channel count 7"]),
    ("huge-channel-count", _set(BVH, CHANNELS_JOINT, "CHANNELS 99999999999 Zrotation"), CHANNELS_JOINT + 1,
     ["channel count 99999999999"]),
    ("channel-count-not-a-number", _set(BVH, CHANNELS_JOINT, "CHANNELS 3.5 Zrotation Yrotation Xrotation"),
     CHANNELS_JOINT + 1, ["bad channel count"]),
    ("repeated-channel", _set(BVH, CHANNELS_JOINT, "CHANNELS 3 Zrotation Zrotation Xrotation"), CHANNELS_JOINT + 1,
     ["repeated channel"]),
    ("unknown-channel", _set(BVH, CHANNELS_JOINT, "CHANNELS 3 Zrotation Wrotation Xrotation"), CHANNELS_JOINT + 1,
     ["unknown channel 'Wrotation'"]),
    ("more-channels-than-values", _set(BVH, CHANNELS_JOINT, "CHANNELS 4 Zrotation Yrotation Xrotation Xposition"),
     FIRST + 1, [f"{N_CHANNELS} values, expected {N_CHANNELS + 1} channels"]),
    ("offset-nan", _set(BVH, OFFSET_JOINT, "OFFSET nan 0 0"), OFFSET_JOINT + 1, ["offset 'nan'"]),
    ("offset-1e308", _set(BVH, OFFSET_JOINT, "OFFSET 1e308 0 0"), OFFSET_JOINT + 1, ["offset '1e308'"]),
    ("offset-inf", _set(BVH, OFFSET_JOINT, "OFFSET 0 -inf 0"), OFFSET_JOINT + 1, ["offset '-inf'"]),
    ("frame-value-1e308", _frame_value(BVH, FIRST + 40, 1, "1e308"), FIRST + 41, ["'1e308'", "beyond"]),
    ("frame-value-1e8", _frame_value(BVH, FIRST + 40, 20, "1e8"), FIRST + 41, ["'1e8'", "beyond"]),
    ("frame-value-nan", _frame_value(BVH, FIRST + 7, 5, "nan"), FIRST + 8, ["not a finite number: 'nan'"]),
    ("frame-value-inf", _frame_value(BVH, FIRST + 7, 5, "-inf"), FIRST + 8, ["not a finite number: '-inf'"]),
    ("frame-value-garbled", _frame_value(BVH, FIRST + 9, 12, "1.2.3e"), FIRST + 10, ["'1.2.3e'"]),
    ("empty-line-in-frames", _set(BVH, FIRST + 50, ""), FIRST + 51, ["empty line"]),
    ("truncated-mid-line", BVH[:FIRST + 100] + [" ".join(BVH[FIRST + 100].split()[:9])], FIRST + 101,
     ["truncated"]),
    ("truncated-at-line-end", BVH[:FIRST + 100], FIRST + 100, ["header says 241", "truncated"]),
    ("truncated-in-hierarchy", BVH[:30], 30, ["MOTION"]),
    ("more-frames-than-declared", BVH + [BVH[FIRST + 3]], FIRST + S.FRAMES + 1, ["more frame lines"]),
    ("frame-count-negative", _set(BVH, FRAMES_LINE, "Frames: -5"), FRAMES_LINE + 1, ["bad frame count -5"]),
    ("frame-count-zero", _set(BVH, FRAMES_LINE, "Frames: 0"), FRAMES_LINE + 1, ["bad frame count 0"]),
    ("frame-count-fraction", _set(BVH, FRAMES_LINE, "Frames: 2.5"), FRAMES_LINE + 1, ["bad frame count 2.5"]),
    ("frame-count-inf", _set(BVH, FRAMES_LINE, "Frames: inf"), FRAMES_LINE + 1, ["bad frame count inf"]),
    ("frame-count-nan", _set(BVH, FRAMES_LINE, "Frames: nan"), FRAMES_LINE + 1, ["bad frame count nan"]),
    ("frame-count-1e308", _set(BVH, FRAMES_LINE, "Frames: 1e308"), FRAME_TIME + 1, ["longer than 900 s"]),
    ("frame-time-missing", _set(BVH, FRAME_TIME, "Frame Tme: 0.0083333"), FRAME_TIME + 1, ["expected 'Frame Time:'"]),
    ("frame-time-garbled", _set(BVH, FRAME_TIME, "Frame Time: fast"), FRAME_TIME + 1, ["not a number: 'fast'"]),
    ("units-times-ten", _scale_offsets(BVH, 10.0), 2, ["standing height", "1.4-2.0"]),
    ("empty-file", [], 1, ["no MOTION section"]),
    ("no-hierarchy-keyword", BVH[1:], 1, ["expected HIERARCHY"]),
    ("unbalanced-brace", _set(BVH, 2, "}"), 3, ["unbalanced '}'"]),
    ("hierarchy-of-200001-tokens", BVH[:5] + ["{ " * 200_001] + BVH[5:], 6, ["longer than 100000 tokens"]),
]
# every implausible Frame Time: too slow (the "10 s" that made 278 frames 165,601 and 1.6 GB; 100
# exhausted memory), too fast, zero, negative, infinite (1000, 1e6 and inf raised ZeroDivisionError)
for ft in ("10", "100", "1000", "1e6", "inf", "-inf", "nan", "0", "-0.0083", "0.0001", "1.5"):
    BVH_CASES.append((f"frame-time-{ft}", _set(BVH, FRAME_TIME, f"Frame Time: {ft}"), FRAME_TIME + 1,
                      ["outside 0.001-1 s"]))


@pytest.mark.parametrize("name,lines,line,words", BVH_CASES, ids=[c[0] for c in BVH_CASES])
def test_bvh_mutation_names_file_and_line(tmp_path, name, lines, line, words):
    expect(S.write(tmp_path / f"{name}.bvh", lines), line, *words)


def test_the_unmutated_clip_loads_in_both_formats(tmp_path):
    clips = S.write_clips(tmp_path)
    for k in ("bvh", "amc"):
        m = load_motion(clips[k])
        assert m.positions.shape == (120, 22, 3) and np.isfinite(m.positions).all()
        assert abs(m.standing_height - 1.75) < 1e-3


def test_bounds_at_their_edges_load(tmp_path):
    """1 s and 1 ms frame times and values up to the bound are plausible and load (cheaply)."""
    lines = _set(BVH, FRAME_TIME, "Frame Time: 1")[:FIRST + 4]
    lines[FRAMES_LINE] = "Frames: 4"
    assert load_motion(S.write(tmp_path / "slow.bvh", lines)).positions.shape[0] == 2 * 60 + 1
    fast = _set(BVH, FRAME_TIME, "Frame Time: 0.001")
    assert load_motion(S.write(tmp_path / "fast.bvh", fast)).source_fps == 1000
    big = _frame_value(BVH, FIRST + 40, 20, "1e7")
    load_motion(S.write(tmp_path / "big.bvh", big))


def test_a_clip_longer_than_the_bound_is_refused_before_resampling(tmp_path):
    lines = S.bvh_lines(frames=1000)
    lines[FRAME_TIME] = "Frame Time: 1"                 # 999 s at 1 Hz: 59,940 frames at 60 Hz
    expect(S.write(tmp_path / "long.bvh", lines), FRAME_TIME + 1, "999 s", "longer than 900 s")


def _load_isolated(path, mem_mb=1500, **kw):
    """load_motion in a child process capped at mem_mb of address space and LIMIT_S seconds:
    (exit code, output). Exit 3 prints the MocapError as FILE<TAB>LINE<TAB>REASON."""
    code = ("import sys, ast\nfrom geopose.readers import load_motion\nfrom geopose.errors import MocapError\n"
            "try:\n    load_motion(sys.argv[1], **ast.literal_eval(sys.argv[2]))\n"
            "except MocapError as e:\n    print(e.file, e.line, e.reason, sep='\\t'); sys.exit(3)\nprint('loaded')\n")

    def cap():
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (mem_mb << 20, mem_mb << 20))

    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    r = subprocess.run([sys.executable, "-c", code, str(path), repr(kw)], cwd=TRAINING, capture_output=True,
                       text=True, timeout=LIMIT_S, env=env, preexec_fn=cap if os.name == "posix" else None)
    return r.returncode, r.stdout + r.stderr


@pytest.mark.parametrize("ft", ["10", "100"])
def test_slow_frame_time_fails_fast_and_small(tmp_path, ft):
    """Frame Time 10 (1.6 GB) and 100 (memory exhausted) before: now the same named error
    inside a 1.5 GB cap."""
    p = S.write(tmp_path / f"ft{ft}.bvh", _set(BVH, FRAME_TIME, f"Frame Time: {ft}"))
    rc, out = _load_isolated(p)
    assert rc == 3, out[-2000:]
    assert out.split("\t")[:2] == [str(p), str(FRAME_TIME + 1)] and "outside 0.001-1 s" in out, out


@pytest.mark.limit(60)
def test_gzip_bomb_stops_at_the_text_bound(tmp_path):
    """65 MiB of text in a 65 KB .gz: refused after at most MAX_TEXT_BYTES, never held whole."""
    p = tmp_path / "bomb.bvh.gz"
    chunk = b"0 " * (1 << 19)
    with gzip.open(p, "wb", compresslevel=9) as g:
        for _ in range((M.MAX_TEXT_BYTES >> 20) + 1):
            g.write(chunk)
    assert p.stat().st_size < 1 << 20
    rc, out = _load_isolated(p, mem_mb=1000)
    assert rc == 3, out[-2000:]
    assert out.startswith(f"{p}\tNone\tmore than 64 MiB of text after decompression"), out


def test_plain_file_over_the_text_bound(tmp_path, monkeypatch):
    monkeypatch.setattr(M, "MAX_TEXT_BYTES", 1 << 16)
    expect(S.write(tmp_path / "big.bvh", BVH), None, "more than 0.0625 MiB of text")


def test_damaged_gzip(tmp_path):
    good = gzip.compress(("\n".join(BVH) + "\n").encode())
    flipped = bytearray(good)
    for k in range(40, 80):
        flipped[k] ^= 0x5A
    cases = {"flipped.bvh.gz": bytes(flipped), "truncated.bvh.gz": good[: len(good) // 2],
             "header-only.bvh.gz": good[:10], "trailing-junk.bvh.gz": good + b"junk!",
             "magic-only.bvh.gz": b"\x1f\x8b"}
    for name, data in cases.items():
        p = tmp_path / name
        p.write_bytes(data)
        expect(p, None, "cannot read")
    assert load_motion(_write_bytes(tmp_path / "ok.bvh.gz", good)).source_frames == S.FRAMES


def _write_bytes(p, data):
    p.write_bytes(data)
    return p


def test_binary_garbage_and_a_folder_named_like_a_clip(tmp_path):
    noise = bytes(range(256)) * 64
    p = _write_bytes(tmp_path / "noise.bvh", noise)
    breaks = noise.count(b"\n") + noise.count(b"\r") - noise.count(b"\r\n")   # an editor's lines: LF, CRLF, CR
    expect(p, breaks + 1, "no MOTION section")                                    # + the unterminated last one
    p = _write_bytes(tmp_path / "ctrl.bvh", b"HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 \x07\x1b[2J 0\nMOTION\n")
    err = expect(p, 4, "not a number")
    assert "\x1b" not in str(err) and "\\x1b" in str(err)
    d = tmp_path / "folder.bvh"
    d.mkdir()
    expect(d, None, "cannot read")


# ASF + AMC

ASF = S.asf_lines()
AMC = S.amc_lines()
UNITS_LENGTH = _index(ASF, "length 0.45")
BONE_LENGTH = [i for i, l in enumerate(ASF) if l.strip().startswith("length")][3]
BONE_DIRECTION = [i for i, l in enumerate(ASF) if l.strip().startswith("direction")][3]
AMC_FEMUR = [i for i, l in enumerate(AMC) if l.startswith("lfemur ")][50]


def _amc_pair(tmp_path, asf=ASF, amc=AMC):
    S.write(tmp_path / "90.asf", asf)
    return tmp_path / "90.asf", S.write(tmp_path / "90_01.amc", amc)


ASF_CASES = [  # the error names the ASF, where the skeleton and units are
    ("units-length-0", _set(ASF, UNITS_LENGTH, "  length 0"), UNITS_LENGTH + 1, ["units length 0 must be positive"]),
    ("units-length-negative", _set(ASF, UNITS_LENGTH, "  length -0.45"), UNITS_LENGTH + 1, ["must be positive"]),
    ("units-length-nan", _set(ASF, UNITS_LENGTH, "  length nan"), UNITS_LENGTH + 1, ["'nan' is not a finite"]),
    ("units-length-inf", _set(ASF, UNITS_LENGTH, "  length inf"), UNITS_LENGTH + 1, ["'inf' is not a finite"]),
    ("units-length-text", _set(ASF, UNITS_LENGTH, "  length long"), UNITS_LENGTH + 1, ["not a number: 'long'"]),
    ("units-length-tiny", _set(ASF, UNITS_LENGTH, "  length 0.0045"), _index(ASF, ":units") + 1, ["standing height"]),
    ("bone-length-1e308", _set(ASF, BONE_LENGTH, "     length 1e308"), BONE_LENGTH + 1, ["'1e308' is not a finite"]),
    ("bone-direction-nan", _set(ASF, BONE_DIRECTION, "     direction nan 0 1"), BONE_DIRECTION + 1,
     ["'nan' is not a finite"]),
]


@pytest.mark.parametrize("name,asf,line,words", ASF_CASES, ids=[c[0] for c in ASF_CASES])
def test_asf_mutation_names_the_asf_and_line(tmp_path, name, asf, line, words):
    asf_path, amc_path = _amc_pair(tmp_path, asf=asf)
    with pytest.raises(MocapError) as e:
        load_motion(amc_path)
    assert (e.value.file, e.value.line) == (str(asf_path), line), str(e.value)
    assert str(e.value).startswith(f"{asf_path}:{line}: ")
    for w in words:
        assert w in e.value.reason, str(e.value)


AMC_CASES = [
    ("value-1e308", _set(AMC, AMC_FEMUR, "lfemur 1e308 0 0"), AMC_FEMUR + 1, ["'1e308'", "beyond"]),
    ("value-nan", _set(AMC, AMC_FEMUR, "lfemur 0 nan 0"), AMC_FEMUR + 1, ["not a finite number: 'nan'"]),
    ("value-count", _set(AMC, AMC_FEMUR, "lfemur 0 0"), AMC_FEMUR + 1, ["2 values for 'lfemur'"]),
    ("unknown-bone", _set(AMC, AMC_FEMUR, "lthigh 0 0 0"), AMC_FEMUR + 1, ["unknown bone 'lthigh'"]),
    ("truncated", AMC[:AMC_FEMUR + 1], AMC_FEMUR + 1, ["truncated"]),
]


@pytest.mark.parametrize("name,amc,line,words", AMC_CASES, ids=[c[0] for c in AMC_CASES])
def test_amc_mutation_names_the_amc_and_line(tmp_path, name, amc, line, words):
    _, amc_path = _amc_pair(tmp_path, amc=amc)
    expect(amc_path, line, *words)


def test_rates_out_of_range(tmp_path):
    _, amc_path = _amc_pair(tmp_path)
    for fps in (0.0, -120.0, math.inf, math.nan, 5000.0):
        expect(amc_path, None, f"AMC rate {fps:g} Hz is outside 1-1000 Hz", amc_fps=fps)
        expect(amc_path, None, f"target rate {fps:g} Hz is outside", target_fps=fps)
    long_amc = S.amc_lines(frames=1000)
    _, amc_path = _amc_pair(tmp_path, amc=long_amc)
    expect(amc_path, None, "1000 frames at 1 Hz last 999 s", amc_fps=1.0)


# --- prepare --------------------------------------------------------------------------------------

def _hostile_folder(root: Path) -> dict:
    """The synthetic trial in both formats plus one broken file per attack: {name: path}."""
    clips = S.write_clips(root)
    bad = {
        "channels": S.write(root / "bvh" / "91_01.bvh", BVH_CASES[0][1]),
        "frame-time": S.write(root / "bvh" / "92_01.bvh", _set(BVH, FRAME_TIME, "Frame Time: 10")),
        "value": S.write(root / "bvh" / "93_01.bvh", _frame_value(BVH, FIRST + 40, 1, "1e308")),
        "gzip": _write_bytes(root / "bvh" / "94_01.bvh.gz", gzip.compress(b"HIERARCHY\n")[:-6]),
    }
    S.write(root / "asf-amc" / "95" / "95.asf", _set(ASF, UNITS_LENGTH, "  length 0"))
    bad["asf-units"] = S.write(root / "asf-amc" / "95" / "95_01.amc", AMC)
    return {**clips, **bad}


@pytest.mark.limit(90)
def test_prepare_skips_and_names_every_bad_file_and_keeps_the_rest(tmp_path):
    from geopose.dataset import prepare
    files = _hostile_folder(tmp_path / "mocap")
    s = prepare(tmp_path / "mocap", tmp_path / "out", workers=1, progress=False)
    assert s["clips"] == 1 and s["duplicates"] == 1 and s["frames"] == 120
    reasons = {r["clip"]: r["reason"] for r in s["skipped"]}
    rel = {k: files[k].relative_to(tmp_path / "mocap").as_posix() for k in files}
    assert set(reasons) == {rel[k] for k in ("channels", "frame-time", "value", "gzip", "asf-units")}
    assert f"{files['channels']}:{CHANNELS_JOINT + 1}: channel count -2" in reasons[rel["channels"]]
    assert f"{files['frame-time']}:{FRAME_TIME + 1}: frame time 10 s" in reasons[rel["frame-time"]]
    assert f"{files['value']}:{FIRST + 41}: value '1e308'" in reasons[rel["value"]]
    assert reasons[rel["gzip"]].startswith(f"{files['gzip']}: cannot read")
    asf = tmp_path / "mocap" / "asf-amc" / "95" / "95.asf"
    assert reasons[rel["asf-units"]].startswith(f"{asf}:{UNITS_LENGTH + 1}: units length 0")
    with np.load(tmp_path / "out" / "data.npz") as d:
        for k in d.files:
            assert np.isfinite(d[k]).all(), k
    for f in ("summary.json", "splits.json"):
        _strict_json(tmp_path / "out" / f)


def test_stored_arrays_are_checked_after_the_float32_cast():
    from geopose.dataset import check_finite
    with np.errstate(over="ignore"):
        arrays = {"x": np.zeros((3, 27), np.float32), "origin": np.array([[0, 0, 1e308]]).astype(np.float32)}
    with pytest.raises(MocapError) as e:
        check_finite("clip.bvh", arrays)
    assert str(e.value) == "clip.bvh: non-finite origin[0, 2] after conversion to float32 (values too large " \
                           "for the clip's units?)"
    check_finite("clip.bvh", {"x": np.zeros(3, np.float32)})


def _no_clip_may_be_read(monkeypatch):
    import geopose.dataset as D

    def fail(args):
        raise AssertionError("a clip was read before --out was checked")
    monkeypatch.setattr(D, "_load", fail)


def test_prepare_checks_out_before_reading_any_clip(tmp_path, monkeypatch):
    from geopose.dataset import prepare
    S.write_clips(tmp_path / "mocap")
    _no_clip_may_be_read(monkeypatch)
    a_file = _write_bytes(tmp_path / "out.txt", b"")
    with pytest.raises(SystemExit, match=re.escape(f"--out {a_file} exists and is not a folder")):
        prepare(tmp_path / "mocap", a_file, workers=1, progress=False)
    with pytest.raises(SystemExit, match=re.escape(f"cannot write to prepare: --out {a_file / 'sub'}")):
        prepare(tmp_path / "mocap", a_file / "sub", workers=1, progress=False)
    if os.name == "posix" and os.geteuid() != 0:     # root writes anywhere
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        try:
            with pytest.raises(SystemExit, match="cannot write to prepare: --out"):
                prepare(tmp_path / "mocap", ro, workers=1, progress=False)
        finally:
            ro.chmod(0o700)
    with pytest.raises(SystemExit, match="is not a folder"):
        prepare(a_file, tmp_path / "out", workers=1, progress=False)


def test_prepare_cli_with_a_file_as_out_exits_nonzero_without_a_traceback(tmp_path):
    S.write_clips(tmp_path / "mocap")
    a_file = _write_bytes(tmp_path / "out.txt", b"keep")
    r = subprocess.run([sys.executable, "-m", "geopose", "prepare", "--data", str(tmp_path / "mocap"), "--out",
                        str(a_file), "--workers", "1"], cwd=TRAINING, capture_output=True, text=True, timeout=LIMIT_S)
    assert r.returncode != 0
    assert f"--out {a_file} exists and is not a folder" in r.stderr and "Traceback" not in r.stderr, r.stderr
    assert a_file.read_bytes() == b"keep"


def test_a_damaged_cache_summary_is_rebuilt(tmp_path):
    from geopose.dataset import prepare
    S.write_clips(tmp_path / "mocap")
    out = tmp_path / "out"
    out.mkdir()
    (out / "summary.json").write_text('{"fingerprint": ')
    assert prepare(tmp_path / "mocap", out, workers=1, progress=False)["clips"] == 1


# --- checkpoints -------------------------------------------------------------------------------------

class _Payload:
    """Unpickling this calls open(marker, "w"): a stand-in for any code a pickle can run."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (open, (self.marker, "w"))


def _plain_checkpoint(**changes):
    from geopose.model import GeoPoseNet
    net = GeoPoseNet()
    state = {"model": net.state_dict(), "step": 3, "config": {"lr": 0.001, "mode": "windowed"},
             "model_config": net.cfg.to_dict(), "history": [{"step": 0, "train": float("nan"), "val": 0.5}],
             "data": {"standing_hmd_height": 1.573}}
    state.update(changes)
    return state


@pytest.mark.parametrize("where", ["alone", "after-floats"])
def test_a_pickle_that_runs_code_is_refused_and_never_run(tmp_path, where):
    from geopose.train import load_checkpoint
    marker = tmp_path / "pwned"
    p = tmp_path / "evil.pt"
    obj = {"model": _Payload(marker)} if where == "alone" else {**_plain_checkpoint(), "extra": _Payload(marker)}
    torch.save(obj, p)
    with pytest.raises(SystemExit) as e:
        load_checkpoint(p)
    assert not marker.exists(), "the pickle ran code"
    assert str(e.value).startswith(f"checkpoint {p} refused: it holds objects other than tensors"), str(e.value)
    assert "open" in str(e.value)


@pytest.mark.parametrize("obj,words", [
    ([1, 2, 3], "holds a list, not a GeoPose checkpoint"),
    (torch.zeros(3), "holds a Tensor, not a GeoPose checkpoint"),
    ("model", "holds a str"),
    (None, "holds a NoneType"),
    ({"model": {}}, "lacks 'step'"),
    ({"model": "weights", "step": 1, "config": {}, "model_config": {}}, "'model' is not a state dict of tensors"),
    ({"model": {}, "step": 1, "config": [], "model_config": {}}, "'config' is a list, not a dict"),
    ({"model": {}, "step": "late", "config": {}, "model_config": {}}, "'step' is 'late'"),
    ({"model": {}, "step": -4, "config": {}, "model_config": {}}, "'step' is -4"),
])
def test_malformed_checkpoints_are_named(tmp_path, obj, words):
    from geopose.train import load_checkpoint
    p = tmp_path / "bad.pt"
    torch.save(obj, p)
    with pytest.raises(SystemExit) as e:
        load_checkpoint(p)
    assert str(e.value).startswith(f"checkpoint {p}") and words in str(e.value), str(e.value)


def test_unreadable_checkpoints_are_named(tmp_path):
    from geopose.train import load_checkpoint, model_from_checkpoint
    good = tmp_path / "good.pt"
    torch.save(_plain_checkpoint(), good)
    data = good.read_bytes()
    for name, blob in {"empty.pt": b"", "text.pt": b"not a checkpoint", "half.pt": data[: len(data) // 2],
                       "noise.pt": bytes(range(256)) * 16}.items():
        with pytest.raises(SystemExit, match=re.escape(f"checkpoint {tmp_path / name} is unreadable or corrupt")):
            load_checkpoint(_write_bytes(tmp_path / name, blob))
    with pytest.raises(SystemExit, match="is not a file"):
        load_checkpoint(tmp_path)
    torch.save(_plain_checkpoint(model_config={"lstm_hidden": 100, "bogus": 1}), tmp_path / "cfg.pt")
    with pytest.raises(SystemExit, match="bad model_config"):
        model_from_checkpoint(tmp_path / "cfg.pt")


def test_a_plain_checkpoint_with_floats_loads_and_resumes(tmp_path):
    """The allowlisted load keeps every plain value (torch 1.13's weights-only reader has no float
    opcode: config and history hold floats); the optimizer state of a training checkpoint too."""
    from geopose.model import GeoPoseNet
    from geopose.train import TrainConfig, load_checkpoint, save_checkpoint
    net = GeoPoseNet()
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    net(torch.zeros(1, 35, 27))[0].sum().backward()
    opt.step()
    save_checkpoint(tmp_path / "c.pt", net, opt, 7, TrainConfig(), [{"step": 0, "train": 1.5, "val": 0.25}])
    s = load_checkpoint(tmp_path / "c.pt")
    assert s["step"] == 7 and s["history"] == [{"step": 0, "train": 1.5, "val": 0.25}]
    assert s["config"]["lr"] == 1e-3
    torch.optim.Adam(net.parameters(), lr=1e-3).load_state_dict(s["optimizer"])


def test_the_committed_checkpoints_load_safely():
    from geopose.train import load_checkpoint, model_from_checkpoint
    files = sorted((TRAINING.parents[2] / "checkpoints").rglob("*.pt"))
    assert files
    for f in files:
        assert load_checkpoint(f)["step"] > 0
        model_from_checkpoint(f)


def _nan_checkpoint(tmp_path, tensor="units.3.lstm.weight_hh_l0", value=float("nan"), name="nan.pt"):
    state = _plain_checkpoint()
    state["model"][tensor].view(-1)[17] = value
    torch.save(state, tmp_path / name)
    return tmp_path / name


@pytest.mark.parametrize("tensor,value", [("units.3.lstm.weight_hh_l0", float("nan")),
                                          ("final.2.bias", float("inf")), ("x_std", float("-inf"))])
def test_a_non_finite_network_is_refused_naming_the_tensor(tmp_path, tensor, value):
    from geopose.train import model_from_checkpoint
    p = _nan_checkpoint(tmp_path, tensor, value)
    with pytest.raises(SystemExit) as e:
        model_from_checkpoint(p)
    assert str(e.value) == (f"checkpoint {p}: tensor '{tensor}' has 1 non-finite value(s) (NaN or inf) of "
                            f"{_plain_checkpoint()['model'][tensor].numel()}: refusing to use this network")


def test_export_writes_nothing_from_a_nan_or_overflowing_network(tmp_path):
    from geopose.export import export_models
    from geopose.model import GeoPoseNet
    out = tmp_path / "models"
    with pytest.raises(SystemExit, match="tensor 'units.3.lstm.weight_hh_l0' has 1 non-finite"):
        export_models(_nan_checkpoint(tmp_path), out, golden=out)
    assert not out.exists()
    state = _plain_checkpoint()
    state["model"]["final.0.weight"] *= 1e38                  # finite, but the output overflows
    state["model"]["final.2.weight"] *= 1e38
    net = GeoPoseNet()
    net.load_state_dict(state["model"])
    assert not torch.isfinite(net(torch.zeros(1, 35, 27))[0]).all()
    torch.save(state, tmp_path / "huge.pt")
    with pytest.raises(SystemExit, match="tensor 'final.0.weight' has .* beyond \\+-10000"):
        export_models(tmp_path / "huge.pt", out, golden=out)
    assert not out.exists()
    from geopose.export import require_finite_output       # the last guard, behind the bound
    with pytest.raises(SystemExit, match="output is not finite"):
        require_finite_output(net, torch.zeros(1, 35, 27), "huge")


def test_evaluate_refuses_a_nan_network_before_reading_data(tmp_path):
    from geopose.__main__ import main
    p = _nan_checkpoint(tmp_path)
    with pytest.raises(SystemExit) as e:
        main(["evaluate", "--dataset", str(tmp_path / "no-dataset"), "--model", str(p), "--split", "all",
              "--report", str(tmp_path / "report")])
    assert "tensor 'units.3.lstm.weight_hh_l0'" in str(e.value)
    assert not (tmp_path / "report").exists()
    torch.save(_plain_checkpoint(), tmp_path / "ok.pt")
    with pytest.raises(SystemExit, match="tensor 'units.3.lstm.weight_hh_l0'"):   # the baseline too
        main(["evaluate", "--dataset", str(tmp_path / "no-dataset"), "--model", str(tmp_path / "ok.pt"),
              "--head-world", str(p), "--split", "all", "--report", str(tmp_path / "report")])


# --- strict JSON --------------------------------------------------------------------------------------

def _strict_json(path: Path):
    def refuse(token):
        raise AssertionError(f"{path}: bare {token} (not JSON)")
    return json.loads(path.read_text(), parse_constant=refuse)


def test_json_writers_refuse_or_null_non_finite_numbers():
    from geopose import jsonio
    doc = {"a": [1.0, {"b": np.float32("nan")}], "c": np.int64(3), "d": np.array([1.5, np.inf])}
    with pytest.raises(ValueError, match=r"a\[1\]\.b is nan: refusing"):
        jsonio.dumps(doc)
    assert json.loads(jsonio.dumps_report(doc)) == {"a": [1.0, {"b": None}], "c": 3, "d": [1.5, None]}
    assert jsonio.dumps({"x": [0.1, 2]}) == json.dumps({"x": [0.1, 2]})


@pytest.mark.limit(120)
def test_evaluate_report_is_strict_json_with_undefined_metrics_as_null(tmp_path):
    """A real report from the synthetic clip and an untrained (finite) network: whatever is
    undefined (foot sliding without floor contact) is null, never a bare NaN."""
    from geopose.__main__ import main
    S.write_clips(tmp_path / "mocap")
    torch.save(_plain_checkpoint(), tmp_path / "net.pt")
    rc = main(["evaluate", "--data", str(tmp_path / "mocap"), "--dataset", str(tmp_path / "ds"), "--model",
               str(tmp_path / "net.pt"), "--split", "all", "--report", str(tmp_path / "report")])
    assert rc == 0
    r = _strict_json(tmp_path / "report" / "report-all.json")
    assert r["frames"] == 120 and set(r["methods"]) >= {"geopose-streaming", "baseline-hung-pelvis"}
    for method in r["methods"].values():
        for k, v in method["all"].items():
            assert v is None or math.isfinite(v), k


# --- round 3: readers -------------------------------------------------------------------------------

HEAD_END = _index(BVH, "End Site")                          # the Head's End Site (the first one)


def test_a_joint_inside_an_end_site_is_named(tmp_path):
    """It raised "TypeError: '>=' not supported" with no line."""
    lines = BVH[:HEAD_END + 3] + ["JOINT Extra", "{", "OFFSET 0 1 0", "CHANNELS 0", "}"] + BVH[HEAD_END + 3:]
    expect(S.write(tmp_path / "joint-in-end.bvh", lines), HEAD_END + 4, "JOINT 'Extra' inside an End Site")
    lines = BVH[:HEAD_END + 3] + ["End Site", "{", "OFFSET 0 1 0", "}"] + BVH[HEAD_END + 3:]
    expect(S.write(tmp_path / "end-in-end.bvh", lines), HEAD_END + 4, "End Site inside an End Site")


@pytest.mark.limit(60)
def test_a_rig_5000_joints_deep_loads_without_recursion(tmp_path):
    """Five times Python's recursion limit: a reader that recursed on depth would fail. Deeper,
    the hierarchy's token bound gives the named error."""
    depth = 5_000
    chain = []
    for k in range(depth):
        chain += [f"JOINT Extra{k}", "{", "OFFSET 0 0.001 0", "CHANNELS 0"]
    chain += ["End Site", "{", "OFFSET 0 0.001 0", "}"] + ["}"] * depth
    lines = BVH[:HEAD_END] + chain + BVH[HEAD_END + 4:]     # the chain replaces the Head's End Site
    m = load_motion(S.write(tmp_path / "deep.bvh", lines))
    assert m.positions.shape == (120, 22, 3)
    lines = BVH[:HEAD_END] + ["JOINT E", "{", "OFFSET 0 0 0", "CHANNELS 0"] * 30_000 + BVH[HEAD_END:]
    total, line = 0, None
    for k, l in enumerate(lines):           # the line on which the hierarchy passes 100,000 tokens
        total += len(l.split())
        if total > 100_000:
            line = k + 1
            break
    expect(S.write(tmp_path / "deeper.bvh", lines), line, "longer than 100000 tokens")


def _amc_without(lines, bone):
    return [l for l in lines if not l.startswith(bone + " ")]


@pytest.mark.parametrize("bone", ["lfemur", "root"])
def test_an_amc_that_never_moves_a_bone_is_refused(tmp_path, bone):
    """The bone stood still in its rest pose (no root: the pelvis stayed at the origin) and it loaded."""
    _, amc_path = _amc_pair(tmp_path, amc=_amc_without(AMC, bone))
    expect(amc_path, _index(AMC, "1") + 1, f"no line for bone(s) ['{bone}']")


def test_an_hdm05_amc_beside_another_subjects_asf_is_refused(tmp_path):
    """The only ASF in the folder was taken, whoever's it was (same bone names, other lengths)."""
    S.write(tmp_path / "90.asf", ASF)
    for name in ("HDM_bd_walk_001_120.amc", "91_01.amc"):
        p = S.write(tmp_path / name, AMC)
        expect(p, None, "no ASF skeleton found", "the 90.asf beside it is another subject's skeleton")
    assert load_motion(S.write(tmp_path / "take.amc", AMC)).source_frames == S.FRAMES - 1   # a name of no dataset


def _bytes_case(tmp_path, name, data):
    p = tmp_path / name
    p.write_bytes(data)
    return p


def test_encodings_and_line_ends_of_a_bvh(tmp_path):
    """A UTF-8 byte-order mark or UTF-16 (as Windows tools save) gave "expected HIERARCHY"; CRLF
    and lone-CR files keep their line numbers."""
    text = "\n".join(BVH) + "\n"
    for name, data in {"bom.bvh": b"\xef\xbb\xbf" + text.encode(), "utf16.bvh": text.encode("utf-16"),
                       "crlf.bvh": text.replace("\n", "\r\n").encode(), "cr.bvh": text.replace("\n", "\r").encode(),
                       "bom.bvh.gz": gzip.compress(b"\xef\xbb\xbf" + text.encode())}.items():
        assert load_motion(_bytes_case(tmp_path, name, data)).source_frames == S.FRAMES, name
    bad = "\n".join(_frame_value(BVH, FIRST + 9, 12, "1.2.3e")) + "\n"
    for name, data in {"bad-crlf.bvh": bad.replace("\n", "\r\n").encode(), "bad-utf16.bvh": bad.encode("utf-16"),
                       "bad-cr.bvh": bad.replace("\n", "\r").encode()}.items():
        expect(_bytes_case(tmp_path, name, data), FIRST + 10, "'1.2.3e'")
    expect(_bytes_case(tmp_path, "odd-utf16.bvh", b"\xff\xfe" + text.encode("utf-16-le")[:-1]), None, "UTF-16")


def test_a_form_feed_or_latin1_nel_byte_does_not_shift_line_numbers(tmp_path):
    """str.splitlines broke lines at \\x0c and at the Latin-1 byte 0x85 too: every later error
    was reported one line off what an editor shows."""
    for junk in (b"\x0c", b"\x85", b"\x1d", b"\x0b"):
        lines = _frame_value(BVH, FIRST + 9, 12, "1.2.3e")
        data = ("\n".join(lines) + "\n").encode().replace(b"HIERARCHY\n", b"HIERARCHY" + junk + b"\n", 1)
        expect(_bytes_case(tmp_path, "junk.bvh", data), FIRST + 10, "'1.2.3e'")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
def test_a_fifo_named_like_a_clip_is_refused_not_waited_on(tmp_path):
    """open() of a FIFO blocks until a writer comes: prepare hung for ever."""
    from geopose.dataset import prepare
    S.write_clips(tmp_path / "mocap")
    fifo = tmp_path / "mocap" / "bvh" / "91_01.bvh"
    os.mkfifo(fifo)
    expect(fifo, None, "not a regular file")
    s = prepare(tmp_path / "mocap", tmp_path / "out", workers=1, progress=False)
    assert s["clips"] == 1
    assert any(r["clip"] == "bvh/91_01.bvh" and "not a regular file" in r["reason"] for r in s["skipped"]), s["skipped"]


# --- round 3: the commands --------------------------------------------------------------------------

def _trials(root: Path, n: int) -> Path:
    """n CMU-named trials of the synthetic clip (BVH) under root."""
    for k in range(n):
        S.write(root / "bvh" / f"{90 + k}_01.bvh", BVH)
    return root


@pytest.fixture(scope="module")
def eight_trials(tmp_path_factory):
    """(mocap folder, prepared dataset folder) of eight trials: heldout has one test trial."""
    from geopose.dataset import prepare
    root = tmp_path_factory.mktemp("eight")
    _trials(root / "mocap", 8)
    prepare(root / "mocap", root / "ds", workers=1, progress=False)
    return root / "mocap", root / "ds"


@pytest.fixture(scope="module")
def one_trial(tmp_path_factory):
    from geopose.dataset import prepare
    root = tmp_path_factory.mktemp("one")
    _trials(root / "mocap", 1)
    prepare(root / "mocap", root / "ds", workers=1, progress=False)
    return root / "mocap", root / "ds"


@pytest.mark.skipif(not hasattr(os, "symlink"), reason="no symbolic links on this system")
def test_symlinked_folders_are_read_and_loops_and_broken_links_reported(tmp_path):
    """A symlinked sub-folder was skipped silently (not in `skipped`)."""
    from geopose.dataset import prepare
    S.write_clips(tmp_path / "elsewhere")
    data = tmp_path / "mocap"
    data.mkdir()
    (data / "linked").symlink_to(tmp_path / "elsewhere", target_is_directory=True)
    (data / "linked" / "bvh" / "loop").symlink_to(data, target_is_directory=True)
    (data / "gone.bvh").symlink_to(tmp_path / "nowhere.bvh")
    s = prepare(data, tmp_path / "out", workers=1, progress=False)
    assert s["clips"] == 1 and s["duplicates"] == 1 and s["files"] == 2, s
    why = {r["clip"]: r["reason"] for r in s["skipped"]}
    assert set(why) == {"linked/bvh/loop", "gone.bvh"}, why
    assert "symbolic link to the folder '.', which is read already" in why["linked/bvh/loop"]
    assert why["gone.bvh"] == f"{data / 'gone.bvh'}: broken symbolic link (to {str(tmp_path / 'nowhere.bvh')!r})"


def _evaluate(ds, report, *extra, model=None):
    from geopose.__main__ import main
    return main(["evaluate", "--dataset", str(ds), "--model", str(model), "--report", str(report), *extra])


def _no_scoring(monkeypatch):
    import geopose.evaluate as E

    def fail(*a, **k):
        raise AssertionError("a network was run before the arguments were checked")
    monkeypatch.setattr(E, "evaluate", fail)


def test_evaluate_with_no_test_frames_is_a_named_error_and_writes_no_report(tmp_path, one_trial):
    """A traceback and a partial report with `methods {}` before."""
    torch.save(_plain_checkpoint(), tmp_path / "net.pt")
    with pytest.raises(SystemExit) as e:
        _evaluate(one_trial[1], tmp_path / "report", "--split", "heldout", model=tmp_path / "net.pt")
    assert f"split 'heldout' of the dataset {one_trial[1]} has no test frames" in str(e.value), str(e.value)
    assert not list((tmp_path / "report").glob("report-*"))


def test_unwritable_outputs_are_named_before_any_work(tmp_path, one_trial, monkeypatch):
    """A raw PermissionError / NotADirectoryError traceback, evaluate only after computing everything."""
    import geopose.export as X
    from geopose.__main__ import main
    torch.save(_plain_checkpoint(), tmp_path / "net.pt")
    a_file = _write_bytes(tmp_path / "file", b"keep")
    _no_scoring(monkeypatch)
    with pytest.raises(SystemExit, match=re.escape(f"cannot write to evaluate: --report {a_file / 'r'}")):
        _evaluate(one_trial[1], a_file / "r", "--split", "all", model=tmp_path / "net.pt")
    with pytest.raises(SystemExit, match=re.escape(f"evaluate: --report {a_file} exists and is not a folder")):
        _evaluate(one_trial[1], a_file, "--split", "all", model=tmp_path / "net.pt")
    monkeypatch.setattr(X, "_export", lambda *a, **k: pytest.fail("a graph was exported before --out was checked"))
    for flag, where in (("--out", a_file / "m"), ("--golden", a_file)):
        args = {"--out": str(tmp_path / "m"), "--golden": str(tmp_path / "g"), flag: str(where)}
        with pytest.raises(SystemExit, match=re.escape(f"export: {flag} {where}")):
            main(["export", "--checkpoint", str(tmp_path / "net.pt"), *[x for kv in args.items() for x in kv]])
    for cmd in (["ship", "--checkpoint", str(tmp_path / "net.pt"), "--out", str(a_file / "x.pt")],
                ["golden", "--out", str(a_file / "g")],
                ["acceptance", "--runs", str(tmp_path), "--out", str(tmp_path)],
                ["render", "--file", str(one_trial[0] / "bvh" / "90_01.bvh"), "--out", str(a_file)],
                ["train", "--dataset", str(one_trial[1]), "--out", str(a_file)]):
        with pytest.raises(SystemExit, match="exists and is not a folder|cannot write to|is a folder, not a file"):
            main(cmd)
    assert a_file.read_bytes() == b"keep"
    if os.name == "posix" and os.geteuid() != 0:         # root writes anywhere
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        try:
            with pytest.raises(SystemExit, match="cannot write to evaluate: --report"):
                _evaluate(one_trial[1], ro / "r", "--split", "all", model=tmp_path / "net.pt")
        finally:
            ro.chmod(0o700)


def _flipped_exponent_checkpoint(tmp_path):
    """One weight with one exponent bit flipped, as a damaged disk or copy does it: finite, ~1e38."""
    state = _plain_checkpoint()
    w = state["model"]["units.2.fc.0.weight"].view(-1)
    k = int(torch.nonzero((w.abs() > 0.01) & (w.abs() < 1.0))[0])      # exponent 126 or less: stays finite
    bits = w[k:k + 1].view(torch.int32)
    bits ^= 1 << 30
    assert torch.isfinite(w[k]) and abs(float(w[k])) > 1e30
    torch.save(state, tmp_path / "flipped.pt")
    return tmp_path / "flipped.pt"


def test_a_flipped_exponent_bit_is_refused_by_evaluate_and_export(tmp_path, one_trial, monkeypatch):
    """Evaluate used a weight of 1.4e37 silently; export wrote both graphs, then died with a
    traceback, leaving the old weights and checksums beside the new graphs."""
    from geopose.__main__ import main
    p = _flipped_exponent_checkpoint(tmp_path)
    _no_scoring(monkeypatch)
    with pytest.raises(SystemExit, match=r"tensor 'units.2.fc.0.weight' has 1 value\(s\) beyond \+-10000"):
        _evaluate(one_trial[1], tmp_path / "report", "--split", "all", model=p)
    models = tmp_path / "models"
    models.mkdir()
    old = {n: _write_bytes(models / n, b"old " + n.encode()) for n in
           ("geopose-windowed.onnx", "geopose-streaming.onnx", "geopose-weights.bytes", "geopose-models.sha256")}
    with pytest.raises(SystemExit, match="units.2.fc.0.weight"):
        main(["export", "--checkpoint", str(p), "--out", str(models)])
    assert {f.name: f.read_bytes() for f in models.iterdir()} == {n: b"old " + n.encode() for n in old}


@pytest.mark.limit(120)
def test_a_failed_export_leaves_the_old_model_files_intact(tmp_path, monkeypatch):
    """Export writes every file under a temporary name and renames them together: a failure at
    the last file (here the golden pairs) leaves the previous set, which its checksums match."""
    import geopose.export as X
    models = tmp_path / "models"
    models.mkdir()
    before = {n: f"the previous {n}".encode() for n in ("geopose-windowed.onnx", "geopose-streaming.onnx",
                                                          "geopose-weights.bytes", "geopose-models.sha256")}
    for n, b in before.items():
        (models / n).write_bytes(b)

    def broken(*a, **k):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(X, "write_model_golden", broken)
    torch.save(_plain_checkpoint(), tmp_path / "net.pt")
    with pytest.raises(OSError, match="No space left"):          # after both graphs and the weights
        X.export_models(tmp_path / "net.pt", models, golden=models)
    assert {f.name: f.read_bytes() for f in models.iterdir()} == before     # no temporary file left either


def _train_cfg(**kw):
    from geopose.train import TrainConfig
    base = dict(mode="windowed", split="heldout", iterations=1, batch=4, val_every=1, ckpt_every=1, threads=1,
                val_fraction=0.25, lr=1e-3)                   # one validation run of the seven training trials
    base.update(kw)
    return TrainConfig(**base)


@pytest.mark.limit(180)
def test_resuming_with_another_config_or_dataset_is_refused(tmp_path, eight_trials, one_trial):
    """It continued silently: the config rewritten, the loss 4.0 -> 1871."""
    from geopose.train import train
    quiet = dict(progress=False, log=lambda *_: None)
    run = tmp_path / "run"
    assert train(eight_trials[1], run, _train_cfg(), **quiet)["step"] == 1
    with pytest.raises(SystemExit, match=re.escape("trained with another config (lr 0.001 -> 0.002)")):
        train(eight_trials[1], run, _train_cfg(lr=2e-3), **quiet)
    with pytest.raises(SystemExit, match=r"trained with another config \(.*mode 'windowed' -> 'streaming'"):
        train(eight_trials[1], run, _train_cfg(mode="streaming", chunks=2), **quiet)
    with pytest.raises(SystemExit, match="trained on another dataset"):
        train(one_trial[1], run, _train_cfg(), **quiet)
    r = train(eight_trials[1], run, _train_cfg(iterations=2, val_every=2), **quiet)   # more steps: allowed
    assert r["step"] == 2 and r["history"][0]["step"] == 0
    state = torch.load(run / "checkpoint.pt")
    del state["fingerprint"]                                    # a checkpoint from before fingerprints
    torch.save(state, run / "checkpoint.pt")
    with pytest.raises(SystemExit, match="records no config and dataset fingerprint"):
        train(eight_trials[1], run, _train_cfg(iterations=3), **quiet)


def test_an_empty_validation_share_is_an_error(tmp_path, eight_trials):
    """`val nan` was printed, no best.pt written, exit 0."""
    from geopose.train import TrainConfig, train
    for v in (0.2, 0.0):                                          # 0.2 of seven trials picks none
        with pytest.raises(SystemExit, match=rf"the validation share \(val_fraction {v} of the \d+ training runs"):
            train(eight_trials[1], tmp_path / "run", _train_cfg(val_fraction=v), progress=False, log=lambda *_: None)
    assert not (tmp_path / "run" / "checkpoint.pt").exists()
    for v in (1.0, -0.1, float("nan")):
        with pytest.raises(ValueError, match=r"val_fraction must be in \[0, 1\)"):
            TrainConfig(val_fraction=v)


def test_recording_name_must_be_a_plain_file_name(tmp_path, one_trial):
    """`--name ../../escape` wrote outside --out."""
    from geopose.__main__ import main
    clip = one_trial[0] / "bvh" / "90_01.bvh"
    for name in ("../../escape", "sub/x", "..", ".hidden", "", "a\\b", "tab\tname"):
        with pytest.raises(SystemExit, match="must be a plain file name"):
            main(["recording", "--file", str(clip), "--out", str(tmp_path / "out"), "--name", name])
    assert not (tmp_path / "escape.csv").exists() and not list(tmp_path.rglob("*.csv"))
    torch.save(_plain_checkpoint(), tmp_path / "net.pt")           # the report names of evaluate and ablation too
    with pytest.raises(SystemExit, match="evaluate: --tag '../x' must be a plain file name"):
        _evaluate(one_trial[1], tmp_path / "r", "--tag", "../x", model=tmp_path / "net.pt")
    with pytest.raises(SystemExit, match="ablation: --name '../../x' must be a plain file name"):
        main(["ablation", "--dataset", str(one_trial[1]), "--models", str(tmp_path / "net.pt"), "--report",
              str(tmp_path / "r"), "--name", "../../x"])
    assert not list(tmp_path.rglob("*.md"))


def test_frame_and_start_out_of_range_name_the_real_range(tmp_path, one_trial):
    """`render --frame 100000` or `-5` was clamped silently; `recording --start 1e9` said "has only
    -59999999861 frames"."""
    from geopose.__main__ import main
    clip = one_trial[0] / "bvh" / "90_01.bvh"                 # 120 frames at 60 Hz
    for f in ("100000", "-5", "120"):
        with pytest.raises(SystemExit, match=re.escape(f"render: --frame {f} is out of range: {clip} has 120 frames "
                                                       f"at 60 Hz, so --frame must be 0-119")):
            main(["render", "--file", str(clip), "--out", str(tmp_path / "png"), "--frame", f])
    for start in ("1e9", "1.5"):
        with pytest.raises(SystemExit, match=re.escape(f"--start {float(start):g} s is out of range: {clip} has 120 "
                                                       f"frames at 60 Hz (2.00 s), so --start must be 0-1.42 s")):
            main(["recording", "--file", str(clip), "--out", str(tmp_path / "rec"), "--start", start])
    for args in (["--start", "-1"], ["--start", "nan"], ["--seconds", "inf"], ["--seconds", "0"]):
        with pytest.raises(SystemExit, match=r"--seconds .* must be in \(0, 3600\] and --start .* finite and >= 0"):
            main(["recording", "--file", str(clip), "--out", str(tmp_path / "rec"), *args])
    assert not list(tmp_path.rglob("*.csv")) and not list(tmp_path.rglob("*.png"))


def test_a_recording_shorter_than_asked_warns_with_exit_3(tmp_path, one_trial, capsys):
    from geopose.__main__ import main
    clip = one_trial[0] / "bvh" / "90_01.bvh"
    assert main(["recording", "--file", str(clip), "--out", str(tmp_path), "--seconds", "1.5"]) == 0
    assert main(["recording", "--file", str(clip), "--out", str(tmp_path), "--seconds", "10", "--start", "0.5"]) == 3
    err = capsys.readouterr().err
    assert f"WARNING: recording: --seconds 10 asked, but {clip} has only 1.50 s after --start 0.5 s: wrote 90 frames" \
        in err, err


@pytest.mark.parametrize("args,words", [
    (["--floor-offset", "nan"], "--floor-offset nan m must be within +-1 m"),
    (["--floor-offset", "1e9"], "--floor-offset 1000000000.0 m"),
    (["--lost", "nan", "1", "head"], "--lost AT SECONDS nan 1.0"),
    (["--lost", "1", "inf", "head"], "--lost AT SECONDS 1.0 inf"),
    (["--time-step-back", "1", "-0.5"], "--time-step-back AT BY"),
    (["--grip-offset", "inf", "0"], "--grip-offset CM DEG"),
])
def test_absurd_recording_options_are_named(tmp_path, args, words):
    from geopose.__main__ import main
    with pytest.raises(SystemExit) as e:
        main(["recording", "--file", str(tmp_path / "not-read.bvh"), "--out", str(tmp_path / "o"), *args])
    assert words in str(e.value), str(e.value)


def test_evaluate_plot_clip_must_be_a_test_clip(tmp_path, eight_trials, monkeypatch):
    """An unknown --plot-clip silently plotted another clip."""
    torch.save(_plain_checkpoint(), tmp_path / "net.pt")
    _no_scoring(monkeypatch)
    with pytest.raises(SystemExit, match=r"--plot-clip 'bvh/nope.bvh' is not a test clip of split 'heldout'.*1 on the"):
        _evaluate(eight_trials[1], tmp_path / "r", "--split", "heldout", "--plot-clip", "bvh/nope.bvh",
                  model=tmp_path / "net.pt")


def _config(tmp_path, text, name="cfg.json", raw=None):
    p = tmp_path / name
    p.write_bytes(raw if raw is not None else text.encode())
    return p


@pytest.mark.parametrize("name,raw,words", [
    ("string-number", b'{"iterations": "100"}', "TrainConfig.iterations: '100' is a str, expected a int"),
    ("bool-number", b'{"batch": true}', "TrainConfig.batch: True is a bool"),
    ("list-of-text", b'{"warp": ["a", 1]}', "TrainConfig.warp: ['a', 1] is a list, expected a list of numbers"),
    ("val-every-0", b'{"val_every": 0}', "TrainConfig.val_every must be 1-"),
    ("ckpt-every-0", b'{"ckpt_every": 0}', "TrainConfig.ckpt_every must be 1-"),
    ("seed-negative", b'{"seed": -20000}', "TrainConfig.seed must be 0-4294967296, got -20000"),
    ("threads-huge", b'{"threads": 100000}', "TrainConfig.threads must be 0-1024"),
    ("repeated-field", b'{"lr": 0.001, "batch": 8, "lr": 0.1}', "field(s) ['lr'] given twice"),
    ("lr-nan", b'{"lr": NaN}', "TrainConfig.lr must be in (0, 1]"),
    ("lr-infinite", b'{"lr": 1e999}', "TrainConfig.lr must be in (0, 1]"),
    ("batch-huge", b'{"batch": 1000000000}', "TrainConfig.batch must be 1-65536"),
    ("noise-huge", b'{"noise_m": 1e300}', "TrainConfig.noise_m must be in [0, 1]"),
    ("warp-infinite", b'{"warp": [1, 1e999]}', "TrainConfig.warp must be [low, high]"),
    ("snapshot-text", b'{"snapshots": [true]}', "TrainConfig.snapshots"),
    ("not-an-object", b'[1, 2]', "a JSON object of fields is expected, got list"),
    ("syntax", b'{"iterations": 3,\n "batch": }', "cfg.json:2:11: not JSON"),
    ("empty", b'', "cfg.json:1:1: not JSON"),
    ("latin1", b'{"init": "caf\xe9"}', "not UTF-8 text (byte 13)"),
])
def test_a_bad_train_config_is_named_before_any_work(tmp_path, name, raw, words):
    """A JSON string where a number belongs gave "TypeError: '<=' not supported"; val_every 0 a
    ZeroDivisionError after the first validation; a negative seed numpy's ValueError."""
    from geopose.__main__ import main
    with pytest.raises(SystemExit) as e:
        main(["train", "--dataset", str(tmp_path / "not-read"), "--out", str(tmp_path / "run"), "--config",
              str(_config(tmp_path, "", raw=raw))])
    assert words in str(e.value), str(e.value)
    assert not (tmp_path / "run").exists()


def test_a_config_with_a_byte_order_mark_loads_and_a_device_is_refused(tmp_path):
    from geopose.train import read_config
    assert read_config(_config(tmp_path, "", raw=b'\xef\xbb\xbf{"iterations": 7}')).iterations == 7
    with pytest.raises(SystemExit, match="is not a file"):
        read_config(Path("/dev/zero"))
    with pytest.raises(SystemExit, match="cannot read|is not a file"):
        read_config(tmp_path / "missing.json")


def test_a_damaged_manifest_or_dataset_folder_is_named(tmp_path, one_trial):
    """A MANIFEST.tsv saved with a byte-order mark gave KeyError 'path'; a half-copied dataset
    folder a FileNotFoundError traceback."""
    import shutil
    from geopose.dataset import Dataset, prepare
    data = tmp_path / "mocap"
    shutil.copytree(one_trial[0], data)
    (data / "MANIFEST.tsv").write_bytes(b"\xef\xbb\xbfpath\tdataset\tcategory\nbvh/90_01.bvh\tCMU\twalk\n")
    s = prepare(data, tmp_path / "ds", workers=1, progress=False)
    assert s["clips"] == 1
    (data / "MANIFEST.tsv").write_bytes(b"file\tdataset\nbvh/90_01.bvh\tCMU\n")
    with pytest.raises(SystemExit, match=re.escape(f"{data / 'MANIFEST.tsv'}:1: no 'path' column")):
        prepare(data, tmp_path / "ds2", workers=1, progress=False, force=True)
    (data / "MANIFEST.tsv").write_bytes(b"path\tdataset\nbvh/90_01.bvh\tCMU\xe9\n")
    with pytest.raises(SystemExit, match="MANIFEST.tsv: cannot read"):
        prepare(data, tmp_path / "ds2", workers=1, progress=False, force=True)
    with pytest.raises(SystemExit, match="-1 must be >= 1"):
        prepare(one_trial[0], tmp_path / "ds3", workers=-1, progress=False)
    half = tmp_path / "half"
    shutil.copytree(one_trial[1], half)
    (half / "splits.json").unlink()
    with pytest.raises(SystemExit, match=f"dataset {half} is damaged or incomplete"):
        Dataset.load(half)
    (half / "data.npz").write_bytes((one_trial[1] / "data.npz").read_bytes()[:1000])
    with pytest.raises(SystemExit, match="damaged or incomplete"):
        Dataset.load(half)


@pytest.mark.limit(60)
def test_the_cli_exit_codes(tmp_path):
    """2: refused, the message without a traceback (it was 1 with a traceback for a ValueError);
    argparse's usage errors are 2 as well."""
    bad = _config(tmp_path, '{"iterations": -5}')
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    r = subprocess.run([sys.executable, "-m", "geopose", "train", "--dataset", str(tmp_path), "--out",
                        str(tmp_path / "run"), "--config", str(bad)], cwd=TRAINING, capture_output=True, text=True,
                       timeout=LIMIT_S, env=env)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "TrainConfig.iterations must be 1-1000000000, got -5" in r.stderr and "Traceback" not in r.stderr, r.stderr
    from geopose.__main__ import run
    assert run(["render", "--file", str(tmp_path / "missing.bvh"), "--out", str(tmp_path / "png")]) == 2


def test_a_failed_recording_leaves_the_old_pair_intact(tmp_path, one_trial, monkeypatch):
    """The CSV was written, then the truth file failed: a new CSV beside an old truth file."""
    import geopose.recording as R
    from geopose.__main__ import main
    clip = one_trial[0] / "bvh" / "90_01.bvh"
    assert main(["recording", "--file", str(clip), "--out", str(tmp_path), "--seconds", "1"]) == 0
    before = {f.name: f.read_bytes() for f in tmp_path.iterdir()}
    monkeypatch.setattr(R, "_write_truth", lambda *a, **k: (_ for _ in ()).throw(OSError(28, "No space left")))
    with pytest.raises(OSError):
        main(["recording", "--file", str(clip), "--out", str(tmp_path), "--seconds", "1.5"])
    assert {f.name: f.read_bytes() for f in tmp_path.iterdir()} == before
    (tmp_path / "dir").mkdir()
    (tmp_path / "dir" / "replay.csv").mkdir()
    with pytest.raises(SystemExit, match=re.escape(f"recording: {tmp_path / 'dir' / 'replay.csv'} is a folder")):
        main(["recording", "--file", str(clip), "--out", str(tmp_path / "dir")])


ASF_AXIS = [i for i, l in enumerate(ASF) if l.strip().startswith("axis 0 0 0")][2]
ASF_DOF = [i for i, l in enumerate(ASF) if l.strip().startswith("dof")][4]
ASF_ORDER = _index(ASF, "order TX")


@pytest.mark.parametrize("name,asf,line,words", [
    ("axis-order-typo", _set(ASF, ASF_AXIS, "     axis 0 0 0  XYQ"), ASF_AXIS + 1, ["axis order 'XYQ' is not an order"]),
    ("axis-order-short", _set(ASF, ASF_AXIS, "     axis 0 0 0  XY"), ASF_AXIS + 1, ["axis order 'XY'"]),
    ("root-axis", _set(ASF, _index(ASF, "axis XYZ"), "   axis XXZ"), _index(ASF, "axis XYZ") + 1, ["axis order 'XXZ'"]),
    ("dof-typo", _set(ASF, ASF_DOF, "    dof rx ry rzz"), ASF_DOF + 1, ["unknown dof 'rzz'"]),
    ("dof-repeated", _set(ASF, ASF_DOF, "    dof rx rx rz"), ASF_DOF + 1, ["repeated dof in rx rx rz"]),
    ("root-order-typo", _set(ASF, ASF_ORDER, "   order TX TY TZ RX RY RW"), ASF_ORDER + 1, ["unknown dof 'rw'"]),
])
def test_asf_axis_orders_and_dofs_are_checked(tmp_path, name, asf, line, words):
    """A dof typo ("rzz") was dropped silently, the bone then never turned about z; an axis order
    typo raised a bare KeyError with no line."""
    asf_path, amc_path = _amc_pair(tmp_path, asf=asf)
    with pytest.raises(MocapError) as e:
        load_motion(amc_path)
    assert (e.value.file, e.value.line) == (str(asf_path), line), str(e.value)
    for w in words:
        assert w in e.value.reason, str(e.value)


def test_a_bvh_joint_without_a_name_is_named(tmp_path):
    """`JOINT` then `{` took the brace as the name and the OFFSET went to the parent joint."""
    k = _index(BVH, "JOINT Spine")
    lines = _set(BVH, k, "\tJOINT")
    expect(S.write(tmp_path / "noname.bvh", lines), k + 1, "JOINT without a name (found '{')")


def test_a_model_config_of_absurd_size_is_refused_before_any_allocation(tmp_path):
    """lstm_hidden 10^6 made the loader build a 16 TB network first (a RuntimeError traceback)."""
    from geopose.train import model_from_checkpoint
    for bad, words in (({"lstm_hidden": 10 ** 6}, "does not match tensor 'units.0.lstm.weight_hh_l0' ([400, 100])"),
                       ({"final_fc": 10 ** 9}, "does not match tensor 'final.0.weight'"),
                       ({"x_dim": 28}, "x_dim 28 with heading_history_s () (expected 27)"), ({"y_dim": 112}, "y_dim 112: the runtime's is 111")):
        state = _plain_checkpoint()
        state["model_config"].update(bad)
        torch.save(state, tmp_path / "cfg.pt")
        with pytest.raises(SystemExit) as e:
            model_from_checkpoint(tmp_path / "cfg.pt")
        assert words in str(e.value), str(e.value)


def test_train_init_and_ship_check_the_network_first(tmp_path, eight_trials):
    """--init of another shape raised load_state_dict's RuntimeError traceback; ship copied a NaN network."""
    from geopose.__main__ import main
    from geopose.model import GeoPoseNet, ModelConfig
    net = GeoPoseNet(ModelConfig(lstm_hidden=50))
    torch.save({**_plain_checkpoint(), "model": net.state_dict(), "model_config": net.cfg.to_dict()}, tmp_path / "small.pt")
    with pytest.raises(SystemExit, match="--init .*small.pt is a network of another shape"):
        main(["train", "--dataset", str(eight_trials[1]), "--out", str(tmp_path / "run"), "--init", str(tmp_path / "small.pt")])
    with pytest.raises(SystemExit, match="tensor 'units.3.lstm.weight_hh_l0' has 1 non-finite"):
        main(["ship", "--checkpoint", str(_nan_checkpoint(tmp_path)), "--out", str(tmp_path / "shipped.pt")])
    assert not (tmp_path / "shipped.pt").exists() and not (tmp_path / "run" / "checkpoint.pt").exists()


def test_a_dataset_with_non_finite_values_is_refused(tmp_path, one_trial):
    import shutil
    from geopose.dataset import Dataset
    ds = tmp_path / "ds"
    shutil.copytree(one_trial[1], ds)
    with np.load(ds / "data.npz") as d:
        arrays = {k: d[k] for k in d.files}
    arrays["y"][7, 3] = np.nan
    np.savez(ds / "data.npz", **arrays)
    with pytest.raises(SystemExit, match=re.escape(f"dataset {ds}: data.npz's y holds non-finite values")):
        Dataset.load(ds)


def test_acceptance_names_a_missing_runs_folder_or_a_broken_summary(tmp_path):
    """A FileNotFoundError or JSONDecodeError traceback."""
    from geopose.__main__ import main
    with pytest.raises(SystemExit, match=re.escape(f"acceptance: --runs {tmp_path / 'none'} is not a folder")):
        main(["acceptance", "--runs", str(tmp_path / "none"), "--out", str(tmp_path / "a.md")])
    f = tmp_path / "runs" / "geopose" / "eye175" / "summary.json"
    f.parent.mkdir(parents=True)
    f.write_text('{"streaming": {')
    with pytest.raises(SystemExit, match=re.escape(f"acceptance: {f}: unreadable summary")):
        main(["acceptance", "--runs", str(tmp_path / "runs"), "--out", str(tmp_path / "a.md")])
    assert not (tmp_path / "a.md").exists()


def test_negative_seeds_and_steps_are_named_before_any_work(tmp_path, monkeypatch):
    """`prepare --seed -1` read every clip, then numpy refused the seed with a traceback;
    `recording --seed -1` the same after loading the clip; `pelvis-pitch --every 0` a bare
    "slice step cannot be zero"."""
    from geopose.__main__ import main
    from geopose.dataset import prepare
    S.write_clips(tmp_path / "mocap")
    _no_clip_may_be_read(monkeypatch)
    with pytest.raises(SystemExit, match="prepare: --seed -1 must be >= 0"):
        prepare(tmp_path / "mocap", tmp_path / "out", seed=-1, workers=1, progress=False)
    with pytest.raises(SystemExit, match="recording: --seed -1 must be >= 0"):
        main(["recording", "--file", str(tmp_path / "mocap" / "bvh" / "90_01.bvh"), "--out", str(tmp_path / "r"),
              "--seed", "-1"])
    with pytest.raises(SystemExit, match="pelvis-pitch: --every 0 must be >= 1"):
        main(["pelvis-pitch", "--data", str(tmp_path / "mocap"), "--every", "0"])
