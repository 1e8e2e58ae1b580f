"""The teachers of metaacl. Each is built from the task space bounds (`low`, `high`, optional
dimension `names`, each its own), keyword options with the names and defaults of the
experiment files (`configs/*.yaml`) and of `metaacl train`, and a `seed` (an integer in
[0, 2**64)); the same seed gives the same tasks. A wrong type is a TypeError and a value out of
range a ValueError, each naming the keyword argument.

Rewards given to `update` are in [0, 1], or in `reward_range=(low, high)` when you give one
(the paper's Box2D returns: (-150, 350)), mapped linearly and clipped.

Every teacher has `sample()`, `update(task, reward)`, `observe_kc(kc)`, and the records
`origins` (per task: 0 uniform, 1 an ALP-GMM Gaussian, 2 an IN niche; a read-only int8 view,
cheap to read every episode), `fits` (of the ALP-GMM it runs: ALP-GMM itself, AGAIN's own, IN's
while it pre-trains; dicts converted once, the same objects at every access: copy one before
changing it) and `choice` (AGAIN, IN: the earlier student followed).
"""
import json as _json
import numbers as _numbers
from collections.abc import Mapping as _Mapping

from . import _metaacl

ORIGIN_UNIFORM, ORIGIN_ALP_GMM, ORIGIN_NICHE = 0, 1, 2

# The type of each keyword option (the C++ side checks the ranges, naming the same keywords).
_INTEGER_OPTIONS = {"fit_rate", "bootstrap", "k_max", "threads", "adr_queue", "reward_window",
                    "time_period", "relay_after", "end_pool"}
_REAL_OPTIONS = {"random_ratio", "random_ratio_low", "adr_threshold", "adr_boundary_probability",
                 "oracle_threshold"}
_STRING_OPTIONS = {"criterion", "curriculum"}
_SEQUENCE_OPTIONS = {"adr_steps"}


def _describe(value):
    text = repr(value)
    return "%s %s" % (type(value).__name__, text if len(text) <= 60 else text[:57] + "...")


def _integer(where, name, value):
    if isinstance(value, bool) or not isinstance(value, _numbers.Integral):
        raise TypeError("%s: %s= must be an integer, not %s" % (where, name, _describe(value)))
    return int(value)


def _optional_integer(where, name, value):
    return None if value is None else _integer(where, name, value)


def _real(where, name, value):
    if isinstance(value, bool) or not isinstance(value, _numbers.Real):
        raise TypeError("%s: %s= must be a number, not %s" % (where, name, _describe(value)))
    return float(value)


def _string(where, name, value):
    if not isinstance(value, str):
        raise TypeError("%s: %s= must be a str, not %s" % (where, name, _describe(value)))
    return value


def _sequence(where, name, value):
    """The items of a list, tuple, 1-D array or other iterable that is not a str or mapping."""
    if isinstance(value, (str, bytes, _Mapping)) or getattr(value, "ndim", 1) != 1:
        raise TypeError("%s: %s= must be a sequence, not %s" % (where, name, _describe(value)))
    try:
        return list(value)
    except TypeError:
        raise TypeError("%s: %s= must be a sequence, not %s"
                        % (where, name, _describe(value))) from None


def _reals(where, name, value):
    items = _sequence(where, name, value)
    for i, item in enumerate(items):
        if isinstance(item, bool) or not isinstance(item, _numbers.Real):
            raise TypeError("%s: %s[%d] must be a number, not %s" % (where, name, i,
                                                                    _describe(item)))
    return [float(item) for item in items]


def _names(where, value):
    if value is None:
        return None
    items = _sequence(where, "names", value)
    for i, item in enumerate(items):
        if not isinstance(item, str):
            raise TypeError("%s: names[%d] must be a str, not %s" % (where, i, _describe(item)))
    return items


def _reward_range(where, value):
    if value is None:
        return None
    bounds = _reals(where, "reward_range", value)
    if len(bounds) != 2:
        raise TypeError("%s: reward_range= must be a pair (low, high), not %s"
                        % (where, _describe(value)))
    return tuple(bounds)


def _seed(where, value):
    seed = _integer(where, "seed", value)
    if not 0 <= seed < 2 ** 64:
        raise ValueError("%s: seed = %d must be an integer in [0, 2**64)" % (where, seed))
    return seed


def _option(where, name, value):
    if name in _INTEGER_OPTIONS:
        return _integer(where, name, value)
    if name in _REAL_OPTIONS:
        return _real(where, name, value)
    if name in _STRING_OPTIONS:
        return _string(where, name, value)
    if name in _SEQUENCE_OPTIONS:
        return _reals(where, name, value)
    return value  # not an option: refused by the C++ side, which lists the teacher's options


