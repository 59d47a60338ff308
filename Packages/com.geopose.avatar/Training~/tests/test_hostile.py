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
    expect(p, len(noise.decode("latin-1").splitlines()), "no MOTION section")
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
    with pytest.raises(SystemExit, match=re.escape(f"cannot write to --out {a_file / 'sub'}")):
        prepare(tmp_path / "mocap", a_file / "sub", workers=1, progress=False)
    if os.name == "posix" and os.geteuid() != 0:     # root writes anywhere
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        try:
            with pytest.raises(SystemExit, match="cannot write to --out"):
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
             "model_config": net.cfg.to_dict(), "history": [{"step": 0, "train": float("nan"), "val": 0.5}]}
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
    with pytest.raises(SystemExit, match="output is not finite"):
        export_models(tmp_path / "huge.pt", out, golden=out)
    assert not out.exists()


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
