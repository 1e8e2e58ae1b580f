"""The stubs and the option reference are made from the C++ option table: the committed files
must equal what metaacl._option_docs makes now (after a change to the table, run
`python -m metaacl._option_docs --write .`)."""
import inspect
import os

import pytest

from metaacl import _option_docs, teachers

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.mark.parametrize("relative", ["python/metaacl/teachers.pyi", "docs/teacher_options.md"])
def test_the_committed_file_is_what_the_table_makes(relative):
    path = os.path.join(SOURCE, relative)
    if not os.path.exists(path):
        pytest.skip("not a source tree: %s" % path)
    with open(path) as committed:
        assert committed.read() == _option_docs.targets(SOURCE)[path], (
            "%s is out of date: run python -m metaacl._option_docs --write ." % relative)


def test_signatures_defaults_and_docs_come_from_the_table():
    table = {row["name"]: row for row in teachers._OPTION_TABLE}
    for cls in _option_docs.CLASSES:
        parameters = inspect.signature(cls).parameters
        for row in teachers._options_of(cls._kind):
            assert parameters[row["name"]].default == teachers._python_default(row)
            assert row["help"] in cls.__doc__
        taken = {name for name in parameters if name in table}
        assert taken == {row["name"] for row in teachers._options_of(cls._kind)}
    assert "random_ratio_low" not in inspect.signature(teachers.In).parameters


def test_an_option_of_another_teacher_is_a_type_error_naming_it():
    with pytest.raises(TypeError, match="unexpected keyword argument 'adr_queue'"):
        teachers.AlpGmm([0, 0], [1, 1], adr_queue=3)
    with pytest.raises(TypeError, match="missing required keyword argument: 'history'"):
        teachers.Again([0, 0], [1, 1])
