"""The package's statistics of repeated measurements: the one home of mean +- SEM.

* :func:`mean_sem`: the mean and the standard error of the mean of values
  taken as independent (NaN SEM for fewer than two, NaN mean for none);
* :func:`seed_mean_sem`: a quantity measured per stroke in several runs
  (seeds): strokes of one run are correlated (the bed carries over), so with
  two or more seeds the SEM is that of the seeds' means, with one seed the
  strokes' (which of the two is returned, for the tables' ``sem_over``).

Example:
    >>> from sandswim.stats import mean_sem, seed_mean_sem
    >>> mean_sem([1.0, 2.0, 3.0])[0], round(mean_sem([1.0, 2.0, 3.0])[1], 6)
    (2.0, 0.57735)
    >>> seed_mean_sem([[1.0, 3.0], [3.0, 5.0]])
    (3.0, 1.0, 'seeds')
"""

import math

import numpy as np

__all__ = ["mean_sem", "seed_mean_sem"]


def mean_sem(x):
    """(mean, SEM) of independent values; NaN SEM for fewer than two values."""
    x = np.asarray(x, float)
    if len(x) == 0:
        return math.nan, math.nan
    sem = float(x.std(ddof=1) / math.sqrt(len(x))) if len(x) > 1 else math.nan
    return float(x.mean()), sem


def seed_mean_sem(per_seed):
    """(mean, SEM, over) of a quantity from its per-seed stroke lists.

    Example:
        >>> m, e, over = seed_mean_sem([[1.0, 2.0, 3.0]]); (m, round(e, 6), over)
        (2.0, 0.57735, 'strokes')
    """
    seeds = [np.asarray(v, float) for v in per_seed if len(v)]
    allv = np.concatenate(seeds)
    if len(seeds) >= 2:
        return float(allv.mean()), mean_sem([v.mean() for v in seeds])[1], "seeds"
    return (*mean_sem(allv), "strokes")
