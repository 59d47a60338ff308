"""Automatic skeleton mapping: any BVH hierarchy -> the canonical 22 points, without a table.

The mapping is read from the hierarchy's shape, in this order:
  pelvis  the first joint from the root where three long branches leave (two legs and the spine);
          "long" is at least LONG_BRANCH of the longest one, so stubs (Blender's pelvis.L) are not
          counted. The spine is the branch that forks again into two long branches (the arms),
          then the one with the most leaves.
  arms    walking up the spine, the first joint with two long children that form a left/right
          pair: each is an arm; the walk goes on through the joint's longest other child.
  head    the first joint above the arms named like a head (HEAD_WORDS, not END_WORDS); without
          such a name, the joint where a short pair named left/right branches (eyes), or the
          walk's last joint that is not a head-top marker.
  limbs   each limb follows its longest path. Joints at the same rest position form one group (a
          rotation joint takes the group's last joint, whose bone leaves that position; an end
          point takes its first). Joints named like twist/roll bones are skipped.
          Arm: the hand is the first joint named like a hand or wrist, else the first that forks
          (fingers), else the chain's end; of the groups before it the first is the collar, then
          shoulder and elbow. Leg: groups at the pelvis are skipped; the thigh and shin are the
          two consecutive bones of largest total length; the toe is the next joint or the foot's
          end.
  spine   spine1-3 and neck between the pelvis and the head: spine joints at the pelvis are
          skipped, the last real joint below the head is the neck; missing joints are placed on
          the longest bones (midpoints, or fractions where one bone takes several), extra ones are
          dropped keeping those nearest the reference skeleton's proportions.
Left and right come from the names of each pair (what differs between them: L/R, left/right,
.L/.R, a leading l/r), else from the rest pose (left = up x forward, forward from the feet).
The unit is the one of UNITS that gives a standing height in 1.4-2.0 m (the head joint plus
namings.HEAD_MARGIN_M above the lowest rest point, as for the hand tables).
The rest pose is the zero-rotation pose when it stands (spine up, legs down: T-pose or A-pose);
otherwise a T-pose is built from the hierarchy and the clip's mean pose (build_tpose).
The root's position channels are read as offsets from its OFFSET when, read as positions, they
leave the feet far below the floor all clip long (root_channels_relative; ReActIdle).
A file whose names fit one of the hand tables keeps that naming (its first-frame T-pose and its
source calibration); any other is naming "auto".
Every walk is a loop over joints: no recursion, however deep the hierarchy.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import numpy as np

from ..errors import MocapError
from . import namings
from .namings import End, Entry, Lerp, Mid

LONG_BRANCH = 0.3         # a branch counts when its reach is this share of the longest sibling's
ARM_REACH = 0.35          # an arm reaches at least this share of a leg's reach
SAME_POINT = 2e-3         # joints closer than this share of the leg reach share one rest point
HEAD_WORDS = ("head", "skull", "face", "cranium")
END_WORDS = ("end", "top", "nub", "tip", "site", "eye", "jaw")
HAND_WORDS = ("hand", "wrist", "palm")
TWIST_WORDS = ("twist", "roll")
SIDE_WORDS = (("left", "right"), ("lft", "rgt"), ("l", "r"))
# Metres per file unit: metres, centimetres, millimetres, inches, the CMU ASF unit (1/0.45 inch).
UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "inch": 0.0254, "CMU unit (1/0.45 inch)": 0.0254 / 0.45}
# Reference proportions: cumulative share of the pelvis-to-neck length at spine1, spine2, spine3.
_REF_SPINE = (0.272, 0.557, 0.80)


class UnmappableSkeleton(MocapError):
    """The hierarchy lacks a chain the canonical skeleton needs; ``chain`` names it."""

    def __init__(self, path, line, chain: str, why: str):
        self.chain = chain
        super().__init__(path, line, f"cannot map the skeleton: no {chain} found ({why})")


@dataclass
class AutoMapping:
    """What the automatic mapping understood of one hierarchy."""
    table: Dict[str, Entry]          # canonical point -> source entry, as namings.TABLES
    head_top: str                    # the head joint (the standing height adds HEAD_MARGIN_M)
    naming: str                      # a hand table's naming the names fit, else "auto"
    unit: float                      # metres per file unit
    unit_name: str
    standing_height: float           # metres
    sides_from: str                  # "names" or "rest pose"
    invented: List[str] = field(default_factory=list)   # virtual points, in words
    notes: List[str] = field(default_factory=list)      # other things it decided
    tpose: Optional[np.ndarray] = None   # (J, 3, 3) global rotations of the built T-pose, if one was built
    rest_pos: Optional[np.ndarray] = None  # (J, 3) the rest pose used (zero rotations, or the built T-pose)
    rest_end: Optional[np.ndarray] = None  # (J, 3) its end sites (NaN where none)


# --- the tree ------------------------------------------------------------------------------

class _Tree:
    """Children, rest positions and reaches of a parsed hierarchy (bvh._Joint list, parents first)."""

    def __init__(self, joints):
        self.joints = joints
        n = len(joints)
        self.names = [j.name for j in joints]
        self.children: List[List[int]] = [[] for _ in range(n)]
        for i, j in enumerate(joints):
            if j.parent >= 0:
                self.children[j.parent].append(i)
        self.pos = np.zeros((n, 3))          # rest: zero rotations, every joint at its OFFSET
        for i, j in enumerate(joints):
            self.pos[i] = j.offset if j.parent < 0 else self.pos[j.parent] + j.offset
        self.end = np.full((n, 3), np.nan)
        for i, j in enumerate(joints):
            if j.end is not None:
                self.end[i] = self.pos[i] + j.end
        self.reach = np.zeros(n)             # longest path length from the joint to a leaf
        self.leaves = np.zeros(n, dtype=int)
        self.size = np.ones(n, dtype=int)      # joints in the subtree: indices i .. i + size - 1
        for i in range(n - 1, -1, -1):       # children come after their parent
            own = float(np.linalg.norm(joints[i].end)) if joints[i].end is not None else 0.0
            kids = self.children[i]
            self.reach[i] = max([own] + [self.bone(k) + self.reach[k] for k in kids])
            self.leaves[i] = (1 if joints[i].end is not None or not kids else 0) + sum(self.leaves[k] for k in kids)
            self.size[i] += sum(self.size[k] for k in kids)

    def forks(self, k: int, min_reach: float) -> bool:
        """Whether a joint in k's subtree has two branches reaching min_reach (the arms off the chest;
        not the fingers off a hand)."""
        return any(sum(self.bone(c) + self.reach[c] >= min_reach for c in self.children[i]) >= 2
                   for i in range(k, k + self.size[k]))

    def bone(self, k: int) -> float:
        """Length of the bone from k's parent to k."""
        return float(np.linalg.norm(self.joints[k].offset))

    def longest_path(self, start: int) -> List[int]:
        path = [start]
        while self.children[path[-1]]:
            path.append(max(self.children[path[-1]], key=lambda k: self.bone(k) + self.reach[k]))
        return path

    def line(self, i: int) -> int:
        return self.joints[i].line


