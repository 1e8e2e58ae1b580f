from . import envs as envs, teachers as teachers
from ._metaacl import History as History, HistoryBuilder as HistoryBuilder
from ._metaacl import InvalidArgument as InvalidArgument, train_seeds as train_seeds

__version__: str
__commit__: str
__all__ = ["History", "HistoryBuilder", "InvalidArgument", "train_seeds", "teachers", "envs",
           "__version__", "__commit__"]