class Teacher(_metaacl.Teacher):
    """Base of the teachers below; build one of those."""

    _kind = None

    def __init__(self, low, high, names=None, *, seed=0, reward_range=None, options=None,
                 initial_task=None, history=None, selection="kc", knn=5, pretest_at=None,
                 trajectory=None, student_type=None):
        where = "metaacl.teachers.%s" % type(self).__name__
        if self._kind is None:
            raise TypeError("metaacl.teachers.Teacher is the base class: build Random, AlpGmm, "
                            "Adr, GaussianOracle, Again or In")
        # Every argument checked here, so that a wrong type is a TypeError naming it.
        if options is not None and not isinstance(options, _Mapping):
            raise TypeError("%s: options= must be a dict, not %s" % (where, _describe(options)))
        options = {key: _option(where, key, value) for key, value in (options or {}).items()
                   if value is not None}
        if history is not None and not isinstance(history, _metaacl.History):
            raise TypeError("%s: history= must be a metaacl.History (History.load(path) or "
                            "HistoryBuilder.build()), not %s" % (where, _describe(history)))
        low, high = _reals(where, "low", low), _reals(where, "high", high)
        names = _names(where, names)
        seed = _seed(where, seed)
        reward_range = _reward_range(where, reward_range)
        initial_task = None if initial_task is None else _reals(where, "initial_task",
                                                                initial_task)
        selection = _string(where, "selection", selection)
        knn = _integer(where, "knn", knn)
        pretest_at = _optional_integer(where, "pretest_at", pretest_at)
        trajectory = _optional_integer(where, "trajectory", trajectory)
        student_type = _optional_integer(where, "student_type", student_type)
        # What pickling needs to build the same teacher again.
        self._arguments = dict(low=low, high=high, names=names, seed=seed,
                               reward_range=reward_range, options=options,
                               initial_task=initial_task, history=history, selection=selection,
                               knn=knn, pretest_at=pretest_at, trajectory=trajectory,
                               student_type=student_type)
        super().__init__(self._kind, low, high, names, seed, _json.dumps(options), reward_range,
                         initial_task, history, selection, knn, pretest_at, trajectory,
                         student_type)

    def __repr__(self):
        # Python-side fields only: repr must work even when __init__ raised.
        arguments = getattr(self, "_arguments", {})
        return "metaacl.teachers.%s(low=%r, high=%r, seed=%r)" % (
            type(self).__name__, arguments.get("low"), arguments.get("high"), arguments.get("seed"))

    def __reduce__(self):
        # A teacher is rebuilt from its arguments and replays its calls: the same state, bit for
        # bit (the teachers' own state is not serialised; see docs/decisions.md).
        history = self._arguments["history"]
        if history is not None and not history.path:
            raise TypeError("a teacher over a History built in Python cannot be pickled: "
                            "save the HistoryBuilder to a file and History.load it")
        # History.path is absolute: the pickle loads from any working directory.
        arguments = dict(self._arguments,
                         history=None if history is None else history.path)
        return (_rebuild, (type(self), arguments, self._log()))


def _rebuild(cls, arguments, log):
    from ._metaacl import History
    teacher = cls.__new__(cls)
    if arguments["history"] is not None:
        arguments = dict(arguments, history=History.load(arguments["history"]))
    Teacher.__init__(teacher, arguments.pop("low"), arguments.pop("high"), **arguments)
    calls, tasks, rewards, kcs = log
    teacher._replay(calls, tasks, rewards, kcs)
    return teacher


class Random(Teacher):
    """Tasks uniform over the task space (the lower baseline)."""

    _kind = "random"

    def __init__(self, low, high, names=None, *, seed=0, reward_range=None):
        super().__init__(low, high, names, seed=seed, reward_range=reward_range)


class AlpGmm(Teacher):
    """ALP-GMM (Portelas et al. 2019): every `fit_rate` episodes, GMMs with 2..`k_max` Gaussians
    over [task, ALP] of the last `fit_rate` episodes, the lowest `criterion` ("aic" or "bic")
    kept; tasks from a Gaussian chosen in proportion to its mean ALP, or uniform with
    probability `random_ratio` and during the first `bootstrap` episodes. `threads` fit the
    candidate GMMs in parallel (0: all cores; the results do not depend on it). The defaults are
    those of `metaacl train`."""

    _kind = "alp-gmm"

    def __init__(self, low, high, names=None, *, seed=0, reward_range=None, random_ratio=0.1,
                 fit_rate=250, bootstrap=250, k_max=10, criterion="aic", threads=0):
        super().__init__(low, high, names, seed=seed, reward_range=reward_range,
                         options=dict(random_ratio=random_ratio, fit_rate=fit_rate,
                                      bootstrap=bootstrap, k_max=k_max, criterion=criterion,
                                      threads=threads))