def _has(name: str, words: Sequence[str]) -> bool:
    n = name.lower()
    return any(w in n for w in words)


def side_of_pair(a: str, b: str) -> Optional[int]:
    """0 when name a is the left one of a pair, 1 when b is, None when the names do not say:
    the two names must differ only by one SIDE_WORDS pair in one place (LeftArm / RightArm,
    thigh.L / thigh.R, lfemur / rfemur)."""
    x, y = a.lower(), b.lower()
    for lw, rw in SIDE_WORDS:
        for first, second, who in ((x, y, 0), (y, x, 1)):
            p = first.find(lw)
            while p >= 0:
                if first[:p] + rw + first[p + len(lw):] == second:
                    return who
                p = first.find(lw, p + 1)
    return None


# --- the chains ----------------------------------------------------------------------------

def _long_children(tree: _Tree, j: int) -> List[int]:
    kids = tree.children[j]
    if not kids:
        return []
    r = {k: tree.bone(k) + tree.reach[k] for k in kids}
    top = max(r.values())
    return [k for k in kids if r[k] >= LONG_BRANCH * top and r[k] > 0]


def _missing_limbs(tree: _Tree, fork: int, longs: List[int], path) -> UnmappableSkeleton:
    """The one fork of a body with only one pair of limbs: legs when the limbs hang down in the rest
    pose (the arms are missing), arms otherwise (the legs are)."""
    drop = np.mean([tree.pos[tree.longest_path(k)[-1], 1] - tree.pos[fork, 1] for k in longs])
    if drop < -LONG_BRANCH * float(np.mean([tree.reach[k] for k in longs])):
        return UnmappableSkeleton(path, tree.line(fork), "arm chains",
                                  f"the spine above '{tree.names[fork]}' never forks into two arms")
    return UnmappableSkeleton(path, tree.line(fork), "leg chains",
                              f"'{tree.names[fork]}' is the only joint with three long branches and its "
                              f"limbs do not hang down: no legs below a spine")


def find_pelvis(tree: _Tree, path) -> int:
    j = 0
    while True:
        longs = _long_children(tree, j)
        if len(longs) >= 3:
            return j
        if len(longs) != 1:
            raise UnmappableSkeleton(path, tree.line(j), "pelvis",
                                     f"no joint has two legs and a spine leaving it; '{tree.names[j]}' has "
                                     f"{len(longs)} long branch(es)")
        j = longs[0]


