"""The texts made from the teacher registry and its option table (teachers/teacher_types.cpp,
each teacher's options in its own source): the stubs
python/metaacl/teachers.pyi and the reference docs/teacher_options.md. Both are committed, and a
test checks that they equal what this module makes (tests/test_option_docs.py), so that adding
an option to the table and not regenerating them fails.

    python -m metaacl._option_docs --write SOURCE_DIR   # rewrites both files
"""
import argparse
import os
import sys

from . import teachers

# Every teacher class the package exports, in the order of its __all__.
CLASSES = [getattr(teachers, name) for name in teachers.__all__
           if isinstance(getattr(teachers, name), type)
           and issubclass(getattr(teachers, name), teachers._TeacherClass)]

# The types of the classes' own parameters (not teacher options).
_PARAMETER_TYPES = {
    "seed": "int", "reward_range": "_Range", "initial_task": "Optional[_Vector]",
    "history": "History", "selection": "str", "knn": "int", "pretest_at": "Optional[int]",
    "trajectory": "Optional[int]", "student_type": "Optional[int]",
}

_STUB_HEAD = '''# Made by metaacl._option_docs from the teacher option table: do not edit by hand.
from typing import Any, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _metaacl
from ._metaacl import History

__all__ = [{all}]

ORIGIN_UNIFORM: int
ORIGIN_ALP_GMM: int
ORIGIN_NICHE: int

# Task-space bounds and tasks: a sequence of numbers or a 1-D numpy array.
_Vector = Union[Sequence[float], npt.NDArray[np.floating[Any]], npt.NDArray[np.integer[Any]]]
_Range = Optional[Tuple[float, float]]

class Teacher(_metaacl.Teacher):
    # The base of the classes below (it refuses to be built itself); options= takes the
    # keyword options of the teacher's class.
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None,
                 options: Optional[Mapping[str, Any]] = None, history: Optional[History] = None,
                 selection: str = "kc", knn: int = 5, pretest_at: Optional[int] = None,
                 trajectory: Optional[int] = None, student_type: Optional[int] = None,
                 initial_task: Optional[_Vector] = None) -> None: ...

class _TeacherClass(Teacher):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None,
                 **keywords: Any) -> None: ...

class _FromHistory(_TeacherClass): ...
'''


def _option_type(row):
    if row["type"] == "real":
        return "float"
    if row["type"] == "integer":
        return "int"
    if row["type"] == "choice":
        return "Literal[%s]" % ", ".join('"%s"' % c for c in row["choices"])
    return "_Vector"


def _literal(value):
    if isinstance(value, str):
        return '"%s"' % value
    if isinstance(value, tuple):
        return "(%s)" % ", ".join(repr(v) for v in value)
    return repr(value)


def _wrap(head, items, indent):
    """`head(item, item, ...) -> None: ...` in lines of at most 100 columns."""
    lines, line = [], head
    for i, item in enumerate(items):
        piece = item + ("," if i + 1 < len(items) else ") -> None: ...")
        if len(line) + 1 + len(piece) > 100:
            lines.append(line)
            line = " " * indent + piece
        else:
            line = line + ("" if line.endswith("(") else " ") + piece
    lines.append(line)
    return "\n".join(lines)


def _lines(text, width):
    """`text` (items joined by ", ") cut after commas into lines of at most `width` columns."""
    lines, line = [], ""
    for item in text.split(", "):
        piece = item if not line else line + ", " + item
        if len(piece) + 1 > width and line:
            lines.append(line + ",")
            line = item
        else:
            line = piece
    return lines + [line]


def stub_text():
    """teachers.pyi: the base classes, then each class's signature from the table."""
    names = ", ".join('"%s"' % name for name in teachers.__all__)
    out = [_STUB_HEAD.replace("{all}", "\n           ".join(_lines(names, 88)))]
    for cls in CLASSES:
        base = "_FromHistory" if issubclass(cls, teachers._FromHistory) else "_TeacherClass"
        items = ["self", "low: _Vector", "high: _Vector",
                 "names: Optional[Sequence[str]] = None", "*"]
        for name, default in cls._PARAMETERS:
            typed = "%s: %s" % (name, _PARAMETER_TYPES[name])
            items.append(typed if default is teachers._REQUIRED
                         else "%s = %s" % (typed, _literal(default)))
        for row in teachers._options_of(cls._kind):
            items.append("%s: %s = %s" % (row["name"], _option_type(row),
                                          _literal(teachers._python_default(row))))
        out.append("class %s(%s):" % (cls.__name__, base))
        out.append(_wrap("    def __init__(", items, 17))
        out.append("")
    return "\n".join(out).rstrip("\n") + "\n"


_SECTIONS = {
    "condition": "each condition",
    "alp_gmm": "`alp_gmm:` (once, for every condition)",
    "meta": "`meta:` (once, for every condition)",
    "call": "not in files: given by the call (Python, `metaacl train`); experiments choose "
            "`adr_start` by env",
}


def markdown_text():
    """docs/teacher_options.md: one row per option."""
    cell = lambda text: text.replace("\n", " ").replace("|", "\\|")  # noqa: E731 (a table cell)
    classes = {cls._kind: cls.__name__ for cls in CLASSES}
    out = ["# Teachers and their options", "",
           "Made by `python -m metaacl._option_docs --write .` from the teacher registry "
           "(`src/metaacl/teachers/teacher_types.cpp`; each teacher defines its options in its "
           "own source); do not edit by hand.", "",
           "| teacher | Python class | needs a history | envs | what it does |",
           "|---|---|---|---|---|"]
    for row in teachers._TYPES:
        out.append("| `%s` | `%s` | %s | %s | %s |" % (
            row["name"], row["python_class"], "yes" if row["uses_history"] else "no",
            ", ".join(row["envs"]) or "any", cell(row["doc"])))
    out += ["", "Each option has one name everywhere: the key in an experiment file (in a "
            "condition, or under the section said here), the keyword argument of the Python "
            "class, and the flag of `metaacl train` (with `-` for `_`). A teacher refuses an "
            "option it does not take.",
            "", "| option | teachers | default | allowed | in an experiment file | meaning |",
            "|---|---|---|---|---|---|"]
    for row in teachers._OPTION_TABLE:
        takers = ", ".join("%s (`%s`)" % (classes[k], k) for k in row["teachers"])
        default = teachers._python_default(row)
        out.append("| `%s` | %s | `%s` | %s | %s | %s |" % (
            row["name"], takers, _literal(default).replace('"', ""), row["expected"],
            _SECTIONS[row["section"]], cell(row["help"])))
    return "\n".join(out) + "\n"


def targets(source_dir):
    return {os.path.join(source_dir, "python", "metaacl", "teachers.pyi"): stub_text(),
            os.path.join(source_dir, "docs", "teacher_options.md"): markdown_text()}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", metavar="SOURCE_DIR", required=True,
                        help="the repository whose teachers.pyi and docs/teacher_options.md to "
                             "rewrite")
    args = parser.parse_args(argv)
    for path, text in targets(args.write).items():
        with open(path, "w") as out:
            out.write(text)
        print("wrote", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
