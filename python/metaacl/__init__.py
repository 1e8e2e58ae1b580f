"""metaacl: Automatic Curriculum Learning and Meta-ACL teachers (Portelas et al., 2021).

The teachers, the history H of earlier students and the environments of metaacl, the same C++
objects the `metaacl` command-line tool runs, for use inside your own training loop:

    import metaacl
    teacher = metaacl.teachers.AlpGmm(low=[0, 0], high=[1, 1], seed=1)
    for episode in range(20000):
        task = teacher.sample()                 # numpy float64 array
        reward = run_episode(task)              # your environment and agent, in [0, 1]
        teacher.update(task, reward)

Meta-ACL: `metaacl.History.load(folder)` reads H from an experiment, `metaacl.HistoryBuilder`
builds it from a classroom you trained in Python, and `metaacl.teachers.Again(..., history=H)`
pre-trains, takes the student's KC vector with `observe_kc`, and follows the curriculum of the
earlier student it chose.
"""
from . import _metaacl
from ._metaacl import History, HistoryBuilder, InvalidArgument, train_seeds
from . import teachers, envs

__version__ = _metaacl.__version__
__commit__ = _metaacl.__commit__  # the git commit the extension was built from
__all__ = ["History", "HistoryBuilder", "InvalidArgument", "train_seeds", "teachers", "envs",
           "__version__", "__commit__"]
