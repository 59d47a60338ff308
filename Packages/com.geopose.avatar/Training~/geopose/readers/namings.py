"""One name-mapping table per source skeleton naming: canonical point -> source joint.

The canonical 22 points and their order are fixed in Documentation~/conventions.md. A table
entry is one of
  "Name"              the source joint (BVH joint / ASF bone). Its position is where the joint
                      sits (for an ASF bone: where the bone STARTS, i.e. its parent's end) and its
                      rotation is that joint's global rotation (it orients the bone that starts
                      there, in BVH and ASF alike).
  End("Name")         the far end of that joint's bone (BVH End Site / single child, ASF bone
                      end); rotation = that joint's global rotation.
  Mid("A", "B")       VIRTUAL point for a naming that lacks a canonical joint: position = midpoint
                      of source joints A and B (its canonical parent's and child's source joints),
                      rotation = A's global rotation (the parent source joint).

Virtual / substituted points, by naming:
  daz:  spine3 = Mid(chest, neck) with chest's rotation (Daz has only abdomen, chest between hip
        and neck); left/right_toe = End(lFoot/rFoot), the foot's end site (Daz has no toe joint;
        the end site lies where CMU's toe base is, about 12 cm ahead of the ankle).
  cgspeed, cgspeed-3dsmax: no virtual point, but the conversion gave the CMU thorax bone zero
        length, so spine2 (Spine1/Chest2) and spine3 (Neck/lowerneck) and the collars coincide,
        and everything above the chest sits ~11 cm lower than in the ASF of the same subject.

The standing height is the head joint (the base of the skull) plus HEAD_MARGIN_M, minus the
lowest rest-pose point (toe end). One rule for every naming: the Daz head has no end site, and
the CMU head end site stops ~10 cm short of the crown (CMU ASF heights would come out 1.42-1.61 m).
The cgspeed heights are ~11 cm below the ASF ones of the same subject (the lost thorax length).
"asf" is also the naming of a BVH that uses the ASF bone names (CMU 16_01/16_02 in the Daz folder:
root "hip", ASF units, no T-pose frame); the BVH reader calls its root "root".
A new naming is one more table (plus its marker joints in DETECT).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Iterable, Union

CANONICAL = (
    "pelvis", "spine1", "spine2", "spine3", "neck", "head",
    "left_collar", "left_shoulder", "left_elbow",
    "right_collar", "right_shoulder", "right_elbow",
    "left_hip", "left_knee", "right_hip", "right_knee",
    "left_ankle", "right_ankle", "left_wrist", "right_wrist", "left_toe", "right_toe",
)


@dataclass(frozen=True)
class End:
    joint: str


@dataclass(frozen=True)
class Mid:
    a: str
    b: str


@dataclass(frozen=True)
class Lerp:
    """VIRTUAL point at fraction t of the way from source joint a to b, with a's rotation (the
    automatic mapping's spine joints where one source bone must hold more than one)."""
    a: str
    b: str
    t: float


Entry = Union[str, End, Mid, Lerp]

# Head joint (base of the skull) to the crown: the Daz eyes sit 8 cm above the head joint and
# the crown ~12 cm above the eyes.
HEAD_MARGIN_M = 0.20


def _sides(**kw: str) -> Dict[str, Entry]:
    return kw


TABLES: Dict[str, Dict[str, Entry]] = {
    # CMU BVH, cgspeed "MotionBuilder-friendly": joint = start of the ASF bone of the same place.
    "cgspeed": {
        "pelvis": "Hips", "spine1": "Spine", "spine2": "Spine1", "spine3": "Neck",
        "neck": "Neck1", "head": "Head",
        "left_collar": "LeftShoulder", "left_shoulder": "LeftArm", "left_elbow": "LeftForeArm",
        "right_collar": "RightShoulder", "right_shoulder": "RightArm", "right_elbow": "RightForeArm",
        "left_hip": "LeftUpLeg", "left_knee": "LeftLeg", "right_hip": "RightUpLeg",
        "right_knee": "RightLeg", "left_ankle": "LeftFoot", "right_ankle": "RightFoot",
        "left_wrist": "LeftHand", "right_wrist": "RightHand",
        "left_toe": "LeftToeBase", "right_toe": "RightToeBase",
    },
    # CMU BVH, cgspeed "3ds Max-friendly" (131_*): same skeleton, other names; arms hang down in
    # its rest pose.
    "cgspeed-3dsmax": {
        "pelvis": "Hips", "spine1": "Chest", "spine2": "Chest2", "spine3": "lowerneck",
        "neck": "Neck", "head": "Head",
        "left_collar": "LeftCollar", "left_shoulder": "LeftShoulder", "left_elbow": "LeftElbow",
        "right_collar": "RightCollar", "right_shoulder": "RightShoulder", "right_elbow": "RightElbow",
        "left_hip": "LeftHip", "left_knee": "LeftKnee", "right_hip": "RightHip",
        "right_knee": "RightKnee", "left_ankle": "LeftAnkle", "right_ankle": "RightAnkle",
        "left_wrist": "LeftWrist", "right_wrist": "RightWrist",
        "left_toe": "LeftToe", "right_toe": "RightToe",
    },
    # CMU BVH, cgspeed "Daz-friendly" (centimetres).
    "daz": {
        "pelvis": "hip", "spine1": "abdomen", "spine2": "chest", "spine3": Mid("chest", "neck"),
        "neck": "neck", "head": "head",
        "left_collar": "lCollar", "left_shoulder": "lShldr", "left_elbow": "lForeArm",
        "right_collar": "rCollar", "right_shoulder": "rShldr", "right_elbow": "rForeArm",
        "left_hip": "lThigh", "left_knee": "lShin", "right_hip": "rThigh", "right_knee": "rShin",
        "left_ankle": "lFoot", "right_ankle": "rFoot",
        "left_wrist": "lHand", "right_wrist": "rHand",
        "left_toe": End("lFoot"), "right_toe": End("rFoot"),
    },
    # ASF/AMC bones (CMU and HDM05): a point is where the bone starts.
    "asf": {
        "pelvis": "root", "spine1": "upperback", "spine2": "thorax", "spine3": "lowerneck",
        "neck": "upperneck", "head": "head",
        "left_collar": "lclavicle", "left_shoulder": "lhumerus", "left_elbow": "lradius",
        "right_collar": "rclavicle", "right_shoulder": "rhumerus", "right_elbow": "rradius",
        "left_hip": "lfemur", "left_knee": "ltibia", "right_hip": "rfemur", "right_knee": "rtibia",
        "left_ankle": "lfoot", "right_ankle": "rfoot",
        "left_wrist": "lwrist", "right_wrist": "rwrist",
        "left_toe": "ltoes", "right_toe": "rtoes",
    },
}

