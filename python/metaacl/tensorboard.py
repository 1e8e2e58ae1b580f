"""TensorBoard output for metaacl: an experiment folder exported as event files, and an SB3
callback that logs a teacher while a Stable-Baselines3 agent trains.

An experiment folder of `metaacl run`::

    python -m metaacl.tensorboard results/quickstart --logdir runs/quickstart
    tensorboard --logdir runs

or `metaacl.tensorboard.write_experiment("results/quickstart", "runs/quickstart")`. What it
writes (steps are the budget's unit: episodes for the toy, env steps for Box2D students):

- `curve/<condition>/mean`, `curve/<condition>/mean_plus_sem`, `curve/<condition>/mean_minus_sem`:
  the test students' learning curves, mean and mean ± standard error of the mean (over the
  students that have a score at that step); `student/<condition>/<index>`: each student's curve.
  The classroom's as `classroom/curve/...` and `classroom/student/<index>`.
- `final_score/<condition>/mean`, `/std` (n - 1), `/sem`, `/n` (one point, at the condition's last
  curve step) and the histogram `final_scores/<condition>` of its students' final scores
  (`classroom/final_score/...`, `classroom/final_scores` for the classroom).
- `task_sampling/<condition>`: an image of the tasks the condition's test student 0 sampled (the
  runs the store keeps them for), coloured by episode (purple: first, yellow: last), marked by
  origin (x uniform, filled square ALP-GMM Gaussian, hollow square IN niche); its legend (axes,
  colours, markers) is the image's description and the text `task_sampling_legend/<condition>`.
- `alp/classroom/<student>/{max_lp,mean_lp,gaussians,reward_mean}` and
  `alp/classroom/<student>/gaussian_<k>`: per GMM fit of the classroom's ALP-GMM (step: the episode
  of the fit), the largest and mean ALP of its Gaussians (the last coordinate of each Gaussian's
  mean over [task, ALP]), their number, the fit's reward threshold mu_r, and the ALP of Gaussian k
  (in the order the fit stores them). An online history's test trajectories as
  `alp/<condition>/<student>/...`. They come from `metaacl history DIR --json`, so they need the
  `metaacl` program (--cli, $METAACL_CLI, beside the package, or on PATH); without it they are
  skipped with a warning. `--no-fits` skips them.
- `experiment/config`: the resolved configuration (text), and a Custom Scalars layout (a margin
  chart of mean ± sem per condition, all conditions' means together, the classroom's max ALP).

The event files are written with tensorboard's own writer into a temporary folder beside LOGDIR,
renamed into place when complete: an export that fails or is interrupted leaves no LOGDIR (and
an existing LOGDIR is only replaced with --overwrite).

An SB3 callback, `TeacherLogger(teacher_or_wrapper, log_every=1000)`, records the teacher into
SB3's logger (and so into its TensorBoard output when the model has `tensorboard_log=`)::

    model = PPO("MlpPolicy", venv, tensorboard_log="runs/ppo")
    model.learn(100_000, callback=metaacl.tensorboard.TeacherLogger(venv))

Only numpy is needed to import this module; tensorboard is imported when an export runs and
stable_baselines3 when `TeacherLogger` is first used.
"""
import argparse
import json
import math
import os
import shutil
import sqlite3
import struct
import subprocess
import sys
import time
import urllib.parse
import zlib
from pathlib import Path

import numpy as _np

__all__ = ["write_experiment", "ExportError", "TeacherLogger", "task_sampling_image",
           "encode_png", "main"]


class ExportError(Exception):
    """An experiment folder that cannot be exported (missing, not an experiment, damaged), or a
    LOGDIR that cannot be written. The message names the folder."""


# ---------------------------------------------------------------------------------------------
# Pictures: numpy only.

# Viridis at five points (purple, blue, teal, green, yellow), interpolated linearly.
_COLOUR_STOPS = _np.array([[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98],
                           [253, 231, 37]], dtype=_np.float64)

# Marker pixels (dx, dy) per task origin: 0 uniform (an x), 1 an ALP-GMM Gaussian (a filled
# square), 2 an IN niche (a hollow square).
_MARKERS = {
    0: [(d, d) for d in range(-2, 3)] + [(d, -d) for d in range(-2, 3) if d != 0],
    1: [(dx, dy) for dx in range(-1, 2) for dy in range(-1, 2)],
    2: [(dx, dy) for dx in range(-2, 3) for dy in range(-2, 3) if max(abs(dx), abs(dy)) == 2],
}
# The same, smaller, for pictures of many tasks.
_SMALL_MARKERS = {
    0: [(-1, -1), (1, 1), (0, 0), (-1, 1), (1, -1)],
    1: [(0, 0), (1, 0), (0, 1), (1, 1)],
    2: [(dx, dy) for dx in range(-1, 2) for dy in range(-1, 2) if (dx, dy) != (0, 0)],
}
_SMALL_FROM = 3000  # tasks

IMAGE_PLOT_SIZE = 384   # the square plotting area, in pixels
_MARGIN = 12
_BAR_GAP, _BAR_HEIGHT = 8, 12


