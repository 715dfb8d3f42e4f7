"""collector=overlap: the background collector's policy lag, its shutdown and its errors."""

import threading
import time

import pytest
import torch
from torch import nn

from maniptrans.rl.overlap import OverlappedCollector


class CountingCollector:
    """Yields, per batch, the behaviour policy's weight at collection time (a stand-in for a TorchRL collector)."""

    def __init__(self, policy: nn.Module, batches: int, fail_at: int | None = None):
        self.policy, self.batches, self.fail_at = policy, batches, fail_at
        self.shut = False

    def __iter__(self):
        for k in range(self.batches):
            if k == self.fail_at:
                raise RuntimeError("physics broke")
            weight = float(self.policy.weight.detach())  # the policy a batch starts with collects all of it
            time.sleep(0.05)  # collecting takes longer than the update
            yield weight

    def shutdown(self):
        self.shut = True


def _actor():
    m = nn.Linear(1, 1, bias=False)
    with torch.no_grad():
        m.weight.fill_(0.0)
    return m


def test_each_batch_is_collected_by_the_policy_of_one_update_before():
    actor = _actor()
    oc = OverlappedCollector(lambda pol: CountingCollector(pol, 6), actor)
    seen = []
    for k, weight_at_collection in enumerate(oc):
        seen.append(weight_at_collection)
        time.sleep(0.02)  # the update takes a while (the collector has long started the next batch)
        with torch.no_grad():
            actor.weight.fill_(k + 1.0)  # "update k" gives weight k + 1
        oc.publish()
    oc.shutdown()
    # batch 0 and 1 by the initial weights (0), then batch k by the weights after update k - 2 (= k - 1)
    assert seen == [0.0, 0.0, 1.0, 2.0, 3.0, 4.0]
    assert oc.collector.shut


def test_shutdown_mid_stream_stops_the_thread_and_the_collector():
    oc = OverlappedCollector(lambda pol: CountingCollector(pol, 1000), _actor())
    for k, _ in enumerate(oc):
        if k == 2:
            break
    oc.shutdown()
    assert not oc._thread.is_alive() and oc.collector.shut
    assert not any(t.name == "collector" and t.is_alive() for t in threading.enumerate())


def test_an_error_in_the_collector_reaches_the_training_loop():
    oc = OverlappedCollector(lambda pol: CountingCollector(pol, 5, fail_at=2), _actor())
    with pytest.raises(RuntimeError, match="physics broke"):
        for _ in oc:
            pass
    oc.shutdown()
