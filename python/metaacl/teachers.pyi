from typing import Optional, Sequence, Tuple

from . import _metaacl
from ._metaacl import History

ORIGIN_UNIFORM: int
ORIGIN_ALP_GMM: int
ORIGIN_NICHE: int

_Bounds = Sequence[float]
_Range = Optional[Tuple[float, float]]

class Teacher(_metaacl.Teacher): ...

class Random(Teacher):
    def __init__(self, low: _Bounds, high: _Bounds, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None) -> None: ...

class AlpGmm(Teacher):
    def __init__(self, low: _Bounds, high: _Bounds, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None, random_ratio: float = 0.1,
                 fit_rate: int = 250, bootstrap: int = 250) -> None: ...

class Adr(Teacher):
    def __init__(self, low: _Bounds, high: _Bounds, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None,
                 initial_task: Optional[Sequence[float]] = None,
                 adr_steps: Sequence[float] = (0.05, 0.1), adr_threshold: float = 1.0,
                 adr_queue: int = 10, adr_boundary_probability: float = 0.5) -> None: ...

class GaussianOracle(Teacher):
    def __init__(self, low: _Bounds, high: _Bounds, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None,
                 oracle_threshold: float = 0.76) -> None: ...

class _FromHistory(Teacher):
    def __init__(self, low: _Bounds, high: _Bounds, names: Optional[Sequence[str]] = None, *,
                 history: Optional[History], seed: int = 0, reward_range: _Range = None,
                 selection: str = "kc", knn: int = 5, pretest_at: Optional[int] = None,
                 trajectory: Optional[int] = None, student_type: Optional[int] = None,
                 curriculum: str = "reward", random_ratio: float = 0.1,
                 random_ratio_low: float = 0.02, fit_rate: int = 250, bootstrap: int = 250,
                 reward_window: int = 10, time_period: int = 250, relay_after: int = 0,
                 end_pool: int = 0) -> None: ...

class Again(_FromHistory): ...
class In(_FromHistory): ...