def _colours(t):
    """RGB uint8 colours of t in [0, 1] along _COLOUR_STOPS."""
    t = _np.clip(_np.asarray(t, dtype=_np.float64), 0.0, 1.0) * (len(_COLOUR_STOPS) - 1)
    i = _np.minimum(t.astype(_np.int64), len(_COLOUR_STOPS) - 2)
    f = (t - i)[..., None]
    return _np.round(_COLOUR_STOPS[i] * (1 - f) + _COLOUR_STOPS[i + 1] * f).astype(_np.uint8)


def task_sampling_image(x, y, episodes, origins, low, high, size=IMAGE_PLOT_SIZE):
    """An RGB picture (uint8, shape (H, W, 3)) of sampled tasks: x along the first task
    dimension (low[0] left, high[0] right), y along the second (low[1] at the bottom), each task
    coloured by its episode (purple first, yellow last; the bar below the plot is the scale) and
    marked by origin (x uniform, filled square ALP-GMM, hollow square IN niche; smaller markers
    from 3000 tasks on). Later episodes are drawn over earlier ones.
    H = size + 2 * 12 + 8 + 12, W = size + 2 * 12."""
    x = _np.asarray(x, dtype=_np.float64)
    y = _np.asarray(y, dtype=_np.float64)
    episodes = _np.asarray(episodes, dtype=_np.float64)
    origins = _np.asarray(origins, dtype=_np.int64)
    if not (x.shape == y.shape == episodes.shape == origins.shape and x.ndim == 1):
        raise ValueError("task_sampling_image: x, y, episodes and origins must be 1-D arrays of "
                         "one length")
    width = size + 2 * _MARGIN
    height = size + 2 * _MARGIN + _BAR_GAP + _BAR_HEIGHT
    image = _np.full((height, width, 3), 255, dtype=_np.uint8)
    top, left = _MARGIN, _MARGIN
    # Grid at the quarters, then the frame.
    for q in (1, 2, 3):
        p = q * (size - 1) // 4
        image[top:top + size, left + p] = 225
        image[top + p, left:left + size] = 225
    image[top, left:left + size] = image[top + size - 1, left:left + size] = 120
    image[top:top + size, left] = image[top:top + size, left + size - 1] = 120
    # The colour bar: episode 0 (left) to the last (right).
    bar_top = top + size + _BAR_GAP
    image[bar_top:bar_top + _BAR_HEIGHT, left:left + size] = _colours(
        _np.linspace(0.0, 1.0, size))[None, :, :]
    if x.size:
        span = _np.array(high, dtype=_np.float64)[:2] - _np.array(low, dtype=_np.float64)[:2]
        span[span <= 0] = 1.0
        u = (x - low[0]) / span[0]
        v = (y - low[1]) / span[1]
        keep = _np.isfinite(u) & _np.isfinite(v) & _np.isfinite(episodes)
        u, v, e, o = u[keep], v[keep], episodes[keep], origins[keep]
        px = left + _np.clip(_np.round(u * (size - 1)), 0, size - 1).astype(_np.int64)
        py = top + (size - 1) - _np.clip(_np.round(v * (size - 1)), 0, size - 1).astype(_np.int64)
        last = e.max() if e.size else 0.0
        colour = _colours(e / last if last > 0 else _np.zeros_like(e))
        order = _np.argsort(e, kind="stable")
        markers = _SMALL_MARKERS if order.size >= _SMALL_FROM else _MARKERS
        # In chunks of episodes, so that later ones cover earlier ones whatever the marker.
        for chunk in _np.array_split(order, min(32, max(1, order.size))):
            for origin, offsets in markers.items():
                sel = chunk[o[chunk] == origin] if origin != 0 else chunk[(o[chunk] != 1) &
                                                                          (o[chunk] != 2)]
                if not sel.size:
                    continue
                for dx, dy in offsets:
                    cx = _np.clip(px[sel] + dx, left, left + size - 1)
                    cy = _np.clip(py[sel] + dy, top, top + size - 1)
                    image[cy, cx] = colour[sel]
    return image


def encode_png(image):
    """PNG bytes of an RGB (H, W, 3) or grey (H, W) uint8 array (zlib only)."""
    image = _np.ascontiguousarray(image, dtype=_np.uint8)
    if image.ndim == 2:
        colour_type, channels = 0, 1
    elif image.ndim == 3 and image.shape[2] == 3:
        colour_type, channels = 2, 3
    else:
        raise ValueError("encode_png: an (H, W, 3) or (H, W) uint8 array, not shape %r"
                         % (image.shape,))
    height, width = image.shape[:2]
    rows = image.reshape(height, width * channels)
    raw = _np.concatenate([_np.zeros((height, 1), dtype=_np.uint8), rows], axis=1).tobytes()

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 6))
            + chunk(b"IEND", b""))


# ---------------------------------------------------------------------------------------------
# Reading an experiment folder.

_REQUIRED_TABLES = ("config", "runs", "curves")


def _locate(folder):
    """(folder, its experiment.db) for an experiment folder or its experiment.db."""
    path = Path(folder)
    if not path.exists():
        raise ExportError("%s does not exist (give an experiment folder of `metaacl run`)" % path)
    if path.is_file():
        if path.name != "experiment.db":
            raise ExportError("%s is not an experiment folder (a folder of `metaacl run`, with "
                              "experiment.db in it)" % path)
        return path.parent, path
    db = path / "experiment.db"
    if not db.is_file():
        raise ExportError("%s is not an experiment folder: it has no experiment.db "
                          "(`metaacl run FILE.yaml --out %s` makes one)" % (path, path))
    return path, db