def _pair(tree: _Tree, kids: List[int], min_reach: float):
    """The left/right pair among kids reaching at least min_reach: named pairs first, then the two
    of most similar reach. Returns (a, b, named) or None."""
    cand = [k for k in kids if tree.bone(k) + tree.reach[k] >= min_reach]
    if len(cand) < 2:
        return None
    best = None
    for x in range(len(cand)):
        for y in range(x + 1, len(cand)):
            a, b = cand[x], cand[y]
            named = side_of_pair(tree.names[a], tree.names[b]) is not None
            ra, rb = tree.bone(a) + tree.reach[a], tree.bone(b) + tree.reach[b]
            score = (named, min(ra, rb) / max(ra, rb))
            if best is None or score > best[0]:
                best = (score, a, b, named)
    return best[1], best[2], best[3]


def _groups(tree: _Tree, chain: List[int], scale: float) -> List[List[int]]:
    """Consecutive chain joints at one rest position, twist-named joints dropped (not the first)."""
    out: List[List[int]] = []
    for i in chain:
        if out and _has(tree.names[i], TWIST_WORDS):
            continue
        if out and np.linalg.norm(tree.pos[i] - tree.pos[out[-1][-1]]) < SAME_POINT * scale:
            out[-1].append(i)
        else:
            out.append([i])
    return out


@dataclass
class _Limb:
    entries: Dict[str, Entry]
    invented: List[str]


def map_arm(tree: _Tree, start: int, trunk_joint: int, scale: float, side: str, path) -> _Limb:
    chain = tree.longest_path(start)
    hand = next((k for k, i in enumerate(chain) if k >= 2 and _has(tree.names[i], HAND_WORDS)), None)
    if hand is None:
        hand = next((k for k, i in enumerate(chain) if k >= 2 and len(tree.children[i]) >= 2), None)
    invented = []
    before = _groups(tree, chain if hand is None else chain[:hand], scale)
    wrist: Entry
    if hand is not None:
        wrist = tree.names[chain[hand]]
    elif tree.joints[before[-1][-1]].end is None:   # a leaf joint without end site: the hand itself
        wrist = tree.names[before[-1][0]]
        before = before[:-1]
    else:
        wrist = End(tree.names[before[-1][-1]])
        invented.append(f"{side}_wrist at the end of '{wrist.joint}' (no hand joint)")
    e: Dict[str, Entry] = {f"{side}_wrist": wrist}
    if len(before) < 2:
        raise UnmappableSkeleton(path, tree.line(start), f"{side} arm chain",
                                 f"'{tree.names[start]}' has fewer than two bones before the hand")
    if len(before) == 2:
        e[f"{side}_collar"] = tree.names[trunk_joint]
        invented.append(f"{side}_collar at '{tree.names[trunk_joint]}' (no collar joint)")
        sh, el = before
    else:
        e[f"{side}_collar"] = tree.names[before[0][-1]]
        sh = before[1]
        rest = before[2:]
        el = rest[0] if len(rest) == 1 else _elbow(tree, sh, rest, chain, hand)
    e[f"{side}_shoulder"] = tree.names[sh[-1]]
    e[f"{side}_elbow"] = tree.names[el[-1]]
    return _Limb(e, invented)


def _elbow(tree: _Tree, sh, rest, chain, hand):
    """Of several groups between shoulder and hand, the one nearest 52 % of the way by length
    (an upper arm is about 1.1 forearms)."""
    end = tree.pos[chain[hand]] if hand is not None else tree.end[chain[-1]]
    a = tree.pos[sh[0]]
    total = np.linalg.norm(end - a) or 1.0
    return min(rest, key=lambda g: abs(np.linalg.norm(tree.pos[g[0]] - a) / total - 0.52))


