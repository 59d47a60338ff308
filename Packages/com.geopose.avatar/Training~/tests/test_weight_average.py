"""Weight averaging (TrainConfig.average_from): the running mean of the weights, and a run that
chooses between the raw and the averaged network on validation."""
import shutil

import pytest
import torch

from geopose.model import GeoPoseNet, ModelConfig
from geopose.train import TrainConfig, WeightAverage, load_checkpoint, strip_checkpoint, train


def _net(value: float) -> GeoPoseNet:
    net = GeoPoseNet(ModelConfig.for_history([]))
    with torch.no_grad():
        for p in net.parameters():
            p.fill_(value)
        net.x_mean.fill_(0.25)
    return net


def test_the_average_is_the_mean_of_the_steps_given_and_leaves_the_normalisation():
    avg = WeightAverage(_net(0.0))
    for step, v in ((100, 1.0), (200, 2.0), (300, 6.0)):
        avg.add(_net(v), step)
    assert (avg.first, avg.count) == (100, 3)
    for p in avg.net.parameters():                       # (1 + 2 + 6) / 3, by hand
        assert torch.allclose(p, torch.full_like(p, 3.0))
    assert torch.equal(avg.net.x_mean, torch.full_like(avg.net.x_mean, 0.25))
    again = WeightAverage(_net(0.0))
    again.load(avg.state())
    again.add(_net(7.0), 400)                            # (1 + 2 + 6 + 7) / 4
    assert (again.first, again.count) == (100, 4)
    assert all(torch.allclose(p, torch.full_like(p, 4.0)) for p in again.net.parameters())


def test_average_from_is_checked():
    with pytest.raises(ValueError, match="average_from"):
        TrainConfig(average_from=-1)


def _cfg(**kw):
    base = dict(mode="streaming", chunks=2, iterations=40, batch=32, val_every=10, ckpt_every=10, threads=1,
                val_fraction=0.3, lr=3e-3, average_from=20)
    base.update(kw)
    return TrainConfig(**base)


def test_a_run_scores_the_average_and_keeps_whichever_validates_best(small_dataset, tmp_path):
    out = tmp_path / "run"
    r = train(small_dataset[0], out, _cfg(), progress=False, log=lambda *_: None)
    hist = r["history"]
    averaged = [h for h in hist if "average" in h]
    assert [(h["step"], h["average"]["from"], h["average"]["count"]) for h in averaged] == [(20, 20, 1), (30, 20, 2), (40, 20, 3)]
    # the mean of one step's weights is that step's network: the same validation
    assert averaged[0]["average"]["val_score"] == pytest.approx(averaged[0]["val_score"], rel=1e-6)
    scores = [h["val_score"] for h in hist] + [h["average"]["val_score"] for h in averaged]
    assert r["best"]["val_score"] == min(scores)
    best = load_checkpoint(out / "best.pt")
    if "average_from" in r["best"]:
        assert best["averaged"] == {"from": 20, "count": r["best"]["average_count"]}
    else:
        assert best["averaged"] is None
    # the best single step is kept beside it, to compare
    raw = [h["val_score"] for h in hist]
    step = load_checkpoint(out / "best-step.pt")
    assert r["history"][[h["step"] for h in hist].index(step["step"])]["val_score"] == min(raw)
    assert step["averaged"] is None and step["best_step"] == {"step": step["step"], "val_score": min(raw)}
    last = load_checkpoint(out / "checkpoint.pt")
    assert last["average"]["count"] == 3 and last["averaged"] is None
    shipped = strip_checkpoint(out / "best.pt", tmp_path / "shipped.pt")
    assert "average" not in load_checkpoint(shipped) and "optimizer" not in load_checkpoint(shipped)
    # a resumed run goes on with the same average
    shutil.copytree(out, tmp_path / "resumed")
    r2 = train(small_dataset[0], tmp_path / "resumed", _cfg(iterations=50), progress=False, log=lambda *_: None)
    assert (r2["history"][-1]["average"]["from"], r2["history"][-1]["average"]["count"]) == (20, 4)


def test_the_ablation_table_shows_an_averaged_checkpoint_with_the_average_s_validation(small_dataset, tmp_path):
    from geopose.dataset import Dataset
    from geopose.evaluate import ablation_report
    out = tmp_path / "run"
    train(small_dataset[0], out, _cfg(iterations=20), progress=False, log=lambda *_: None)
    state = load_checkpoint(out / "checkpoint.pt")
    # stand-in for an averaged best.pt: the validation recorded for the average differs from the raw step's
    state["averaged"] = {"from": 10, "count": 2}
    state["history"][-1]["average"] = {**{k: v for k, v in state["history"][-1].items() if k.startswith("val")},
                                       "val_score": 1.234}
    torch.save(state, tmp_path / "averaged.pt")
    md = ablation_report(Dataset.load(small_dataset[0]), [tmp_path / "averaged.pt", out / "checkpoint.pt"], "all",
                         tmp_path / "report", "test").read_text()
    rows = [line for line in md.splitlines() if line.startswith("| averaged |") or line.startswith("| checkpoint |")]
    assert rows[0].startswith("| averaged | mean 10-20 | 1.234 |")
    assert rows[1].startswith("| checkpoint | 20 | ") and "| 1.234 |" not in rows[1]
