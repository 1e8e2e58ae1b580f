from . import envs as envs, teachers as teachers
from ._metaacl import History as History, HistoryBuilder as HistoryBuilder
from ._metaacl import InvalidArgument as InvalidArgument

__version__: str
__commit__: str

def train_seeds(seed: int, variant: str = "v1") -> dict: ...
