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
import inspect as _inspect
import json as _json
import numbers as _numbers
from collections.abc import Mapping as _Mapping

from . import _metaacl

ORIGIN_UNIFORM, ORIGIN_ALP_GMM, ORIGIN_NICHE = 0, 1, 2

# Every teacher and its options, each written once in C++ (the teacher's own source, listed in
# teachers/teacher_types.cpp): the classes below, their keyword arguments, defaults, types and
# docstrings come from it; the C++ side checks the bounds, naming the same keywords.
_OPTION_TABLE = [dict(row, default=_json.loads(row["default_json"]))
                 for row in _metaacl.teacher_option_table()]
_OPTIONS = {row["name"]: row for row in _OPTION_TABLE}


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
    row = _OPTIONS.get(name)
    kind = row["type"] if row else None
    if kind == "integer":
        return _integer(where, name, value)
    if kind == "real":
        return _real(where, name, value)
    if kind == "choice":
        return _string(where, name, value)
    if kind == "reals":
        return _reals(where, name, value)
    return value  # not an option: refused by the C++ side, which lists the teacher's options


_REQUIRED = object()  # a parameter without a default


def _options_of(kind):
    return [row for row in _OPTION_TABLE if kind in row["teachers"]]


def _option_docs(kind):
    """The "Options" part of a class docstring, from the option table."""
    rows = _options_of(kind)
    if not rows:
        return ""
    lines = ["", "", "Options (keyword arguments; the experiment files' keys):"]
    for row in rows:
        lines.append("    %s=%r: %s (%s)." % (row["name"], _python_default(row), row["help"],
                                             row["expected"]))
    return "\n".join(lines)


def _python_default(row):
    return tuple(row["default"]) if row["type"] == "reals" else row["default"]


def _with_options(cls):
    """Gives `cls` (a teacher class with `_kind` and `_PARAMETERS`) its keyword options: an
    __init__ signature with the table's defaults, and their docs."""
    parameters = [_inspect.Parameter("self", _inspect.Parameter.POSITIONAL_OR_KEYWORD),
                  _inspect.Parameter("low", _inspect.Parameter.POSITIONAL_OR_KEYWORD),
                  _inspect.Parameter("high", _inspect.Parameter.POSITIONAL_OR_KEYWORD),
                  _inspect.Parameter("names", _inspect.Parameter.POSITIONAL_OR_KEYWORD,
                                     default=None)]
    for name, default in cls._PARAMETERS:
        parameters.append(_inspect.Parameter(
            name, _inspect.Parameter.KEYWORD_ONLY,
            default=_inspect.Parameter.empty if default is _REQUIRED else default))
    for row in _options_of(cls._kind):
        parameters.append(_inspect.Parameter(row["name"], _inspect.Parameter.KEYWORD_ONLY,
                                             default=_python_default(row)))

    def __init__(self, low, high, names=None, **keywords):
        _TeacherClass.__init__(self, low, high, names, **keywords)

    __init__.__signature__ = _inspect.Signature(parameters)
    __init__.__qualname__ = cls.__name__ + ".__init__"
    __init__.__doc__ = "See %s." % cls.__name__
    cls.__init__ = __init__
    cls.__doc__ = (cls.__doc__ or "") + _option_docs(cls._kind)
    return cls