class Adr(Teacher):
    """ADR as the paper's baseline: a box grown from `initial_task` (default: a corner drawn
    from the seed) by `adr_steps` (one per dimension, each in (0, the dimension's width)) when
    the last `adr_queue` rewards on a bound average at least `adr_threshold`; a bound is sampled
    with probability `adr_boundary_probability`."""

    _kind = "adr"

    def __init__(self, low, high, names=None, *, seed=0, reward_range=None, initial_task=None,
                 adr_steps=(0.05, 0.1), adr_threshold=1.0, adr_queue=10,
                 adr_boundary_probability=0.5):
        super().__init__(low, high, names, seed=seed, reward_range=reward_range,
                         initial_task=initial_task,
                         options=dict(adr_steps=adr_steps, adr_threshold=adr_threshold,
                                      adr_queue=adr_queue,
                                      adr_boundary_probability=adr_boundary_probability))


class GaussianOracle(Teacher):
    """The BipedalWalker oracle: 50 Gaussians (variance 0.05) on a line from (low0, high1) to
    (high0, low1), the next one once the last 50 rewards average `oracle_threshold`."""

    _kind = "oracle"

    def __init__(self, low, high, names=None, *, seed=0, reward_range=None,
                 oracle_threshold=0.76):
        super().__init__(low, high, names, seed=seed, reward_range=reward_range,
                         options=dict(oracle_threshold=oracle_threshold))


class _FromHistory(Teacher):
    def __init__(self, low, high, names=None, *, history, seed=0, reward_range=None,
                 selection="kc", knn=5, pretest_at=None, trajectory=None, student_type=None,
                 curriculum="reward", random_ratio=0.1, random_ratio_low=0.02, fit_rate=250,
                 bootstrap=250, reward_window=10, time_period=250, relay_after=0, end_pool=0,
                 k_max=10, criterion="aic", threads=0):
        super().__init__(low, high, names, seed=seed, reward_range=reward_range,
                         history=history, selection=selection, knn=knn, pretest_at=pretest_at,
                         trajectory=trajectory, student_type=student_type,
                         options=dict(curriculum=curriculum, random_ratio=random_ratio,
                                      # IN never samples uniformly after the selection
                                      random_ratio_low=None if self._kind == "in" else random_ratio_low,
                                      fit_rate=fit_rate, bootstrap=bootstrap,
                                      reward_window=reward_window, time_period=time_period,
                                      relay_after=relay_after, end_pool=end_pool, k_max=k_max,
                                      criterion=criterion, threads=threads))


class Again(_FromHistory):
    """AGAIN (paper section 3): ALP-GMM with random_ratio until the pre-test, where
    `observe_kc(kc)` chooses an earlier student of `history` (selection "kc": the best j_s among
    the `knn` nearest KC vectors at the history's pretest_at; "random"; "ground-truth" with
    `student_type`; or `trajectory=id`), then IN's niches of its curriculum (curriculum
    "reward", "time" or "pool") beside ALP-GMM's Gaussians, uniform with random_ratio_low.
    Beyond the paper (docs/beyond.md): `relay_after=N` continues on the next candidate's
    curriculum after N niche tasks below the reward threshold (curriculum "reward"), and
    `end_pool=M` adds M further candidates' last niches at the last GMM; `choice["relayed"]`
    lists the students a relay went on to. `history` must have been recorded on this task space
    (`History.task_space`); `trajectory` must be one of its ids. `k_max`, `criterion` and
    `threads` are AlpGmm's, for its ALP-GMM."""

    _kind = "again"


class In(_FromHistory):
    """IN: the same pre-training and selection as Again, then only the chosen student's niches.
    Its ALP-GMM keeps hearing every episode after the pre-training (it draws no task), so that
    its student can join a history (`HistoryBuilder.add`), as Again's and AlpGmm's can."""

    _kind = "in"


__all__ = ["Teacher", "Random", "AlpGmm", "Adr", "GaussianOracle", "Again", "In",
           "ORIGIN_UNIFORM", "ORIGIN_ALP_GMM", "ORIGIN_NICHE"]