# Top of the head for the standing height: End(j) = j's end site, a plain name = that joint plus
# HEAD_MARGIN_M.
HEAD_TOP: Dict[str, Entry] = {"cgspeed": "Head", "cgspeed-3dsmax": "Head", "daz": "head", "asf": "head"}

# Every joint/bone name of each naming as the files have it (the ASF root is "root"). A name
# outside its naming's set is reported as unknown; the naming of a file is the set it fits best.
JOINTS: Dict[str, frozenset] = {
    "cgspeed": frozenset(
        "Hips LHipJoint LeftUpLeg LeftLeg LeftFoot LeftToeBase RHipJoint RightUpLeg RightLeg "
        "RightFoot RightToeBase LowerBack Spine Spine1 Neck Neck1 Head LeftShoulder LeftArm "
        "LeftForeArm LeftHand LeftFingerBase LeftHandIndex1 LThumb RightShoulder RightArm "
        "RightForeArm RightHand RightFingerBase RightHandIndex1 RThumb".split()),
    "cgspeed-3dsmax": frozenset(
        "Hips LHipJoint LeftHip LeftKnee LeftAnkle LeftToe RHipJoint RightHip RightKnee "
        "RightAnkle RightToe lowerback Chest Chest2 lowerneck Neck Head LeftCollar LeftShoulder "
        "LeftElbow LeftWrist lhand LFingers LThumb RightCollar RightShoulder RightElbow "
        "RightWrist rhand RFingers RThumb".split()),
    "daz": frozenset(
        "hip abdomen chest neck head leftEye rightEye rCollar rShldr rForeArm rHand rThumb1 "
        "rThumb2 rIndex1 rIndex2 rMid1 rMid2 rRing1 rRing2 rPinky1 rPinky2 lCollar lShldr "
        "lForeArm lHand lThumb1 lThumb2 lIndex1 lIndex2 lMid1 lMid2 lRing1 lRing2 lPinky1 "
        "lPinky2 rButtock rThigh rShin rFoot lButtock lThigh lShin lFoot".split()),
    "asf": frozenset(
        "root lhipjoint lfemur ltibia lfoot ltoes rhipjoint rfemur rtibia rfoot rtoes lowerback "
        "upperback thorax lowerneck upperneck head lclavicle lhumerus lradius lwrist lhand "
        "lfingers lthumb rclavicle rhumerus rradius rwrist rhand rfingers rthumb".split()),
}

# Names that tell the BVH namings apart (all must be present).
DETECT: Dict[str, tuple] = {
    "cgspeed": ("Hips", "LeftUpLeg", "Spine1", "LeftForeArm"),
    "cgspeed-3dsmax": ("Hips", "LeftHip", "Chest2", "LeftElbow"),
    "daz": ("hip", "abdomen", "lThigh", "lShldr"),
    "asf": ("lfemur", "lhumerus", "thorax", "ltibia"),
}

# Default file unit, metres per unit, per naming; checked per clip by the standing height.
# cgspeed keeps the CMU ASF unit (length 0.45: 1/0.45 inch); Daz files are in centimetres.
# A BVH with ASF bone names keeps the ASF unit too (the ASF reader uses the ASF's own :units).
DEFAULT_UNIT = {"cgspeed": 0.0254 / 0.45, "cgspeed-3dsmax": 0.0254 / 0.45, "daz": 0.01,
                "asf": 0.0254 / 0.45}

# Namings whose first frame is the converter's T-pose, not motion. The Daz files are cgspeed
# conversions too (08_01: 278 frames against the AMC's 277, frame 0 a T-pose). The 3ds Max files
# (131_*) are not: their frame 0 is motion, continuous with frame 1, so it is kept.
TPOSE_FIRST_FRAME = {"cgspeed", "daz"}


def source_names(entry: Entry) -> tuple:
    if isinstance(entry, End):
        return (entry.joint,)
    if isinstance(entry, (Mid, Lerp)):
        return (entry.a, entry.b)
    return (entry,)


def needed_names(naming: str) -> set:
    out = set()
    for e in list(TABLES[naming].values()) + [HEAD_TOP[naming]]:
        out.update(source_names(e))
    return out


def best_naming(names: Iterable[str]) -> str:
    """The naming whose joint set shares the most names with ``names`` (the root excluded)."""
    names = set(names)
    return max(JOINTS, key=lambda n: len(names & JOINTS[n]))


def detect_naming(names: Iterable[str]) -> str:
    """The naming whose marker joints are all in ``names``; ValueError when none or several fit."""
    names = set(names)
    hits = [n for n, markers in DETECT.items() if all(m in names for m in markers)]
    if len(hits) != 1:
        raise ValueError(f"cannot tell the skeleton naming (matches: {hits or 'none'})")
    return hits[0]