class Teacher(_metaacl.Teacher):
    """Base of the teachers below; build one of those."""

    _kind = None

    def __init__(self, low, high, names=None, *, seed=0, reward_range=None, options=None,
                 history=None, selection="kc", knn=5, pretest_at=None, trajectory=None,
                 student_type=None, initial_task=None):
        where = "metaacl.teachers.%s" % type(self).__name__
        if self._kind is None:
            raise TypeError("metaacl.teachers.Teacher is the base class: build one of %s"
                            % ", ".join(row["python_class"] for row in _TYPES))
        # Every argument checked here, so that a wrong type is a TypeError naming it.
        if options is not None and not isinstance(options, _Mapping):
            raise TypeError("%s: options= must be a dict, not %s" % (where, _describe(options)))
        options = dict(options or {})
        if initial_task is not None:  # an ADR option now; pickles from before pass it here
            options.setdefault("initial_task", initial_task)
        options = {key: _option(where, key, value) for key, value in options.items()
                   if value is not None}
        if history is not None and not isinstance(history, _metaacl.History):
            raise TypeError("%s: history= must be a metaacl.History (History.load(path) or "
                            "HistoryBuilder.build()), not %s" % (where, _describe(history)))
        low, high = _reals(where, "low", low), _reals(where, "high", high)
        names = _names(where, names)
        seed = _seed(where, seed)
        reward_range = _reward_range(where, reward_range)
        selection = _string(where, "selection", selection)
        knn = _integer(where, "knn", knn)
        pretest_at = _optional_integer(where, "pretest_at", pretest_at)
        trajectory = _optional_integer(where, "trajectory", trajectory)
        student_type = _optional_integer(where, "student_type", student_type)
        # What pickling needs to build the same teacher again.
        self._arguments = dict(low=low, high=high, names=names, seed=seed,
                               reward_range=reward_range, options=options,
                               history=history, selection=selection,
                               knn=knn, pretest_at=pretest_at, trajectory=trajectory,
                               student_type=student_type)
        super().__init__(self._kind, low, high, names, seed, _json.dumps(options), reward_range,
                         history, selection, knn, pretest_at, trajectory, student_type)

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
    if isinstance(log, tuple):  # pickled before logs were sealed (December 2026): the same calls
        _replay_unsealed(teacher, *log)
    else:
        teacher._replay(log)
    return teacher


def _replay_unsealed(teacher, calls, tasks, rewards, kcs):
    dims = len(teacher.task_space["low"])
    tasks = [list(tasks[i:i + dims]) for i in range(0, len(tasks), dims)]
    updates, kcs = iter(zip(tasks, rewards)), iter(kcs)
    for call in calls:  # 0 sample, 1 update, 2 observe_kc
        if call == 0:
            teacher.sample()
        elif call == 1:
            teacher.update(*next(updates))
        else:
            teacher.observe_kc(next(kcs))


class _TeacherClass(Teacher):
    """What the classes below share: their own parameters (`_PARAMETERS`, with defaults) and the
    options of their kind are keyword-only; an option not given keeps the table's default."""

    _PARAMETERS = (("seed", 0), ("reward_range", None))

    def __init__(self, low, high, names=None, **keywords):
        where = "metaacl.teachers.%s" % type(self).__name__
        own = dict(self._PARAMETERS)
        taken = {row["name"] for row in _options_of(self._kind)}
        options = {}
        for key, value in keywords.items():
            if key in own:
                own[key] = value
            elif key in taken:
                options[key] = value
            else:
                raise TypeError("%s() got an unexpected keyword argument '%s' (its options: %s)"
                                % (where, key, ", ".join(sorted(taken)) or "none"))
        missing = [key for key, value in own.items() if value is _REQUIRED]
        if missing:
            raise TypeError("%s() missing required keyword argument: '%s'" % (where, missing[0]))
        super().__init__(low, high, names, options=options, **own)


class _FromHistory(_TeacherClass):
    _PARAMETERS = _TeacherClass._PARAMETERS + (
        ("history", _REQUIRED), ("selection", "kc"), ("knn", 5), ("pretest_at", None),
        ("trajectory", None), ("student_type", None))


def _teacher_class(row):
    """The class of one teacher of the registry: its name, docstring and keyword options."""
    base = _FromHistory if row["uses_history"] else _TeacherClass
    cls = type(row["python_class"], (base,), {"__doc__": row["doc"], "_kind": row["name"],
                                              "__module__": __name__})
    return _with_options(cls)


_TYPES = _metaacl.teacher_types()
_CLASSES = [_teacher_class(row) for row in _TYPES]
globals().update({cls.__name__: cls for cls in _CLASSES})

__all__ = (["Teacher"] + [cls.__name__ for cls in _CLASSES]
           + ["ORIGIN_UNIFORM", "ORIGIN_ALP_GMM", "ORIGIN_NICHE"])
