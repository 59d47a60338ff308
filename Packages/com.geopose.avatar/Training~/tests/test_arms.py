"""Arm composition: the arms of one clip over the standing body of another, with the trackers
re-derived by forward kinematics. Checked against the two source clips directly and against a
forward kinematics written out here, joint by joint, from the clips' own global rotations."""
import numpy as np
import pytest
import torch

from geopose import features as F
from geopose import geometry as g
from geopose import skeleton as sk
from geopose.augment import ARM_JOINTS, ArmComposer, ArmConfig, compose_arms, standing_starts
from geopose.train import TrainConfig

ARM_POINTS = set(ARM_JOINTS) | {sk.INDEX["left_wrist"], sk.INDEX["right_wrist"]}
BODY_POINTS = [j for j in range(sk.N_POINTS) if j not in ARM_POINTS]
BODY_JOINTS = [j for j in range(sk.N_ROT) if j not in ARM_JOINTS]


def _clip(seed, t=60, walk=0.0, legs=0.6, offsets=sk.REFERENCE_OFFSETS):
    """A smooth clip: random local rotations (those of the pelvis, spine and legs scaled by `legs`),
    the pelvis moving forward at `walk` m/s, its own random hand rotations (the wrists are not their
    forearm's rotation)."""
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(sk.N_POINTS, 3))
    amp = rng.uniform(-0.8, 0.8, size=(sk.N_POINTS,))
    amp[[j for j in range(sk.N_ROT) if j not in ARM_JOINTS]] *= legs
    phase = np.linspace(0, 2, t)[:, None]
    local = g.axis_angle(np.broadcast_to(axes, (t, sk.N_POINTS, 3)), amp * np.sin(3 * phase + np.arange(sk.N_POINTS)))
    local[:, 0] = g.rot_y(0.7 + 0.3 * legs * phase[:, 0]) @ local[:, 0]
    pelvis = np.stack([np.full(t, 0.4), np.full(t, 0.95), walk * np.arange(t) / 60.0], -1)
    pos, glob = F.forward_kinematics(pelvis, local[:, : sk.N_ROT], offsets)
    rot = np.concatenate([glob, glob[:, [sk.PARENTS[j] for j in range(sk.N_ROT, sk.N_POINTS)]]], 1)
    for w in ("left_wrist", "right_wrist"):
        rot[:, sk.INDEX[w]] = rot[:, sk.INDEX[w]] @ local[:, sk.INDEX[w]]
    return F.Clip(f"synthetic-{seed}", 60.0, rot, pos, np.array(offsets, dtype=float))


def _hand_fk(arms: F.Clip, body: F.Clip):
    """The composed controllers, one joint at a time: the body's own spine3 frame, then each arm
    joint turned by the arm clip's rotation relative to its parent, along the body's bones."""
    out = []
    for side in ("left", "right"):
        chain = [sk.INDEX[f"{side}_{n}"] for n in ("collar", "shoulder", "elbow", "wrist")]
        parent = sk.INDEX["spine3"]
        r, p = body.rotations[:, parent], body.positions[:, parent]
        for j in chain:
            p = p + np.einsum("tij,j->ti", r, body.offsets[j])
            rel = np.swapaxes(arms.rotations[:, sk.PARENTS[j]], -1, -2) @ arms.rotations[:, j]
            r = r @ rel
        out.append((p + np.einsum("tij,j->ti", r, sk.CONTROLLER_OFFSET[side]), r))
    return out


@pytest.fixture(scope="module")
def pair():
    arms = _clip(1)
    body = _clip(2, legs=0.2, offsets=sk.REFERENCE_OFFSETS * 1.12)
    xa, ya, _, _ = F.features(arms)
    _, yb, ob, mb = F.features(body)
    composed = compose_arms(xa, ya, yb, ob, mb, body.offsets)
    return arms, body, composed


def test_body_joints_are_the_body_clips(pair):
    _, body, c = pair
    np.testing.assert_allclose(c.positions[:, BODY_POINTS], body.positions[:, BODY_POINTS], atol=1e-9)
    np.testing.assert_allclose(c.rotations[:, BODY_JOINTS], body.rotations[:, BODY_JOINTS], atol=1e-9)


def test_arm_locals_are_the_arm_clips(pair):
    arms, body, c = pair
    la, lb, lc = (F.local_rotations(k.rotations) for k in (arms, body, c))
    np.testing.assert_allclose(lc[:, list(ARM_JOINTS)], la[:, list(ARM_JOINTS)], atol=1e-9)
    assert np.abs(lc[:, list(ARM_JOINTS)] - lb[:, list(ARM_JOINTS)]).max() > 0.3   # the body's own arms are gone
    for w, e in (("left_wrist", "left_elbow"), ("right_wrist", "right_elbow")):
        wa = np.swapaxes(arms.rotations[:, sk.INDEX[e]], -1, -2) @ arms.rotations[:, sk.INDEX[w]]
        wc = np.swapaxes(c.rotations[:, sk.INDEX[e]], -1, -2) @ c.rotations[:, sk.INDEX[w]]
        np.testing.assert_allclose(wc, wa, atol=1e-9)


