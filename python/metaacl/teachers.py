"""The teachers of metaacl. Each is built from the task space bounds (`low`, `high`, optional
dimension `names`), keyword options with the names and defaults of the experiment files
(`configs/*.yaml`), and a `seed`; the same seed gives the same tasks.

Rewards given to `update` are in [0, 1], or in `reward_range=(low, high)` when you give one
(the paper's Box2D returns: (-150, 350)), mapped linearly and clipped.

Every teacher has `sample()`, `update(task, reward)`, `observe_kc(kc)`, and the records
`origins` (per task: 0 uniform, 1 an ALP-GMM Gaussian, 2 an IN niche), `fits` (of the ALP-GMM it
runs: ALP-GMM itself, AGAIN's own, IN's while it pre-trains) and
`choice` (AGAIN, IN: the earlier student followed).
"""
import json as _json

from . import _metaacl

ORIGIN_UNIFORM, ORIGIN_ALP_GMM, ORIGIN_NICHE = 0, 1, 2


class Teacher(_metaacl.Teacher):
    """Base of the teachers below; build one of those."""

    _kind = None

    def __init__(self, low, high, names=None, *, seed=0, reward_range=None, options=None,
                 initial_task=None, history=None, selection="kc", knn=5, pretest_at=None,
                 trajectory=None, student_type=None):
        options = {key: value for key, value in (options or {}).items() if value is not None}
        # What pickling needs to build the same teacher again.
        self._arguments = dict(low=list(low), high=list(high), names=names, seed=seed,
                               reward_range=reward_range, options=options,
                               initial_task=initial_task, history=history, selection=selection,
                               knn=knn, pretest_at=pretest_at, trajectory=trajectory,
                               student_type=student_type)
        super().__init__(self._kind, [float(v) for v in low], [float(v) for v in high],
                         None if names is None else list(names), int(seed), _json.dumps(options),
                         None if reward_range is None else tuple(map(float, reward_range)),
                         None if initial_task is None else [float(v) for v in initial_task],
                         history, selection, int(knn), pretest_at, trajectory, student_type)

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
    """ALP-GMM (Portelas et al. 2019): every `fit_rate` episodes, GMMs with 2..10 Gaussians over
    [task, ALP] of the last `fit_rate` episodes, the lowest AIC kept; tasks from a Gaussian
    chosen in proportion to its mean ALP, or uniform with probability `random_ratio` and during
    the first `bootstrap` episodes."""

    _kind = "alp-gmm"

    def __init__(self, low, high, names=None, *, seed=0, reward_range=None, random_ratio=0.1,
                 fit_rate=250, bootstrap=250):
        super().__init__(low, high, names, seed=seed, reward_range=reward_range,
                         options=dict(random_ratio=random_ratio, fit_rate=fit_rate,
                                      bootstrap=bootstrap))


class Adr(Teacher):
    """ADR as the paper's baseline: a box grown from `initial_task` (default: a corner drawn
    from the seed) by `adr_steps` when the last `adr_queue` rewards on a bound average at least
    `adr_threshold`; a bound is sampled with probability `adr_boundary_probability`."""

    _kind = "adr"

    def __init__(self, low, high, names=None, *, seed=0, reward_range=None, initial_task=None,
                 adr_steps=(0.05, 0.1), adr_threshold=1.0, adr_queue=10,
                 adr_boundary_probability=0.5):
        super().__init__(low, high, names, seed=seed, reward_range=reward_range,
                         initial_task=initial_task,
                         options=dict(adr_steps=list(adr_steps), adr_threshold=adr_threshold,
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
                 bootstrap=250, reward_window=10, time_period=250, relay_after=0, end_pool=0):
        super().__init__(low, high, names, seed=seed, reward_range=reward_range,
                         history=history, selection=selection, knn=knn, pretest_at=pretest_at,
                         trajectory=trajectory, student_type=student_type,
                         options=dict(curriculum=curriculum, random_ratio=random_ratio,
                                      # IN never samples uniformly after the selection
                                      random_ratio_low=None if self._kind == "in" else random_ratio_low,
                                      fit_rate=fit_rate, bootstrap=bootstrap,
                                      reward_window=reward_window, time_period=time_period,
                                      relay_after=relay_after, end_pool=end_pool))


class Again(_FromHistory):
    """AGAIN (paper section 3): ALP-GMM with random_ratio until the pre-test, where
    `observe_kc(kc)` chooses an earlier student of `history` (selection "kc": the best j_s among
    the `knn` nearest KC vectors at the history's pretest_at; "random"; "ground-truth" with
    `student_type`; or `trajectory=id`), then IN's niches of its curriculum (curriculum
    "reward", "time" or "pool") beside ALP-GMM's Gaussians, uniform with random_ratio_low.
    Beyond the paper (docs/beyond.md): `relay_after=N` continues on the next candidate's
    curriculum after N niche tasks below the reward threshold (curriculum "reward"), and
    `end_pool=M` adds M further candidates' last niches at the last GMM; `choice["relayed"]`
    lists the students a relay went on to."""

    _kind = "again"


class In(_FromHistory):
    """IN: the same pre-training and selection as Again, then only the chosen student's niches.
    Its ALP-GMM keeps hearing every episode after the pre-training (it draws no task), so that
    its student can join a history (`HistoryBuilder.add`), as Again's and AlpGmm's can."""

    _kind = "in"


__all__ = ["Teacher", "Random", "AlpGmm", "Adr", "GaussianOracle", "Again", "In",
           "ORIGIN_UNIFORM", "ORIGIN_ALP_GMM", "ORIGIN_NICHE"]
