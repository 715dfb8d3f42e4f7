"""Collection overlapped with the PPO update: the collector runs one batch ahead in a background thread.

While PPO updates on batch ``k``, a copy of the actor (the behaviour policy) collects batch ``k + 1`` with the
weights published after update ``k - 1``: a policy lag of one update (none when an update ends before the
collecting thread has woken), which :meth:`maniptrans.rl.ppo.PPO.update` corrects with ``lagged=True``
(decoupled PPO; each batch stores the log-probabilities of the policy that collected it). The physics
(``mujoco.batch``) and the update's tensor kernels release the GIL, so on two cores the two run side by side.

Runs with overlap are not bit-reproducible: the collector's action sampling and the update's minibatch shuffles
draw from torch's global generator in whichever order the threads reach it.
"""

from __future__ import annotations

import copy
import queue
import threading
from collections.abc import Callable, Iterable, Iterator

from torch import nn

_END = object()


class OverlappedCollector:
    """Iterate ``make_collector(behaviour)`` one batch ahead of the consumer (see the module docstring).

    Args:
        make_collector: builds the collector around the policy it is given.
        actor: the actor PPO updates; its copy collects, refreshed by :meth:`publish`.
    """

    def __init__(self, make_collector: Callable[[nn.Module], Iterable], actor: nn.Module):
        self.actor = actor
        self.behaviour = copy.deepcopy(actor)
        self.collector = make_collector(self.behaviour)
        self._batches: queue.Queue = queue.Queue(maxsize=1)
        self._go = threading.Event()
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._weights: dict | None = None
        self._thread = threading.Thread(target=self._produce, name="collector", daemon=True)

    def publish(self) -> None:
        """Hand the actor's current weights to the collector (used from its next batch on)."""
        with self._lock:
            self._weights = {k: v.detach().clone() for k, v in self.actor.state_dict().items()}

    def _produce(self) -> None:
        try:
            it = iter(self.collector)
            while True:
                self._go.wait()
                self._go.clear()
                if self._stop.is_set():
                    break
                with self._lock:
                    weights, self._weights = self._weights, None
                if weights is not None:
                    self.behaviour.load_state_dict(weights)
                try:
                    batch = next(it)
                except StopIteration:
                    break
                self._batches.put(batch)
        except BaseException as e:  # re-raised in the consumer's thread
            self._batches.put(e)
        finally:
            self._batches.put(_END)

    def __iter__(self) -> Iterator:
        self._thread.start()
        self._go.set()
        while True:
            item = self._batches.get()
            if item is _END:
                return
            if isinstance(item, BaseException):
                raise item
            self._go.set()  # collect the next batch while the caller updates on this one
            yield item

    def shutdown(self) -> None:
        """Stop the collecting thread (after the batch it is on) and shut the collector down."""
        self._stop.set()
        self._go.set()
        while self._thread.is_alive():
            try:
                self._batches.get(timeout=0.1)
            except queue.Empty:
                pass
        if self._thread.ident is not None:
            self._thread.join()
        self.collector.shutdown()