def test_trackers_equal_an_independent_forward_kinematics(pair):
    arms, body, c = pair
    x, y, origin, m = F.features(c)
    tp, tr = F.decode_trackers(x, origin, m)
    for k, (p, r) in enumerate(_hand_fk(arms, body), start=1):
        np.testing.assert_allclose(tp[:, k], p, atol=1e-6)
        np.testing.assert_allclose(tr[:, k], r, atol=1e-6)
    hp, hr = F.trackers(body)
    np.testing.assert_allclose(tp[:, 0], hp[:, 0], atol=1e-6)        # the HMD is the body's
    np.testing.assert_allclose(tr[:, 0], hr[:, 0], atol=1e-6)
    assert np.linalg.norm(tp[:, 1:] - hp[:, 1:], axis=-1).max() > 0.1  # and the controllers are not
    # Y is the composed pose in the composed avatar frame
    pp, _ = F.decode_y(y, origin, m, c.offsets)
    np.testing.assert_allclose(pp, c.positions, atol=1e-6)


def _arrays(clips):
    feats = [F.features(c) for c in clips]
    cat = [np.concatenate([f[i] for f in feats]).astype(np.float32) for i in range(4)]
    starts = np.cumsum([0] + [c.frames for c in clips])
    runs = [(int(starts[i]), int(starts[i + 1]), i) for i in range(len(clips))]
    return cat, np.stack([c.offsets for c in clips]).astype(np.float32), starts, runs


def test_only_standing_stretches_lend_their_body():
    walking, standing = _clip(3, t=300, walk=1.2), _clip(4, t=300, legs=0.0)
    (x, y, o, m), off, starts, runs = _arrays([walking, standing])
    s = standing_starts(y, o, m, off, runs, 140, 0.2)
    assert len(s) > 0 and (s >= starts[1]).all() and (s + 140 <= starts[2]).all()
    assert len(standing_starts(y, o, m, off, runs, 301, 0.2)) == 0


def test_composer_rows_are_compositions_and_the_body_moves_on():
    arms, standing = _clip(5, t=200), _clip(6, t=300, legs=0.0)
    (x, y, o, m), off, starts, runs = _arrays([arms, standing])
    clip_of = np.searchsorted(starts, np.arange(len(x)), side="right") - 1
    comp = ArmComposer(ArmConfig(p=1.0), y, o, m, off, clip_of, runs, 70, 2, np.random.default_rng(0))
    assert comp.on.all()
    body0 = comp.body.copy()
    for k in range(2):
        xb = torch.from_numpy(np.stack([x[35 * k:35 * k + 35], x[100 + 35 * k:135 + 35 * k]]))
        yb = torch.from_numpy(np.stack([y[35 * k:35 * k + 35], y[100 + 35 * k:135 + 35 * k]]))
        xc, yc = comp(xb, yb)
        for r in range(2):
            idx = body0[r] + 35 * k + np.arange(35)
            want = compose_arms(xb[r].numpy(), yb[r].numpy(), y[idx], o[idx], m[idx], off[1])
            ex, ey, _, _ = F.features(want)
            np.testing.assert_allclose(xc[r].numpy(), ex, atol=1e-5)
            np.testing.assert_allclose(yc[r].numpy(), ey, atol=1e-5)
            assert np.abs(xc[r].numpy() - xb[r].numpy()).max() > 0.05


def test_off_by_default_and_bad_settings_are_named():
    assert TrainConfig().arm_config.p == 0.0
    comp = ArmComposer(ArmConfig(), None, None, None, None, None, [], 140, 4, np.random.default_rng(0))
    x, y = torch.zeros(4, 35, 27), torch.zeros(4, 35, 111)
    assert comp(x, y)[0] is x
    for bad, word in (({"p": 1.5}, "arms.p"), ({"q": 0.5}, "unknown"), ({"p": 0.5, "still_m_per_s": 0}, "still"),
                      ([0.5], "object")):
        with pytest.raises(ValueError, match=word):
            TrainConfig(arms=bad)
    walking = _clip(7, t=200, walk=1.2)
    (x, y, o, m), off, starts, runs = _arrays([walking])
    with pytest.raises(SystemExit, match="stands still"):
        ArmComposer(ArmConfig(p=0.5), y, o, m, off, np.zeros(len(x), int), runs, 140, 4, np.random.default_rng(0))


def test_recording_with_the_arms_of_another_clip(mocap_dir, tmp_path):
    import json
    from geopose.recording import write_recording
    body, arms = mocap_dir / "cmu/asf-amc/29/29_07.amc.gz", mocap_dir / "cmu/asf-amc/17/17_10.amc.gz"
    _, plain = write_recording(body, tmp_path, seconds=1.0, rate=90, name="plain")
    csv, mixed = write_recording(body, tmp_path, seconds=1.0, rate=90, name="mixed", arms_from=arms, arms_start=15)
    p, q = (np.array(json.loads(f.read_text())["positions"]) for f in (plain, mixed))
    np.testing.assert_allclose(q[:, BODY_POINTS], p[:, BODY_POINTS], atol=2e-5)   # 5 decimals in the file
    assert np.abs(q[:, sorted(ARM_POINTS)] - p[:, sorted(ARM_POINTS)]).max() > 0.1
    assert "with the arms of 17_10.amc.gz from frame 900" in csv.read_text().splitlines()[0]
    assert json.loads(mixed.read_text())["arms_from"] == {"source": "17_10.amc.gz", "start_frame": 900}
    with pytest.raises(SystemExit, match="arms-start"):
        write_recording(body, tmp_path, seconds=1.0, name="late", arms_from=arms, arms_start=23.0)
