"""Eqs. 14-15 of the paper, on normalised Y, applied to the final regression and every unit."""
from __future__ import annotations

from dataclasses import dataclass

from . import skeleton as sk


@dataclass
class LossWeights:
    l1: float = 1.0     # pelvis position
    l2: float = 1.0     # pelvis rotation
    l3: float = 0.1     # pelvis term
    l4: float = 0.01    # joint rotations term


def _terms(pred, target, w: LossWeights, has_pelvis: bool):
    d2 = (pred - target) ** 2
    if has_pelvis:
        pel = w.l1 * d2[..., 0:3].sum(-1) + w.l2 * d2[..., 3:9].sum(-1)
        joints = d2[..., 9:].sum(-1)
        return w.l3 * pel.mean() + w.l4 * joints.mean() / (sk.N_ROT - 1)
    return w.l4 * d2.sum(-1).mean() / (sk.N_ROT - 1)


def geopose_loss(model, unit_outs, y_final, yn_target, w: LossWeights = LossWeights()):
    """L = l3 L_pelvis + l4 sum_k 1/(j_n-4) sum_j |th^ - th|^2 over the final Y and each unit."""
    total = _terms(y_final, yn_target, w, True)
    for k, (o, t) in enumerate(zip(unit_outs, model.unit_targets(yn_target))):
        total = total + _terms(o, t, w, k == 0)
    return total
