"""The canonical skeleton of Documentation~/conventions.md: 18 rotation joints (Y order) + 4 ends."""
from __future__ import annotations

import numpy as np

JOINTS = (
    "pelvis", "spine1", "spine2", "spine3", "neck", "head",
    "left_collar", "left_shoulder", "left_elbow",
    "right_collar", "right_shoulder", "right_elbow",
    "left_hip", "left_knee", "right_hip", "right_knee", "left_ankle", "right_ankle",
)
ENDS = ("left_wrist", "right_wrist", "left_toe", "right_toe")
POINTS = JOINTS + ENDS
N_ROT = len(JOINTS)      # 18: pelvis + the paper's 17 articulated joints
N_POINTS = len(POINTS)   # 22
PARENTS = np.array([
    -1, 0, 1, 2, 3, 4,
    3, 6, 7,
    3, 9, 10,
    0, 12, 0, 14, 13, 15,
    8, 11, 16, 17,
])
INDEX = {n: i for i, n in enumerate(POINTS)}

# The p-LSTM units (the paper's propagating chain): which joints each unit emits, in Y order.
UNITS = (
    ("pelvis",),
    ("spine1", "spine2", "spine3"),
    ("neck", "head"),
    ("left_collar", "left_shoulder", "left_elbow"),
    ("right_collar", "right_shoulder", "right_elbow"),
    ("left_hip", "left_knee"),
    ("right_hip", "right_knee"),
    ("left_ankle",),
    ("right_ankle",),
)
UPPER_UNITS = (1, 2, 3, 4)   # dropped from the pose cue between units 5 and 6 (elimination)

UPPER_POINTS = tuple(INDEX[n] for n in ("spine1", "spine2", "spine3", "neck", "head", "left_collar",
                                          "left_shoulder", "left_elbow", "right_collar",
                                          "right_shoulder", "right_elbow", "left_wrist", "right_wrist"))
LOWER_POINTS = tuple(INDEX[n] for n in ("left_hip", "left_knee", "right_hip", "right_knee",
                                          "left_ankle", "right_ankle", "left_toe", "right_toe"))
HAND_POINTS = (INDEX["left_wrist"], INDEX["right_wrist"])
FOOT_POINTS = (INDEX["left_toe"], INDEX["right_toe"], INDEX["left_ankle"], INDEX["right_ankle"])

TRACKERS = ("head", "left", "right")
X_DIM = 27
Y_DIM = 3 + 6 + 6 * (N_ROT - 1)   # 111

# Imaginary tracker offsets in the joint's canonical frame (metres): between the eyes for the HMD,
# along the T-pose hand towards the fingers for the controllers.
HMD_OFFSET = np.array([0.0, 0.08, 0.10])
CONTROLLER_OFFSET = {"left": np.array([-0.08, 0.0, 0.0]), "right": np.array([0.08, 0.0, 0.0])}


def unit_slices():
    """Y-slices each unit emits: unit 0 (pelvis) owns Y[0:9]; joint j >= 1 owns Y[9+6(j-1):15+6(j-1)]."""
    out = []
    for unit in UNITS:
        idx = []
        for name in unit:
            j = INDEX[name]
            idx.extend(range(0, 9) if j == 0 else range(9 + 6 * (j - 1), 15 + 6 * (j - 1)))
        out.append(np.array(idx))
    return out

# Canonical T-pose bone directions (body frame: +X right, +Y up, +Z forward) and the point each
# rotation joint's bone points at. A loader rotates each joint's rest frame so that its bone
# points this way: sources whose rest pose is not a T-pose (3ds Max: arms down; Daz forearms)
# then share one meaning of "identity". Joints without an entry keep the rest facing only.
_L, _R = np.array([-1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
_UPV, _DOWN = np.array([0.0, 1.0, 0.0]), np.array([0.0, -1.0, 0.0])
_FOOT = np.array([0.0, -0.2, 1.0]) / np.linalg.norm([0.0, -0.2, 1.0])
REST_BONES = {
    "spine1": ("spine2", _UPV), "spine2": ("spine3", _UPV), "spine3": ("neck", _UPV), "neck": ("head", _UPV),
    "left_collar": ("left_shoulder", _L), "left_shoulder": ("left_elbow", _L), "left_elbow": ("left_wrist", _L),
    "right_collar": ("right_shoulder", _R), "right_shoulder": ("right_elbow", _R), "right_elbow": ("right_wrist", _R),
    "left_hip": ("left_knee", _DOWN), "left_knee": ("left_ankle", _DOWN), "left_ankle": ("left_toe", _FOOT),
    "right_hip": ("right_knee", _DOWN), "right_knee": ("right_ankle", _DOWN), "right_ankle": ("right_toe", _FOOT),
}
# The hands have no end point in the canonical skeleton: they take the forearm's correction.
REST_SAME_AS = {"left_wrist": "left_elbow", "right_wrist": "right_elbow"}

# A reference adult (about 1.70 m standing), the mean of the prepared CMU + HDM05 clips rounded and
# made symmetric: offsets in the parent's canonical frame, metres. Used by the golden vectors and
# as the default skeleton where no rig or clip gives one; golden-frame.json carries it and the C#
# default (Runtime/Core CanonicalSkeleton.DefaultOffsets) is tested equal to it.
REFERENCE_OFFSETS = np.array([
    [0.0, 0.0, 0.0],
    [0.0, 0.123, 0.027], [0.0, 0.132, 0.0], [0.0, 0.112, 0.0], [0.0, 0.093, 0.0], [0.0, 0.091, 0.0],
    [0.0, 0.002, 0.0], [-0.218, 0.0, 0.0], [-0.283, 0.0, 0.0],
    [0.0, 0.002, 0.0], [0.218, 0.0, 0.0], [0.283, 0.0, 0.0],
    [-0.086, -0.100, 0.041], [0.0, -0.405, 0.0], [0.086, -0.100, 0.041], [0.0, -0.405, 0.0],
    [0.0, -0.434, 0.0], [0.0, -0.434, 0.0],
    [-0.186, 0.0, 0.0], [0.186, 0.0, 0.0], [0.0, -0.027, 0.136], [0.0, -0.027, 0.136],
])
REFERENCE_PELVIS_HEIGHT = 0.98   # metres, mean over the prepared clips
# Where the reference adult's ankles stand above the floor, metres: the median height of the lower
# ankle over the upright frames of the prepared CMU + HDM05 clips (a mocap ankle is a joint centre,
# its toe point the ball of the foot: the sole lies below both). A runtime stands its default rig on it.
REFERENCE_ANKLE_HEIGHT = 0.085
# A standing player's HMD height over the HMD height of their own rest pose stood on
# REFERENCE_ANKLE_HEIGHT (scaled by the legs): the median over clips of the 90th percentile of the HMD
# height while it moves slower than 0.2 m/s, over the prepared CMU + HDM05 + ReActIdle clips (0.964,
# 0.964 and 0.968 per dataset). People stand a few percent below their rest pose, so a runtime matches
# a user's measured standing eye height to this share of its rig's rest eye height.
STANDING_EYE_SHARE = 0.967
