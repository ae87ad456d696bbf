"""Algorithm 3.2's evolution strategy across Ray actors (Salimans et al. 2017).

Each actor holds a copy of the search — the objective (robot, network shape, crash
penalty), the training-target stream and the strategy's centre and Adam moments — made
once from the run's config and state. Per generation the driver sends every actor the
generation's noise seeds, the learning rate and the target stream's position; each actor
rebuilds and scores its slice of the population and returns the costs; the driver sends
all costs back and every copy takes the same step. Only seeds, step sizes and costs
travel, so the traffic per generation is O(population), not O(population × parameters),
and the result equals the single-process ``praxis blackbox train`` bit for bit.
"""

from __future__ import annotations

import os
from typing import Callable, Optional, Union

import ray

from .. import _praxis
from ..training import train


@ray.remote
class EsActor:
    """One worker: a :class:`praxis._praxis.EsReplica`."""

    def __init__(self) -> None:
        self._replica = None

    def start(self, config_json: str, state: bytes) -> int:
        self._replica = _praxis.EsReplica(config_json, state)
        return os.getpid()

    def evaluate(self, generation: dict, start: int, end: int) -> list:
        return self._replica.evaluate(generation, start, end)

    def tell(self, generation: dict, costs: list) -> None:
        self._replica.tell(generation, costs)


class RayEsWorkers:
    """The transport of a distributed ES run on ``num_workers`` Ray actors of
    ``cpus_per_worker`` CPUs each (each actor's rayon pool gets as many threads). Pass it as
    ``workers=`` to :func:`praxis.train` (``blackbox``) or use :func:`train_es`."""

    def __init__(self, num_workers: int = 2, cpus_per_worker: int = 1) -> None:
        if num_workers < 1:
            raise ValueError(f"num_workers: need at least 1, got {num_workers}")
        if cpus_per_worker < 1:
            raise ValueError(f"cpus_per_worker: need at least 1, got {cpus_per_worker}")
        self.num_workers = int(num_workers)
        self.cpus_per_worker = int(cpus_per_worker)
        self._actors: list = []
        self._pending: list = []
        self.pids: list = []

    def start(self, config_json: str, state: bytes) -> None:
        if not self._actors:
            options = {
                "num_cpus": self.cpus_per_worker,
                "runtime_env": {"env_vars": {"RAYON_NUM_THREADS": str(self.cpus_per_worker)}},
            }
            self._actors = [EsActor.options(**options).remote() for _ in range(self.num_workers)]
        state_ref = ray.put(state)
        self.pids = ray.get([a.start.remote(config_json, state_ref) for a in self._actors])

    def evaluate(self, generation: dict) -> list:
        pairs = len(generation["seeds"])
        n = len(self._actors)
        refs = [a.evaluate.remote(generation, *_praxis.worker_pairs(pairs, n, k)) for k, a in enumerate(self._actors)]
        # The previous generation's `tell`s ran before these (an actor runs one caller's
        # calls in order); collecting them here surfaces any failure.
        ray.get(self._pending)
        self._pending = []
        costs: list = []
        for part in ray.get(refs):
            costs.extend(part)
        return costs

    def tell(self, generation: dict, costs: list) -> None:
        costs_ref = ray.put(list(costs))
        self._pending = [a.tell.remote(generation, costs_ref) for a in self._actors]

    def shutdown(self) -> None:
        """End the actors."""
        for a in self._actors:
            ray.kill(a)
        self._actors = []
        self._pending = []


def train_es(
    config: Optional[dict] = None,
    out: Union[str, os.PathLike, None] = None,
    *,
    num_workers: int = 2,
    cpus_per_worker: int = 1,
    resume: bool = False,
    on_progress: Optional[Callable[[dict], None]] = None,
) -> dict:
    """``praxis blackbox train`` (the evolution strategy) with each generation evaluated by
    ``num_workers`` Ray actors; connects to the running Ray (``ray.init()`` first for a
    cluster: ``ray.init(address=...)``). The run folder, checkpoints and results equal the
    single-process run of the same config."""
    config = dict(config or {})
    if config.setdefault("optimizer", "es") != "es":
        raise ValueError(f"optimizer: distributed runs use es, not {config['optimizer']!r}")
    if not ray.is_initialized():
        ray.init()
    workers = RayEsWorkers(num_workers, cpus_per_worker)
    try:
        return train("blackbox", config, out, resume=resume, on_progress=on_progress, workers=workers)
    finally:
        workers.shutdown()