def _connect(folder, db):
    uri = "file:%s?mode=ro" % urllib.parse.quote(str(db.resolve()))
    try:
        connection = sqlite3.connect(uri, uri=True)
        tables = {row[0] for row in connection.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table'")}
    except sqlite3.OperationalError:
        # A WAL database on a read-only copy whose -shm cannot be made: read it as it is.
        try:
            connection = sqlite3.connect(uri + "&immutable=1", uri=True)
            tables = {row[0] for row in connection.execute(
                "SELECT name FROM sqlite_master WHERE type = 'table'")}
        except sqlite3.Error as error:
            raise ExportError("%s: cannot read %s (%s)" % (folder, db.name, error)) from error
    except sqlite3.DatabaseError as error:
        raise ExportError("%s: %s is damaged or not a SQLite database (%s)"
                          % (folder, db.name, error)) from error
    missing = [name for name in _REQUIRED_TABLES if name not in tables]
    if missing:
        raise ExportError("%s is not an experiment folder of metaacl: %s has no table %s"
                          % (folder, db.name, ", ".join(missing)))
    try:
        check = connection.execute("PRAGMA quick_check").fetchall()
    except sqlite3.DatabaseError as error:
        raise ExportError("%s: %s is damaged (%s)" % (folder, db.name, error)) from error
    if check != [("ok",)]:
        raise ExportError("%s: %s is damaged (SQLite's check: %s)"
                          % (folder, db.name, "; ".join(str(row[0]) for row in check[:3])))
    return connection, tables


def _decode_samples(blob, where):
    """The sampled tasks of one run (store/record_codec.cpp, encode_samples): a uint32 count,
    then per task float32 x, float32 y, int8 origin, int32 episode, little-endian."""
    record = _np.dtype([("x", "<f4"), ("y", "<f4"), ("origin", "i1"), ("episode", "<i4")])
    blob = bytes(blob)
    if len(blob) < 4:
        raise ExportError("%s: its sampled tasks are damaged (%d bytes)" % (where, len(blob)))
    (count,) = struct.unpack_from("<I", blob)
    if len(blob) != 4 + count * record.itemsize:
        raise ExportError("%s: its sampled tasks are damaged (%d bytes for %d tasks)"
                          % (where, len(blob), count))
    return _np.frombuffer(blob, dtype=record, count=count, offset=4)


class _Experiment:
    """What the export needs from DIR/experiment.db, read at once (before anything is written)."""

    def __init__(self, folder):
        self.folder, self.db = _locate(folder)
        connection, tables = _connect(self.folder, self.db)
        try:
            self._read(connection, tables)
        except sqlite3.DatabaseError as error:
            raise ExportError("%s: %s is damaged (%s)" % (self.folder, self.db.name, error)) \
                from error
        finally:
            connection.close()

    def _read(self, connection, tables):
        row = connection.execute("SELECT value FROM config WHERE key = 'resolved'").fetchone()
        if row is None:
            raise ExportError("%s: %s holds no configuration (an experiment that never started?)"
                              % (self.folder, self.db.name))
        try:
            self.config = json.loads(row[0])
        except (TypeError, ValueError) as error:
            raise ExportError("%s: the configuration in %s is damaged (%s)"
                              % (self.folder, self.db.name, error)) from error
        self.runs = {}  # (phase, condition) -> {student: final score}
        for phase, condition, student, score in connection.execute(
                "SELECT phase, condition, student, final_score FROM runs"):
            self.runs.setdefault((phase, condition), {})[int(student)] = float(score)
        if not self.runs:
            raise ExportError("%s holds no finished run yet" % self.folder)
        self.curves = {}  # (phase, condition) -> {student: (steps, scores)}
        for phase, condition, student, step, score in connection.execute(
                "SELECT phase, condition, student, step, score FROM curves "
                "ORDER BY phase, condition, student, step"):
            per = self.curves.setdefault((phase, condition), {}).setdefault(int(student), ([], []))
            per[0].append(int(step))
            per[1].append(float(score))
        self.samples = {}  # (phase, condition, student) -> structured array
        if "samples" in tables:
            for phase, condition, student, data in connection.execute(
                    "SELECT phase, condition, student, data FROM samples"):
                where = "%s: %s/%s/%s" % (self.folder, phase, condition, student)
                self.samples[(phase, condition, int(student))] = _decode_samples(data, where)
        self.trajectory_ids = {}  # None (the classroom) or a condition -> [student ids]
        if "trajectories" in tables:
            ids = [int(r[0]) for r in connection.execute(
                "SELECT student FROM trajectories ORDER BY student")]
            if ids:
                self.trajectory_ids[None] = ids
        if "test_trajectories" in tables:
            for condition, student in connection.execute(
                    "SELECT condition, student FROM test_trajectories ORDER BY condition, student"):
                self.trajectory_ids.setdefault(condition, []).append(int(student))

    def conditions(self):
        """The test conditions in the file's order, then any other the database holds."""
        named = [c.get("name") for c in self.config.get("conditions", [])]
        stored = sorted({c for (phase, c) in self.runs if phase == "test"})
        return [c for c in named if c in stored] + [c for c in stored if c not in named]

    def task_space(self, samples):
        """(low, high, names) of the experiment's task space (from metaacl's envs), else the
        samples' range."""
        env = self.config.get("env", {})
        try:
            from . import _metaacl
            name = env.get("name", "toy")
            if name == "toy":
                space = _metaacl.ToyStudent(env.get("variant", "v1"), 0).task_space
            else:
                bodies = env.get("bodies") or ["walker"]
                space = _metaacl.Box2dEnv(name, bodies[0], 1.0).task_space
            return list(space["low"]), list(space["high"]), list(space["names"])
        except Exception:  # an env this build does not have: the data's own range
            low = [float(samples["x"].min()), float(samples["y"].min())]
            high = [float(samples["x"].max()), float(samples["y"].max())]
            return low, high, ["x0", "x1"]


# ---------------------------------------------------------------------------------------------
# Writing event files.

class _Events:
    """Summaries into one event file, through tensorboard's EventFileWriter."""

    def __init__(self, logdir):
        from tensorboard.compat.proto import event_pb2, summary_pb2
        from tensorboard.summary.writer.event_file_writer import EventFileWriter
        self._event_pb2, self._summary_pb2 = event_pb2, summary_pb2
        self._writer = EventFileWriter(str(logdir), max_queue_size=1000, flush_secs=120)
        self._wall_time = time.time()
        self.counts = {"scalars": 0, "histograms": 0, "images": 0, "texts": 0}

    def _emit(self, step, values):
        if values:
            event = self._event_pb2.Event(wall_time=self._wall_time, step=int(step),
                                          summary=self._summary_pb2.Summary(value=values))
            self._writer.add_event(event)

    def scalars(self, step, pairs):
        """Several scalars at one step, in one event: pairs of (tag, value)."""
        values = [self._summary_pb2.Summary.Value(tag=tag, simple_value=float(value))
                  for tag, value in pairs]
        self.counts["scalars"] += len(values)
        self._emit(step, values)

    def histogram(self, tag, step, data):
        summary_pb2 = self._summary_pb2
        data = _np.asarray(data, dtype=_np.float64)
        data = data[_np.isfinite(data)]
        if not data.size:
            return
        low, high = float(data.min()), float(data.max())
        if high > low:
            counts, edges = _np.histogram(data, bins=min(30, max(5, data.size)), range=(low, high))
        else:  # every value equal: one narrow bucket around it
            width = max(abs(low) * 1e-3, 1e-3)
            counts, edges = _np.array([data.size]), _np.array([low - width, low + width])
        histo = summary_pb2.HistogramProto(
            min=low, max=high, num=float(data.size), sum=float(data.sum()),
            sum_squares=float(_np.square(data).sum()), bucket_limit=[float(e) for e in edges[1:]],
            bucket=[float(c) for c in counts])
        self.counts["histograms"] += 1
        self._emit(step, [summary_pb2.Summary.Value(tag=tag, histo=histo)])

    def image(self, tag, step, rgb, description=""):
        summary_pb2 = self._summary_pb2
        image = summary_pb2.Summary.Image(height=rgb.shape[0], width=rgb.shape[1], colorspace=3,
                                          encoded_image_string=encode_png(rgb))
        metadata = summary_pb2.SummaryMetadata(
            summary_description=description,
            plugin_data=summary_pb2.SummaryMetadata.PluginData(plugin_name="images"))
        self.counts["images"] += 1
        self._emit(step, [summary_pb2.Summary.Value(tag=tag, image=image, metadata=metadata)])

    def _string_tensor(self, text):
        from tensorboard.compat.proto import tensor_pb2, tensor_shape_pb2, types_pb2
        return tensor_pb2.TensorProto(dtype=types_pb2.DT_STRING, string_val=[text],
                                      tensor_shape=tensor_shape_pb2.TensorShapeProto())

    def text(self, tag, step, text):
        from tensorboard.plugins.text import metadata
        value = self._summary_pb2.Summary.Value(
            tag=tag, tensor=self._string_tensor(text.encode("utf-8")),
            metadata=metadata.create_summary_metadata(display_name=tag, description=""))
        self.counts["texts"] += 1
        self._emit(step, [value])

    def layout(self, layout):
        from tensorboard.plugins.custom_scalar import metadata
        value = self._summary_pb2.Summary.Value(
            tag=metadata.CONFIG_SUMMARY_TAG,
            tensor=self._string_tensor(layout.SerializeToString()),
            metadata=metadata.create_summary_metadata())
        self._emit(0, [value])

    def close(self):
        self._writer.close()


def _mean_sem(curves):
    """Per step of the union of the students' steps: (step, mean, sem, n)."""
    by_step = {}
    for steps, scores in curves.values():
        for step, score in zip(steps, scores):
            by_step.setdefault(step, []).append(score)
    rows = []
    for step in sorted(by_step):
        values = _np.asarray(by_step[step], dtype=_np.float64)
        sem = float(values.std(ddof=1) / math.sqrt(values.size)) if values.size > 1 else 0.0
        rows.append((step, float(values.mean()), sem, values.size))
    return rows


def _write_curves(events, curves, curve_prefix, student_prefix):
    for step, mean, sem, _ in _mean_sem(curves):
        events.scalars(step, [("%s/mean" % curve_prefix, mean),
                              ("%s/mean_plus_sem" % curve_prefix, mean + sem),
                              ("%s/mean_minus_sem" % curve_prefix, mean - sem)])
    # Each student's curve, all students of a step in one event.
    by_step = {}
    for student, (steps, scores) in sorted(curves.items()):
        for step, score in zip(steps, scores):
            by_step.setdefault(step, []).append(("%s/%d" % (student_prefix, student), score))
    for step in sorted(by_step):
        events.scalars(step, by_step[step])


def _write_final_scores(events, scores, step, scalar_prefix, histogram_tag):
    values = _np.asarray([scores[s] for s in sorted(scores)], dtype=_np.float64)
    std = float(values.std(ddof=1)) if values.size > 1 else 0.0
    events.scalars(step, [("%s/mean" % scalar_prefix, float(values.mean())),
                          ("%s/std" % scalar_prefix, std),
                          ("%s/sem" % scalar_prefix, std / math.sqrt(values.size)),
                          ("%s/n" % scalar_prefix, values.size)])
    events.histogram(histogram_tag, step, values)


def _image_description(samples, space, condition, student):
    low, high, names = space
    stride = int(samples["episode"][1] - samples["episode"][0]) if len(samples) > 1 else 1
    last = int(samples["episode"].max()) if len(samples) else 0
    return (
        "Tasks sampled by %s for test student %d (%d tasks%s). Horizontal: %s from %g (left) to "
        "%g; vertical: %s from %g (bottom) to %g. Colour: the episode, from 0 (purple) to %d "
        "(yellow), the bar below the plot. Markers: x uniform, filled square an ALP-GMM "
        "Gaussian, hollow square an IN niche."
        % (condition, student, len(samples),
           ", every %dth episode" % stride if stride > 1 else "", names[0], low[0], high[0],
           names[1], low[1], high[1], last))


def _find_cli(cli):
    """The `metaacl` program: cli, $METAACL_CLI, beside the package (the build folder, or an
    install prefix), or on PATH; None when none is found."""
    if cli:
        return str(cli)
    if os.environ.get("METAACL_CLI"):
        return os.environ["METAACL_CLI"]
    here = Path(__file__).resolve().parent
    for candidate in (here.parent.parent / "metaacl",                       # build/python/metaacl
                      here.parents[3] / "bin" / "metaacl" if len(here.parents) > 3 else None):
        if candidate is not None and candidate.is_file() and os.access(candidate, os.X_OK):
            return str(candidate)
    return shutil.which("metaacl")


def _history_json(cli, folder, condition, students):
    command = [cli, "history", str(folder), "--json", "--student", ",".join(map(str, students))]
    if condition is not None:
        command += ["--condition", condition]
    try:
        done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    except OSError as error:
        raise ExportError("%s: cannot run %s (%s)" % (folder, cli, error)) from error
    if done.returncode != 0:
        message = done.stderr.decode("utf-8", "replace").strip().splitlines()
        raise ExportError("%s: `metaacl history --json` failed: %s"
                          % (folder, message[-1] if message else "exit %d" % done.returncode))
    try:
        return json.loads(done.stdout)
    except ValueError as error:
        raise ExportError("%s: `metaacl history --json` printed no JSON (%s)"
                          % (folder, error)) from error


def _write_fits(events, trajectory, prefix):
    """One event per fit: its Gaussians' ALP (the last coordinate of their means)."""
    points = 0
    for fit in trajectory.get("fits", []):
        lps = [float(g["mean"][-1]) for g in fit.get("gaussians", []) if g.get("mean")]
        pairs = [("%s/gaussians" % prefix, len(lps)),
                 ("%s/reward_mean" % prefix, float(fit.get("reward_mean", 0.0)))]
        if lps:
            pairs += [("%s/max_lp" % prefix, max(lps)),
                      ("%s/mean_lp" % prefix, sum(lps) / len(lps))]
            pairs += [("%s/gaussian_%d" % (prefix, k), lp) for k, lp in enumerate(lps)]
        events.scalars(int(fit["episode"]), pairs)
        points += 1
    return points


def _layout(experiment, conditions, has_fits):
    from tensorboard.plugins.custom_scalar import layout_pb2
    margin = [layout_pb2.Chart(title=c, margin=layout_pb2.MarginChartContent(series=[
        layout_pb2.MarginChartContent.Series(value="curve/%s/mean" % c,
                                             lower="curve/%s/mean_minus_sem" % c,
                                             upper="curve/%s/mean_plus_sem" % c)]))
              for c in conditions if ("test", c) in experiment.curves]
    charts = [layout_pb2.Chart(title="every condition's mean", multiline=layout_pb2.
                               MultilineChartContent(tag=[r"^curve/.*/mean$"]))] + margin
    categories = [layout_pb2.Category(title="metaacl: learning curves (mean ± sem)", chart=charts)]
    if has_fits:
        categories.append(layout_pb2.Category(title="metaacl: ALP-GMM", chart=[
            layout_pb2.Chart(title="largest Gaussian ALP per fit, every classroom student",
                             multiline=layout_pb2.MultilineChartContent(
                                 tag=[r"^alp/classroom/[0-9]+/max_lp$"])),
            layout_pb2.Chart(title="Gaussians per fit, every classroom student",
                             multiline=layout_pb2.MultilineChartContent(
                                 tag=[r"^alp/classroom/[0-9]+/gaussians$"]))]))
    return layout_pb2.Layout(category=categories)


class _Progress:
    def __init__(self, quiet):
        self.quiet = quiet

    def __call__(self, message):
        if not self.quiet:
            print("metaacl.tensorboard: %s" % message, file=sys.stderr, flush=True)

    @staticmethod
    def warn(message):
        print("metaacl.tensorboard: warning: %s" % message, file=sys.stderr, flush=True)


_STAGING = ".metaacl-tensorboard-"


def _remove_stale_staging(parent, name):
    """Staging folders of exports whose process is gone (killed before its cleanup ran)."""
    for path in parent.glob(".%s%s*" % (name, _STAGING)):
        try:
            rest = path.name[len(name) + 1 + len(_STAGING):]
            if rest.startswith("old-"):
                rest = rest[len("old-"):]
            pid = int(rest.split("-")[0])
            os.kill(pid, 0)
        except ProcessLookupError:
            shutil.rmtree(path, ignore_errors=True)
        except (ValueError, PermissionError, OSError):
            pass


def _fsync_tree(root):
    for path in sorted(root.rglob("*")):
        if path.is_file():
            with open(path, "rb") as handle:
                os.fsync(handle.fileno())
    for folder in [root] + [p for p in root.rglob("*") if p.is_dir()]:
        descriptor = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(descriptor)
        finally:
            os.close(descriptor)


def write_experiment(dir, logdir, *, overwrite=False, fits=True, cli=None, quiet=True):
    """Exports the experiment folder `dir` (of `metaacl run`) as TensorBoard event files into
    the folder `logdir` (the module's docstring lists the tags). The event files are written into
    a temporary folder beside `logdir` and renamed into place when complete; an existing
    non-empty `logdir` is refused unless `overwrite=True`. `fits=False` skips the GMM fits;
    `cli`: the `metaacl` program that exports them (default: $METAACL_CLI, beside the package,
    or on PATH). `quiet=False` prints progress on stderr. Raises ExportError, naming the folder,
    when `dir` is missing, not an experiment or damaged (nothing is written then). Returns a
    dict: logdir, and the number of scalars, histograms, images, texts and GMM fits written."""
    progress = _Progress(quiet)
    logdir = Path(logdir)
    if logdir.exists() and not logdir.is_dir():
        raise ExportError("%s exists and is not a folder: give --logdir a folder" % logdir)
    if logdir.is_dir() and any(logdir.iterdir()) and not overwrite:
        raise ExportError("%s exists and is not empty: give a new folder, or --overwrite to "
                          "replace it" % logdir)
    experiment = _Experiment(dir)
    source = experiment.folder.resolve()
    if logdir.exists() and (source == logdir.resolve() or logdir.resolve() in source.parents):
        raise ExportError("%s holds the experiment %s: give --logdir another folder"
                          % (logdir, experiment.folder))
    progress("read %s (%d runs)" % (experiment.db, sum(len(r) for r in experiment.runs.values())))
    cli_path = None
    if fits and experiment.trajectory_ids:
        cli_path = _find_cli(cli)
        if cli_path is None:
            progress.warn("the GMM fits of %s are skipped: the metaacl program was not found "
                          "(give --cli or METAACL_CLI)" % experiment.folder)

    parent = logdir.absolute().parent
    parent.mkdir(parents=True, exist_ok=True)
    _remove_stale_staging(parent, logdir.name)
    staging = parent / (".%s%s%d-%s" % (logdir.name, _STAGING, os.getpid(), os.urandom(4).hex()))
    staging.mkdir()
    try:
        counts = _export(experiment, staging, cli_path, progress)
        _fsync_tree(staging)
        if logdir.exists():
            old = parent / (".%s%sold-%d-%s" % (logdir.name, _STAGING, os.getpid(),
                                               os.urandom(4).hex()))
            os.rename(logdir, old)
            try:
                os.rename(staging, logdir)
            except BaseException:
                os.rename(old, logdir)  # the previous LOGDIR back in place
                raise
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(staging, logdir)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    counts["logdir"] = str(logdir)
    progress("wrote %s: %d scalar points, %d histograms, %d images, %d GMM fits"
             % (logdir, counts["scalars"], counts["histograms"], counts["images"], counts["fits"]))
    return counts


def _export(experiment, staging, cli, progress):
    events = _Events(staging)
    try:
        conditions = experiment.conditions()
        events.text("experiment/config", 0,
                    "```\n%s\n```" % json.dumps(experiment.config, indent=2, sort_keys=True))
        # Learning curves and final scores.
        for condition in conditions:
            curves = experiment.curves.get(("test", condition), {})
            _write_curves(events, curves, "curve/%s" % condition, "student/%s" % condition)
            last = max((steps[-1] for steps, _ in curves.values() if steps), default=0)
            _write_final_scores(events, experiment.runs[("test", condition)], last,
                                "final_score/%s" % condition, "final_scores/%s" % condition)
        classroom = [key for key in experiment.runs if key[0] == "classroom"]
        for key in classroom:
            curves = experiment.curves.get(key, {})
            _write_curves(events, curves, "classroom/curve", "classroom/student")
            last = max((steps[-1] for steps, _ in curves.values() if steps), default=0)
            _write_final_scores(events, experiment.runs[key], last, "classroom/final_score",
                                "classroom/final_scores")
        progress("learning curves and final scores of %d conditions%s"
                 % (len(conditions), " and the classroom" if classroom else ""))
        # Task sampling pictures.
        for (phase, condition, student), samples in sorted(experiment.samples.items()):
            if not len(samples):
                continue
            space = experiment.task_space(samples)
            rgb = task_sampling_image(samples["x"], samples["y"], samples["episode"],
                                      samples["origin"], space[0], space[1])
            tag = ("task_sampling/%s" % condition if phase == "test"
                   else "%s/task_sampling/%s" % (phase, condition))
            if student != 0:
                tag += "/%d" % student
            legend = _image_description(samples, space, condition, student)
            step = int(samples["episode"].max())
            events.image(tag, step, rgb, legend)
            # TensorBoard's fast loader drops an image's description: the legend as text too.
            events.text(tag.replace("task_sampling", "task_sampling_legend", 1), step, legend)
        # The GMM fits of the stored trajectories.
        fit_count = 0
        if not experiment.trajectory_ids:
            progress("no GMM fits: %s keeps no trajectory (its H comes from another experiment, "
                     "or its classroom has not finished a run)" % experiment.db.name)
        if cli is not None:
            total = sum(len(ids) for ids in experiment.trajectory_ids.values())
            done = 0
            for condition, ids in sorted(experiment.trajectory_ids.items(),
                                         key=lambda item: (item[0] is not None, item[0] or "")):
                for start in range(0, len(ids), 8):
                    batch = ids[start:start + 8]
                    history = _history_json(cli, experiment.folder, condition, batch)
                    for trajectory in history.get("trajectories", []):
                        prefix = "alp/%s/%d" % ("classroom" if condition is None else condition,
                                                int(trajectory["student"]))
                        fit_count += _write_fits(events, trajectory, prefix)
                    done += len(batch)
                    progress("GMM fits: %d of %d students" % (done, total))
        events.layout(_layout(experiment, conditions, fit_count > 0))
    finally:
        events.close()
    counts = dict(events.counts)
    counts["fits"] = fit_count
    return counts


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python -m metaacl.tensorboard",
        description="Export an experiment folder of `metaacl run` as TensorBoard event files: "
                    "learning curves per condition (mean, mean ± sem) and per student, final "
                    "scores (scalars and histograms), task-sampling images, and the ALP of "
                    "ALP-GMM's Gaussians per fit. Then: tensorboard --logdir LOGDIR",
        epilog="LOGDIR is written complete or not at all (a temporary folder beside it, renamed "
               "into place).")
    parser.add_argument("dir", metavar="DIR", help="experiment folder (or its experiment.db)")
    parser.add_argument("--logdir", required=True, metavar="LOGDIR",
                        help="folder to write the event files into (new, or empty, or with "
                             "--overwrite)")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing LOGDIR")
    parser.add_argument("--no-fits", action="store_true",
                        help="skip the GMM fits (ALP per Gaussian) of the stored trajectories")
    parser.add_argument("--cli", metavar="PATH",
                        help="the metaacl program that exports the GMM fits (default: "
                             "$METAACL_CLI, beside the package, or on PATH)")
    parser.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = parser.parse_args(argv)
    try:
        write_experiment(args.dir, args.logdir, overwrite=args.overwrite, fits=not args.no_fits,
                         cli=args.cli, quiet=args.quiet)
    except ExportError as error:
        print("metaacl.tensorboard: error: %s" % error, file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("metaacl.tensorboard: interrupted; nothing was written to %s" % args.logdir,
              file=sys.stderr)
        return 130
    return 0


# ---------------------------------------------------------------------------------------------
# The Stable-Baselines3 callback.

_ORIGIN_NAMES = ("uniform", "alp_gmm", "niche")


def _resolve_teacher(source):
    """The metaacl teacher of `source`: a teacher, or a wrapper of metaacl.gym (anything with a
    `.teacher`, found through gymnasium wrappers and SB3 VecEnv wrappers)."""
    from . import _metaacl
    if isinstance(source, _metaacl.Teacher):
        return source
    teacher = getattr(source, "teacher", None)
    if teacher is None and hasattr(source, "get_wrapper_attr"):
        try:
            teacher = source.get_wrapper_attr("teacher")
        except AttributeError:
            teacher = None
    if isinstance(teacher, _metaacl.Teacher):
        return teacher
    raise TypeError("TeacherLogger needs a metaacl teacher (metaacl.teachers.*) or a wrapper of "
                    "metaacl.gym that has one (CurriculumWrapper, CurriculumVectorWrapper, "
                    "CurriculumVecEnv), not %r" % (source,))


def _teacher_logger_class():
    from collections import deque

    from stable_baselines3.common.callbacks import BaseCallback

    try:
        from .gym import RETURN_KEY, TASK_KEY
    except ImportError:  # pragma: no cover - gymnasium comes with stable_baselines3
        RETURN_KEY, TASK_KEY = "metaacl_return", "metaacl_task"

    class TeacherLogger(BaseCallback):
        """Logs a metaacl teacher into SB3's logger (`self.logger.record`, so into its
        TensorBoard output with `tensorboard_log=`), every `log_every` timesteps and at the end
        of training, then writes the logger out at `num_timesteps` (as SB3's EvalCallback does;
        `dump=False` leaves that to SB3's own schedule). Keys, under `prefix` ("teacher"):

        - `tasks_sampled`: the tasks the teacher gave so far; `episodes`: the episodes it heard;
        - `task_mean/<dimension name>`: the mean of the last `window` tasks it heard;
        - `origin/uniform`, `origin/alp_gmm`, `origin/niche`: the share of the last `window`
          tasks sampled from each origin;
        - `last_return`: the last episode return it heard (as given to `update`);
        - ALP-GMM, AGAIN and IN (teachers with GMM fits): `fits`, and of the last fit
          `gaussians`, `alp_mean`, `alp_max` (the Gaussians' mean ALP).

        `teacher_or_wrapper`: a teacher of metaacl.teachers, or a metaacl.gym wrapper (its
        `.teacher`). The episodes come from the `metaacl_return`/`metaacl_task` info keys the
        metaacl.gym wrappers add; when the env reports none, from the teacher's own record of
        its updates. Reading `fits` costs time in the number of fits (about 50 ms at 800)."""

        def __init__(self, teacher_or_wrapper, log_every=1000, *, window=100, dump=True,
                     prefix="teacher", verbose=0):
            super().__init__(verbose)
            if log_every is not None and int(log_every) < 1:
                raise ValueError("TeacherLogger: log_every must be >= 1 (timesteps), or None")
            if int(window) < 1:
                raise ValueError("TeacherLogger: window must be >= 1")
            self.teacher = _resolve_teacher(teacher_or_wrapper)
            self.log_every = None if log_every is None else int(log_every)
            self.window = int(window)
            self.dump = bool(dump)
            self.prefix = prefix
            space = self.teacher.task_space
            self._names = list(space.get("names") or
                               ["x%d" % i for i in range(len(space["low"]))])
            self._recent = deque(maxlen=self.window)   # (task, return) heard, from the infos
            self._heard = 0
            self._next_log = None

        def _init_callback(self):
            start = self.num_timesteps
            self._next_log = None if self.log_every is None else start + self.log_every

        def _on_step(self):
            for info in self.locals.get("infos") or ():
                if isinstance(info, dict) and RETURN_KEY in info:
                    self._heard += 1
                    task = info.get(TASK_KEY)
                    task = (_np.zeros(0) if task is None
                            else _np.asarray(task, dtype=_np.float64).ravel())
                    self._recent.append((task, float(info[RETURN_KEY])))
            if self._next_log is not None and self.num_timesteps >= self._next_log:
                self.record()
                if self.dump:
                    self.logger.dump(self.num_timesteps)
                while self._next_log <= self.num_timesteps:
                    self._next_log += self.log_every
            return True

        def _on_rollout_end(self):
            if self.log_every is None:
                self.record()

        def _on_training_end(self):
            self.record()
            if self.dump:
                self.logger.dump(self.num_timesteps)

        def _heard_from_teacher(self):
            """(recent tasks, returns, count) from the teacher's record of its updates."""
            updates = getattr(self.teacher, "_updates", None)
            if updates is None:
                return [], [], 0
            tasks, returns = updates()
            return list(tasks[-self.window:]), list(returns[-self.window:]), len(returns)

        def values(self):
            """The teacher's current values, {key: number} (what `record` logs)."""
            key = lambda name: "%s/%s" % (self.prefix, name)
            out = {}
            origins = _np.asarray(self.teacher.origins)
            out[key("tasks_sampled")] = int(origins.size)
            recent_origins = origins[-self.window:]
            if recent_origins.size:
                for code, name in enumerate(_ORIGIN_NAMES):
                    out[key("origin/%s" % name)] = float(_np.mean(recent_origins == code))
            if self._heard:
                tasks = [task for task, _ in self._recent if task.size == len(self._names)]
                returns, count = [r for _, r in self._recent], self._heard
            else:
                tasks, returns, count = self._heard_from_teacher()
            out[key("episodes")] = int(count)
            if tasks:
                means = _np.mean(_np.stack(tasks), axis=0)
                for name, mean in zip(self._names, means):
                    out[key("task_mean/%s" % name)] = float(mean)
            if returns:
                out[key("last_return")] = float(returns[-1])
            fits = self.teacher.fits
            if fits or self.teacher.name.split("-")[0] in ("alp", "again", "in"):
                out[key("fits")] = len(fits)
                alps = [float(a) for a in fits[-1]["mean_alps"]] if fits else []
                out[key("gaussians")] = len(alps)
                if alps:
                    out[key("alp_mean")] = float(_np.mean(alps))
                    out[key("alp_max")] = float(_np.max(alps))
            return out

        def record(self):
            """Records the teacher's values into the model's logger (written at its next
            dump)."""
            for name, value in self.values().items():
                self.logger.record(name, value)

    return TeacherLogger


def __getattr__(name):
    # TeacherLogger subclasses stable_baselines3's BaseCallback: built when first asked for.
    if name == "TeacherLogger":
        cls = _teacher_logger_class()
        globals()[name] = cls
        return cls
    raise AttributeError("module 'metaacl.tensorboard' has no attribute %r" % name)


if __name__ == "__main__":
    sys.exit(main())
