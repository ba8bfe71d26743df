"""Helpers shared by the benchmark scripts."""

import os

# Small matrices: one BLAS thread avoids stalls on a 2-core machine. Must be
# set before numpy is imported.
for variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(variable, "1")

import time  # noqa: E402


def best_time(function, repeat=5, number=None, budget=0.3):
    """Best wall time per call, s: ``repeat`` rounds of ``number`` calls."""
    if number is None:
        start = time.perf_counter()
        function()
        once = max(time.perf_counter() - start, 1e-7)
        number = max(1, int(budget / once / repeat))
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            function()
        best = min(best, (time.perf_counter() - start) / number)
    return best


def interleaved_best(functions, rounds=7, budget=0.2, numbers=None, clock=time.perf_counter):
    """Best wall time per call of each function, s, timed in alternating rounds.

    On a shared machine a burst of other work then falls on every function
    alike, so their ratios move far less than with one function timed after
    the other.

    Parameters
    ----------
    functions : dict
        Name -> callable without arguments.
    rounds : int
    budget : float
        About this many seconds per function per round, s.
    numbers : dict, optional
        Name -> calls per round, for functions that must not be called more
        often (the others' follow from ``budget``).
    clock : callable
        ``time.perf_counter`` (wall time, the default) or ``time.process_time``
        (this process's CPU time: for work on one thread, what other users
        of a shared machine change least).

    Returns
    -------
    dict
        Name -> best seconds per call.
    """
    numbers = dict(numbers or {})
    for name, function in functions.items():
        if name in numbers:
            continue
        start = time.perf_counter()
        function()
        numbers[name] = max(1, int(budget / max(time.perf_counter() - start, 1e-7)))
    best = dict.fromkeys(functions, float("inf"))
    for _ in range(rounds):
        for name, function in functions.items():
            start = clock()
            for _ in range(numbers[name]):
                function()
            best[name] = min(best[name], (clock() - start) / numbers[name])
    return best