def map_leg(tree: _Tree, start: int, pelvis: int, scale: float, side: str, path) -> _Limb:
    chain = tree.longest_path(start)
    groups = [g for g in _groups(tree, chain, scale)
              if np.linalg.norm(tree.pos[g[0]] - tree.pos[pelvis]) >= SAME_POINT * scale]
    pts = [tree.pos[g[0]] for g in groups]
    tail = tree.end[groups[-1][-1]] if groups else None
    has_tail = tail is not None and np.isfinite(tail).all()
    if has_tail:
        pts.append(tail)
    lengths = [float(np.linalg.norm(pts[k + 1] - pts[k])) for k in range(len(pts) - 1)]
    if len(groups) < 3:
        raise UnmappableSkeleton(path, tree.line(start), f"{side} leg chain",
                                 f"'{tree.names[start]}' has fewer than three joints (hip, knee, ankle)")
    # thigh + shin: consecutive bones from a joint to a joint to a joint (the ankle must be a joint)
    i = max(range(len(groups) - 2), key=lambda k: lengths[k] + lengths[k + 1])
    e: Dict[str, Entry] = {f"{side}_hip": tree.names[groups[i][-1]], f"{side}_knee": tree.names[groups[i + 1][-1]],
                           f"{side}_ankle": tree.names[groups[i + 2][-1]]}
    invented = []
    if i + 3 < len(groups):
        e[f"{side}_toe"] = tree.names[groups[i + 3][0]]
    else:
        ankle = groups[i + 2][-1]
        if tree.joints[ankle].end is None:
            raise UnmappableSkeleton(path, tree.line(ankle), f"{side} foot",
                                     f"the ankle '{tree.names[ankle]}' has no toe joint and no end site")
        e[f"{side}_toe"] = End(tree.names[ankle])
        invented.append(f"{side}_toe at the end of '{tree.names[ankle]}' (no toe joint)")
    return _Limb(e, invented)


def walk_trunk(tree: _Tree, start: int, leg_reach: float, path):
    """(trunk joints from start to the head, arm starts (a, b), the trunk joint they leave, how the
    head was found)."""
    trunk, arms, at = [], None, None
    j = start
    while True:
        trunk.append(j)
        if arms is not None and _has(tree.names[j], HEAD_WORDS) and not _has(tree.names[j], END_WORDS):
            return trunk, arms, at, "name"
        kids = tree.children[j]
        if not kids:
            break
        rest = kids
        if arms is None:
            p = _pair(tree, kids, ARM_REACH * leg_reach)
            if p:
                arms, at = (p[0], p[1]), j
                rest = [k for k in kids if k not in arms]
        else:
            p = _pair(tree, kids, 0.0)
            if p and p[2]:                # a short named pair above the arms: eyes, ears
                return trunk, arms, at, "pair"
        if not rest:
            break
        j = max(rest, key=lambda k: tree.bone(k) + tree.reach[k])
    if arms is None:
        raise UnmappableSkeleton(path, tree.line(start), "arm chains",
                                 f"no joint of the spine from '{tree.names[start]}' up has two branches "
                                 f"reaching {ARM_REACH:.0%} of a leg")
    while len(trunk) > 1 and trunk[-1] != at and (tree.joints[trunk[-1]].end is None and not tree.children[trunk[-1]]
                                                  or _has(tree.names[trunk[-1]], END_WORDS)):
        trunk.pop()                          # a joint that only marks the top of the head
    if trunk[-1] == at:
        raise UnmappableSkeleton(path, tree.line(at), "head chain",
                                 f"nothing continues the spine above the arms at '{tree.names[at]}'")
    return trunk, arms, at, "end of the spine"


def map_spine(tree: _Tree, pelvis: int, trunk: List[int], scale: float):
    """spine1, spine2, spine3, neck, head entries and the invented ones, from the trunk joints."""
    k = 0
    base = pelvis
    while k < len(trunk) - 1 and np.linalg.norm(tree.pos[trunk[k]] - tree.pos[pelvis]) < SAME_POINT * scale:
        base = trunk[k]
        k += 1
    s = trunk[k:]
    head, real = s[-1], s[:-1]
    names = tree.names
    invented = []
    if len(real) > 4:
        neck = real[-1]
        pick = _pick_spine(tree, base, real[:-1], neck)
        out = [names[i] for i in pick] + [names[neck]]
    else:
        pts = [base] + real if real else [base, head]
        need = 4 - len(real)
        lengths = [float(np.linalg.norm(tree.pos[pts[i + 1]] - tree.pos[pts[i]])) for i in range(len(pts) - 1)]
        splits = [0] * len(lengths)
        for _ in range(need):
            i = max(range(len(lengths)), key=lambda i: lengths[i] / (splits[i] + 1))
            splits[i] += 1
        out = []
        for i, n in enumerate(splits):
            a, b = names[pts[i]], names[pts[i + 1]]
            for q in range(1, n + 1):
                out.append(Mid(a, b) if n == 1 else Lerp(a, b, q / (n + 1)))
            if real:
                out.append(b)
    canon = ("spine1", "spine2", "spine3", "neck")
    e: Dict[str, Entry] = dict(zip(canon, out))
    e["head"] = names[head]
    for c in canon:
        v = e[c]
        if isinstance(v, Mid):
            invented.append(f"{c} halfway from '{v.a}' to '{v.b}'")
        elif isinstance(v, Lerp):
            invented.append(f"{c} at {v.t:.2f} of the way from '{v.a}' to '{v.b}'")
    return e, invented


