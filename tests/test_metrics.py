import numpy as np
import pytest
from sklearn.metrics import fbeta_score, jaccard_score, precision_score, recall_score

from floortopo.errors import ConfigError
from floortopo.metrics import BETA2, confusion, scores


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_table1_metrics_match_scikit_learn(seed):
    rng = np.random.default_rng(seed)
    truth = rng.choice(3, size=(64, 80), p=[0.8, 0.15, 0.05])
    pred = np.where(rng.random(truth.shape) < 0.7, truth, rng.integers(0, 3, truth.shape))
    s = scores(confusion(pred, truth))
    t, p = truth.ravel(), pred.ravel()
    kw = dict(labels=[0, 1, 2], average=None, zero_division=0)
    np.testing.assert_allclose(s["iou"], jaccard_score(t, p, **kw))
    np.testing.assert_allclose(s["precision"], precision_score(t, p, **kw))
    np.testing.assert_allclose(s["recall"], recall_score(t, p, **kw))
    np.testing.assert_allclose(s["fbeta"], fbeta_score(t, p, beta=np.sqrt(BETA2), **kw))
    assert s["miou"] == pytest.approx(np.mean(s["iou"]))


def test_absent_class_is_nan_and_left_out_of_means():
    truth = np.zeros((4, 4), int)
    truth[0, 0] = 1
    s = scores(confusion(truth, truth))
    assert np.isnan(s["iou"][2]) and s["miou"] == 1.0


def test_shape_and_range_errors():
    with pytest.raises(ConfigError, match="shape"):
        confusion(np.zeros((2, 2), int), np.zeros((2, 3), int))
    with pytest.raises(ConfigError, match="to_paper_classes"):
        confusion(np.full((2, 2), 3), np.zeros((2, 2), int))
