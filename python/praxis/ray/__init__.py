"""praxis on Ray: Ray Tune sweeps over any praxis learner, the black-box evolution strategy
across Ray actors, and the cluster-side pieces the RLlib script uses.

Needs ``ray[tune]`` (``pip install "ray[tune]"``); praxis itself does not depend on Ray.

* :func:`trainable` — a Tune function trainable running praxis's Rust training loop
  (``learner``: ``ppo``, ``sac``, ``td3``, ``tqc``, ``ik``, ``blackbox``, ``pitch`` or ``benchmark``), reporting every
  update with ``tune.report`` and each praxis checkpoint as a Tune checkpoint, resuming from
  it when Tune restarts the trial.
* :func:`sweep` — a grid over a learner's config with ASHA early stopping, ending in
  ``results.csv``, ``summary.md`` and ``success_vs_config.svg`` in a run folder; restarted
  on the same folder it skips finished trials. ``python -m praxis.ray sweep`` runs the
  example (PPO trial 75 over learning rates × schedules × seeds).
* :func:`train_es` / :class:`RayEsWorkers` — Algorithm 3.2's evolution strategy with each
  generation split across Ray actors (only seeds, step sizes and costs travel); the result
  equals the single-process run for the same seed.
"""

from .es import RayEsWorkers, train_es
from .sweep import sweep
from .trainable import trainable

__all__ = ["RayEsWorkers", "sweep", "train_es", "trainable"]
