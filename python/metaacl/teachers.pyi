# Made by metaacl._option_docs from the teacher option table: do not edit by hand.
from typing import Any, Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _metaacl
from ._metaacl import History

__all__ = ["Teacher", "Random", "AlpGmm", "Adr", "GaussianOracle", "Again", "In", "CovarGmm",
           "Riac", "Plr", "Spdl", "Currot", "ORIGIN_UNIFORM", "ORIGIN_ALP_GMM", "ORIGIN_NICHE"]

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

class Random(_TeacherClass):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None) -> None: ...

class AlpGmm(_TeacherClass):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None, random_ratio: float = 0.1,
                 fit_rate: int = 250, bootstrap: int = 250, k_max: int = 10,
                 criterion: Literal["aic", "bic"] = "aic", threads: int = 1) -> None: ...

class Adr(_TeacherClass):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None, adr_steps: _Vector = (0.05, 0.1),
                 adr_threshold: float = 1.0, adr_queue: int = 10,
                 adr_boundary_probability: float = 0.5, initial_task: _Vector = (),
                 adr_start: Literal["corner", "uniform-rounded"] = "corner") -> None: ...

class GaussianOracle(_TeacherClass):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None,
                 oracle_threshold: float = 0.76) -> None: ...

class Again(_FromHistory):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None, history: History,
                 selection: str = "kc", knn: int = 5, pretest_at: Optional[int] = None,
                 trajectory: Optional[int] = None, student_type: Optional[int] = None,
                 random_ratio: float = 0.1, fit_rate: int = 250, bootstrap: int = 250,
                 k_max: int = 10, criterion: Literal["aic", "bic"] = "aic", threads: int = 1,
                 curriculum: Literal["reward", "time", "pool"] = "reward",
                 random_ratio_low: float = 0.02, reward_window: int = 10, time_period: int = 250,
                 relay_after: int = 0, end_pool: int = 0) -> None: ...

class In(_FromHistory):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None, history: History,
                 selection: str = "kc", knn: int = 5, pretest_at: Optional[int] = None,
                 trajectory: Optional[int] = None, student_type: Optional[int] = None,
                 random_ratio: float = 0.1, fit_rate: int = 250, bootstrap: int = 250,
                 k_max: int = 10, criterion: Literal["aic", "bic"] = "aic", threads: int = 1,
                 curriculum: Literal["reward", "time", "pool"] = "reward", reward_window: int = 10,
                 time_period: int = 250, relay_after: int = 0, end_pool: int = 0) -> None: ...

class CovarGmm(_TeacherClass):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None, covar_fit_rate: int = 250,
                 covar_random_ratio: float = 0.2, covar_k_max: int = 10,
                 covar_lp: Literal["positive", "absolute"] = "positive") -> None: ...

class Riac(_TeacherClass):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None, riac_max_region_size: int = 200,
                 riac_alp_window: int = 0, riac_split_attempts: int = 50,
                 riac_min_region_size: int = 0,
                 riac_min_dims_range_ratio: float = 0.06666666666666667,
                 riac_discard_ratio: float = 0.25, riac_sampling: Literal["all", "leaves"] = "all",
                 riac_split_score: Literal["alp-gap", "size-weighted"] = "alp-gap") -> None: ...

class Plr(_TeacherClass):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None, plr_buffer_size: int = 1000,
                 plr_replay_probability: float = 0.5, plr_min_fill: float = 0.5,
                 plr_staleness_coef: float = 0.5, plr_temperature: float = 0.1,
                 plr_prioritization: Literal["rank", "power"] = "rank",
                 plr_score: Literal["learnability", "return-change"] = "learnability",
                 plr_robust: Literal["no", "yes"] = "no") -> None: ...

class Spdl(_TeacherClass):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None, spdl_episodes_per_update: int = 50,
                 spdl_max_kl: float = 0.1, spdl_perf_lb: float = 0.8,
                 spdl_std_lower_bound: float = 0.0, spdl_kl_threshold: float = 8000.0,
                 spdl_target: Literal["uniform", "gaussian"] = "uniform",
                 spdl_init: Literal["centre", "random"] = "centre") -> None: ...

class Currot(_TeacherClass):
    def __init__(self, low: _Vector, high: _Vector, names: Optional[Sequence[str]] = None, *,
                 seed: int = 0, reward_range: _Range = None, currot_delta: float = 0.66,
                 currot_epsilon: float = 0.0, currot_n_samples: int = 500,
                 currot_episodes_per_update: int = 50,
                 currot_wait_until_threshold: Literal["no", "yes"] = "no") -> None: ...