def _pick_spine(tree: _Tree, base: int, cand: List[int], neck: int) -> List[int]:
    """Three of cand, in order, whose shares of the path from base to neck are nearest _REF_SPINE."""
    from itertools import combinations
    d = [0.0]
    pts = [base] + cand + [neck]
    for i in range(len(pts) - 1):
        d.append(d[-1] + float(np.linalg.norm(tree.pos[pts[i + 1]] - tree.pos[pts[i]])))
    share = [x / (d[-1] or 1.0) for x in d[1:-1]]
    best = min(combinations(range(len(cand)), 3),
               key=lambda c: (sum((share[i] - r) ** 2 for i, r in zip(c, _REF_SPINE)), [-i for i in c]))
    return [cand[i] for i in best]


# --- the whole skeleton --------------------------------------------------------------------

def _sides(tree: _Tree, a: int, b: int, left_axis: np.ndarray):
    """(left, right, how) for a pair of limb starts."""
    s = side_of_pair(tree.names[a], tree.names[b])
    if s is not None:
        return (a, b, "names") if s == 0 else (b, a, "names")
    ea = tree.pos[tree.longest_path(a)[-1]]
    eb = tree.pos[tree.longest_path(b)[-1]]
    return (a, b, "rest pose") if float(np.dot(ea - eb, left_axis)) > 0 else (b, a, "rest pose")


def _left_axis(tree: _Tree, legs) -> np.ndarray:
    """left = up x forward in the rest pose; forward from the feet (ankle to the chain's end)."""
    fwd = np.zeros(3)
    for leg in legs:
        path = tree.longest_path(leg)
        tip = tree.end[path[-1]] if np.isfinite(tree.end[path[-1]]).all() else tree.pos[path[-1]]
        fwd += tip - tree.pos[path[max(0, len(path) - 3)]]
    fwd[1] = 0.0
    return np.cross([0.0, 1.0, 0.0], fwd)


def _joint(entry: Entry) -> str:
    """The source joint whose rotation a canonical point takes."""
    return entry.joint if isinstance(entry, End) else entry.a if isinstance(entry, (Mid, Lerp)) else entry


def standing(tree: _Tree, table: Dict[str, Entry]) -> bool:
    """Whether the zero-rotation pose stands: the spine points up and both legs down (within 60 deg)."""
    idx = {n: i for i, n in enumerate(tree.names)}

    def at(c):
        e = table[c]
        if isinstance(e, End):
            return tree.end[idx[e.joint]]
        if isinstance(e, (Mid, Lerp)):
            t = 0.5 if isinstance(e, Mid) else e.t
            return (1 - t) * tree.pos[idx[e.a]] + t * tree.pos[idx[e.b]]
        return tree.pos[idx[e]]

    def points(c0, c1, sign):
        v = at(c1) - at(c0)
        n = np.linalg.norm(v)
        return n > 0 and sign * v[1] > 0.5 * n
    return (points("pelvis", "head", 1) and points("left_hip", "left_ankle", -1)
            and points("right_hip", "right_ankle", -1))


def _bvh_direction(b: np.ndarray) -> np.ndarray:
    """A canonical body-frame direction (+X right, +Y up, +Z forward) in a BVH T-pose that faces +z
    with its left side at +x (the right-handed convention of the shared files)."""
    return np.array([-b[0], b[1], b[2]])


def _bone_targets(tree: _Tree, table: Dict[str, Entry]) -> Dict[int, tuple]:
    """source joint -> (its chain child's offset direction, T-pose direction) for every joint on a
    canonical bone: the joints from each canonical rotation joint to the source of its child point."""
    from .. import skeleton as sk
    idx = {n: i for i, n in enumerate(tree.names)}
    out: Dict[int, tuple] = {}
    bones = dict(sk.REST_BONES)
    for side in ("left", "right"):        # the hand continues the forearm, the toe points forward
        bones[f"{side}_wrist"] = (None, sk.REST_BONES[f"{side}_elbow"][1])
        bones[f"{side}_toe"] = (None, np.array([0.0, 0.0, 1.0]))
    for c, (child, b) in bones.items():
        start = idx[_joint(table[c])]
        target = _bvh_direction(b)
        if child is None:                  # an end point: its own bone, if it has one
            e = table[c]
            if isinstance(e, str) and tree.children[start]:
                k = max(tree.children[start], key=lambda k: tree.bone(k) + tree.reach[k])
                out.setdefault(start, (tree.joints[k].offset, target))
            continue
        ce = table[child]
        if isinstance(ce, End):
            out.setdefault(start, (tree.joints[start].end, target))
            continue
        stop = idx[ce.b if isinstance(ce, (Mid, Lerp)) else ce]
        path = [stop]
        while path[-1] != start and path[-1] >= 0:
            path.append(tree.joints[path[-1]].parent)
        if path[-1] != start:
            continue
        path.reverse()
        for j, k in zip(path[:-1], path[1:]):
            out.setdefault(j, (tree.joints[k].offset, target))
    return out


