"""The loop every rung's sweep runs: one job after another, with a progress bar.

Each job's ``run`` returns ``(path, ran)``: the run's result file, and False
when it existed already and was skipped.  The bar is python3-tqdm's; without
tqdm a line per run is printed.
"""


def run_all(jobs, run, label, desc, progress=True):
    """Call ``run(*job)`` for every job; ``label(*job)`` names a job on the bar.

    Example:
        >>> done = []
        >>> run_all([(1,), (2,)], lambda k: (done.append(k) or f"run{k}", k == 1),
        ...         lambda k: f"job {k}", "demo", progress=False)
        >>> done
        [1, 2]
    """
    bar = None
    if progress:
        try:
            from tqdm import tqdm
            bar = tqdm(total=len(jobs), desc=desc, unit="run")
        except ImportError:
            bar = None
    for job in jobs:
        path, ran = run(*job)
        if bar is not None:
            bar.set_postfix_str(label(*job) + ("" if ran else " (done)"))
            bar.update(1)
        elif progress:
            print(f"{path}: {'written' if ran else 'exists, skipped'}", flush=True)
    if bar is not None:
        bar.close()
