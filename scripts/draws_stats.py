"""What scripts/carracing-draws.sh and the analyses of its draws share: the bar an ensemble must pass,
and the jackknife over runs that the draws' statistics are reported with."""


def passes(mean, std):
    """CarRacing's bar: a mean of at least 880 over the tracks with a std of at most 60."""
    return mean >= 880 and std <= 60


def jackknife(items, runs_of, stat):
    """stat over the items (draws: each made of runs) and its jackknife standard error over the
    runs: each run left out in turn with every item it is in (the draws share runs, so their own
    count overstates the evidence). The error is None when some run is in every item."""
    runs = sorted({run for item in items for run in runs_of(item)})
    value = stat(items)
    left = [[item for item in items if run not in runs_of(item)] for run in runs]
    if any(not l for l in left):
        return value, None
    loo = [stat(l) for l in left]
    mean = sum(loo) / len(loo)
    return value, ((len(runs) - 1) / len(runs) * sum((x - mean) ** 2 for x in loo)) ** 0.5