def _swing(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    from ..features import swing
    na = np.linalg.norm(a)
    return np.eye(3) if na < 1e-12 else swing(a / na, b / np.linalg.norm(b))


def _mean_rotation(r: np.ndarray) -> np.ndarray:
    """The rotation nearest the mean of (T, 3, 3) rotations."""
    u, _, vt = np.linalg.svd(r.mean(axis=0))
    if np.linalg.det(u @ vt) < 0:
        u[:, -1] *= -1
    return u @ vt


MEAN_POSE_FRAMES = 500    # frames (evenly spread) the mean pose is taken over


def build_tpose(tree: _Tree, table: Dict[str, Entry], pelvis: int, pos: np.ndarray, rot: np.ndarray) -> np.ndarray:
    """(J, 3, 3) global rotations that stand the skeleton in a T-pose facing +z; tree.pos / tree.end
    become that pose. pos (T, J, 3) and rot (T, J, 3, 3) are the clip's global positions and rotations.

    The pelvis takes its frame from the clip: the hips' line (left to +x) and the direction to the
    head (up), both in the pelvis' own frame, averaged. Every other joint starts from its parent's
    frame times its mean local rotation over the clip; a joint on a canonical bone then swings its
    bone onto the T-pose direction. Everything here turns with the rig's local frames, so two rigs
    that differ only in their joints' axes get the same T-pose."""
    idx = {n: i for i, n in enumerate(tree.names)}
    targets = _bone_targets(tree, table)
    step = max(1, len(rot) // MEAN_POSE_FRAMES)
    pos, rot = pos[::step], rot[::step]
    n = len(tree.joints)
    g = np.empty((n, 3, 3))
    rp = np.swapaxes(rot[:, pelvis], -1, -2)
    lh, rh, head = (pos[:, idx[_joint(table[c])]] for c in ("left_hip", "right_hip", "head"))
    x = np.einsum("tab,tb->a", rp, lh - rh)
    y = np.einsum("tab,tb->a", rp, head - pos[:, pelvis])
    y = y - x * np.dot(x, y) / np.dot(x, x)
    x, y = x / np.linalg.norm(x), y / np.linalg.norm(y)
    src = np.stack([x, y, np.cross(x, y)])
    for j in range(n):
        p = tree.joints[j].parent
        if j == pelvis:
            g[j] = src                     # takes the rows x, y, z of src onto +x, +y, +z
            continue
        if p < 0:
            g[j] = _mean_rotation(rot[:, j])
            continue
        m = g[p] @ _mean_rotation(np.swapaxes(rot[:, p], -1, -2) @ rot[:, j])
        if j in targets:
            d, b = targets[j]
            m = _swing(m @ d, b) @ m
        g[j] = m
    tpos = np.zeros_like(tree.pos)
    tend = np.full_like(tree.end, np.nan)
    for j, jt in enumerate(tree.joints):
        p = jt.parent
        tpos[j] = jt.offset if p < 0 else tpos[p] + g[p] @ jt.offset
        if jt.end is not None:
            tend[j] = tpos[j] + g[j] @ jt.end
    tree.pos, tree.end = tpos, tend
    return g


def choose_unit(height_units: float, path, line):
    """(metres per unit, its name) giving a standing height in 1.4-2.0 m, nearest 1.7 m."""
    from .motion import HEIGHT_RANGE_M
    lo, hi = HEIGHT_RANGE_M
    fits = [(abs(height_units * u + namings.HEAD_MARGIN_M - 1.7), u, n) for n, u in UNITS.items()
            if lo <= height_units * u + namings.HEAD_MARGIN_M <= hi]
    if not fits:
        raise MocapError(path, line, f"the head stands {height_units:.4g} file units above the lowest point: "
                                     f"no unit of {', '.join(UNITS)} makes that a standing height of "
                                     f"{lo:g}-{hi:g} m")
    _, u, n = min(fits)
    return u, n


def automap(joints, path="<bvh>", motion=None) -> AutoMapping:
    """The canonical mapping of a parsed BVH hierarchy (readers.bvh._parse_hierarchy's joints).
    ``motion``: a callable giving the clip's global (positions, rotations), needed only when the
    zero-rotation pose does not stand (build_tpose). Raises UnmappableSkeleton naming the chain it
    could not find, MocapError for the units."""
    tree = _Tree(joints)
    pelvis = find_pelvis(tree, path)
    longs = _long_children(tree, pelvis)
    def arm_size(k):                      # an arm reaches ARM_REACH of the shorter of the other two
        r = sorted((tree.bone(o) + tree.reach[o] for o in longs if o != k), reverse=True)
        return ARM_REACH * r[1]
    forks = {k: tree.forks(k, arm_size(k)) for k in longs}
    if not any(forks.values()):
        raise _missing_limbs(tree, pelvis, longs, path)
    spine = max(longs, key=lambda k: (forks[k], tree.leaves[k], tree.reach[k]))
    others = [k for k in longs if k != spine]
    p = _pair(tree, others, 0.0)
    if p is None:
        raise UnmappableSkeleton(path, tree.line(pelvis), "leg chains",
                                 f"'{tree.names[pelvis]}' has no pair of leg branches besides the spine")
    leg_reach = min(tree.bone(p[0]) + tree.reach[p[0]], tree.bone(p[1]) + tree.reach[p[1]])
    scale = leg_reach
    left_axis = _left_axis(tree, p[:2])
    ll, rl, leg_how = _sides(tree, p[0], p[1], left_axis)
    trunk, arms, at, head_how = walk_trunk(tree, spine, leg_reach, path)
    la, ra, arm_how = _sides(tree, arms[0], arms[1], left_axis)

    table: Dict[str, Entry] = {"pelvis": tree.names[pelvis]}
    spine_e, invented = map_spine(tree, pelvis, trunk, scale)
    table.update(spine_e)
    for side, start in (("left", la), ("right", ra)):
        limb = map_arm(tree, start, at, scale, side, path)
        table.update(limb.entries)
        invented += limb.invented
    for side, start in (("left", ll), ("right", rl)):
        limb = map_leg(tree, start, pelvis, scale, side, path)
        table.update(limb.entries)
        invented += limb.invented
    table = {c: table[c] for c in namings.CANONICAL}

    head = trunk[-1]
    notes = []
    tpose = None
    if not standing(tree, table):
        if "names" != leg_how or "names" != arm_how:
            raise UnmappableSkeleton(path, tree.line(0), "left/right sides",
                                     "the names do not say which limb is left and the zero-rotation pose "
                                     "is not a standing pose")
        if motion is None:
            raise UnmappableSkeleton(path, tree.line(0), "T-pose", "the zero-rotation pose is not a standing "
                                     "pose and no motion was given to build one from")
        tpose = build_tpose(tree, table, pelvis, *motion())
        notes.append("the zero-rotation pose is not a standing pose (bones along their local axes): a T-pose "
                     "is built from the hierarchy and the clip's mean pose")
    pts = np.concatenate([tree.pos, tree.end[np.isfinite(tree.end[:, 1])]])
    unit, unit_name = choose_unit(float(tree.pos[head, 1] - pts[:, 1].min()), path, tree.line(0))
    height = float((tree.pos[head, 1] - pts[:, 1].min()) * unit + namings.HEAD_MARGIN_M)
    naming = _known_naming(tree.names)
    how = "names" if "names" == leg_how == arm_how else "rest pose"
    notes = [f"head '{tree.names[head]}' found by its {head_how}", f"left and right from the {how}"] + notes
    moved = [j.name for j in joints[1:] if any(c.endswith("position") for c in j.channels)]
    if moved:
        notes.append(f"position channels on {len(moved)} joint(s) besides the root ('{moved[0]}', ...): "
                     f"read as the joint's position in its parent")
    used = {n for e in table.values() for n in namings.source_names(e)}
    unused = [n for n in tree.names if n not in used]
    if unused:
        notes.append(f"{len(unused)} joint(s) not used: " + ", ".join(unused[:8]) + (", ..." if len(unused) > 8 else ""))
    orders = sorted({"".join(c[0].upper() for c in j.channels if c.endswith("rotation")) for j in joints} - {""})
    notes.append(f"rotation order(s): {', '.join(orders) or 'none'}")
    return AutoMapping(table=table, head_top=tree.names[head], naming=naming, unit=unit, unit_name=unit_name,
                       standing_height=height, sides_from=how, invented=invented, notes=notes, tpose=tpose,
                       rest_pos=tree.pos, rest_end=tree.end)


def _known_naming(names) -> str:
    """The hand table's naming when the names fit exactly one (detect_naming), else "auto"."""
    try:
        return namings.detect_naming(names)
    except ValueError:
        return "auto"


# --- loading -------------------------------------------------------------------------------

ROOT_BELOW_FLOOR = 0.2    # share of the standing height the feet may sit below y = 0 when read as usual


def _root_columns(joints):
    """(column, axis) of the root's position channels."""
    return [(k, "xyz".index(c[0])) for k, c in enumerate(joints[0].channels) if c.endswith("position")]


def root_channels_relative(joints, values, mapping: AutoMapping) -> bool:
    """True when the root's position channels are offsets from its OFFSET, not positions (ReActIdle:
    read as positions, its feet stand 0.7 m below the floor all clip long). Decided from the lowest
    rest point: median root height over the clip, read both ways."""
    cols = _root_columns(joints)
    off = joints[0].offset
    if not cols or not any(a == 1 for _, a in cols) or abs(off[1]) == 0:
        return False
    y = values[:, next(k for k, a in cols if a == 1)]
    pos, end = mapping.rest_pos, mapping.rest_end
    pts = np.concatenate([pos, end[np.isfinite(end[:, 1])]])
    foot = float((pts[:, 1] - pos[0, 1]).min())               # lowest rest point below the root
    h = mapping.standing_height / mapping.unit
    as_position = float(np.median(y)) + foot
    as_offset = float(np.median(y)) + off[1] + foot
    return as_position < -ROOT_BELOW_FLOOR * h and abs(as_offset) < ROOT_BELOW_FLOOR * h


def fits_a_table(path) -> bool:
    """Whether the BVH's joint names fit one of the hand-written namings (namings.detect_naming)."""
    from .bvh import _parse_hierarchy
    from .motion import read_text
    joints, _ = _parse_hierarchy(path, read_text(path).splitlines())
    return _known_naming([j.name for j in joints]) != "auto"


def load_auto(path, target_fps: float = 60.0, keep_tpose: bool = False):
    """One BVH through the automatic mapping: (SourceMotion, AutoMapping)."""
    from .bvh import _fk, _parse_hierarchy, _parse_motion
    from .motion import build_motion, read_text
    lines = read_text(path).splitlines()
    joints, motion_line = _parse_hierarchy(path, lines)
    names = [j.name for j in joints]
    if len(set(names)) != len(names):
        dup = next(j for k, j in enumerate(joints) if j.name in names[:k])
        raise MocapError(path, dup.line, f"duplicate joint name {dup.name!r}")
    n_channels = sum(len(j.channels) for j in joints)
    values, fps, frames = _parse_motion(path, lines, motion_line, n_channels, target_fps)
    mapping = automap(joints, path, motion=lambda: _fk(joints, values)[:2])
    if root_channels_relative(joints, values, mapping):
        values = values.copy()
        for k, a in _root_columns(joints):
            values[:, k] += joints[0].offset[a]
        mapping.notes.append("the root's position channels are offsets from its OFFSET (read as positions, "
                             "the feet would stand below the floor): the OFFSET is added")
    pos, rot, end = _fk(joints, values)
    if mapping.tpose is not None:        # identity becomes the built T-pose
        rot = rot @ np.swapaxes(mapping.tpose, -1, -2)
    motion = build_motion(path, mapping.naming, fps, frames, names, pos, rot, end, mapping.rest_pos,
                          mapping.rest_end, mapping.unit, target_fps, keep_tpose, height_line=joints[0].line,
                          table=mapping.table, head_top=mapping.head_top)
    return motion, mapping


def _entry_text(e: Entry) -> str:
    if isinstance(e, End):
        return f"end of '{e.joint}'   (virtual)"
    if isinstance(e, Mid):
        return f"halfway '{e.a}' -> '{e.b}'   (virtual, rotation of '{e.a}')"
    if isinstance(e, Lerp):
        return f"{e.t:.2f} of '{e.a}' -> '{e.b}'   (virtual, rotation of '{e.a}')"
    return f"'{e}'"


def report(motion, mapping: AutoMapping) -> str:
    """What `geopose inspect` prints: the mapping, height, unit, rate and what was invented."""
    seconds = (motion.source_frames - 1) / motion.source_fps if motion.source_frames > 1 else 0.0
    out = [f"file: {motion.path}",
           f"naming: {mapping.naming}" + ("" if mapping.naming == "auto" else " (the names fit this hand table; "
                                                                             "its conventions apply)"),
           f"rate: {motion.source_fps:g} Hz, {motion.source_frames} frames, {seconds:.2f} s "
           f"(read at {motion.fps:g} Hz: {len(motion.positions)} frames)",
           f"unit: {mapping.unit_name} ({mapping.unit:.6g} m per file unit)",
           f"standing height: {mapping.standing_height:.3f} m (head joint '{mapping.head_top}' + "
           f"{namings.HEAD_MARGIN_M:g} m above the lowest rest point)",
           "mapping (canonical point <- source):"]
    out += [f"  {c:15s} <- {_entry_text(mapping.table[c])}" for c in namings.CANONICAL]
    out.append("invented: " + ("nothing" if not mapping.invented else ""))
    out += [f"  {s}" for s in mapping.invented]
    out.append("notes:")
    out += [f"  {s}" for s in mapping.notes]
    return "\n".join(out)
