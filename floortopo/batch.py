"""Many plans at once: one map per plan into a folder, resumable, a failed plan recorded and skipped.

``map_plans(inputs, out)`` maps every plan of ``inputs`` (files, folders, globs) into ``out``, one
``<name>.json`` per plan (``<name>_overlay.png`` too with ``overlay=True``), names mirroring the
inputs' relative paths. A plan whose map is newer than its image (and than the config file, when
the config is one) and was made with the same configuration is skipped, so a second run only maps
what is new; ``force=True`` redoes all. ``OUT/summary.csv`` lists every plan with its status
(mapped, skipped, failed), room and door counts, the codes of its map's warnings (see
:func:`~floortopo.graph.plausibility.map_warnings`), seconds and error. Outputs are written atomically.

Engines: ``local`` (a process pool; the default) and ``dask`` (a ``dask.distributed`` cluster, or a
``LocalCluster`` when no scheduler address is given; ``pip install -e ".[dask]"``). Each worker maps
one plan at a time with one thread, so the maps are the same whichever engine runs them.
"""

from __future__ import annotations

import csv
import glob
import hashlib
import io
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from .errors import ConfigError, MissingDependencyError

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".gif", ".webp", ".pgm", ".ppm")
ENGINES = ("local", "dask")
STAMP = ".floortopo-batch.json"  # the configuration the maps in OUT were made with


@dataclass(frozen=True)
class Job:
    image: str
    name: str  # output name, relative to OUT, without suffix


def find_plans(inputs) -> list[Job]:
    """Every plan image named by ``inputs`` (files, folders searched recursively, glob patterns),
    each with its output name: its path under the folder given, or its file name."""
    jobs, seen = [], set()
    for item in inputs:
        item = str(item)
        if any(c in item for c in "*?[") and not Path(item).exists():
            matches = sorted(glob.glob(item, recursive=True))
            if not matches:
                raise ConfigError(f"{item}: the pattern matches no file")
            found = [(Path(m), Path(m).stem) for m in matches if Path(m).is_file()]
        elif Path(item).is_dir():
            root = Path(item)
            found = [(p, str(p.relative_to(root).with_suffix(""))) for p in sorted(root.rglob("*"))
                     if p.is_file() and p.suffix.lower() in IMAGE_SUFFIXES]
        elif Path(item).is_file():
            found = [(Path(item), Path(item).stem)]
        else:
            raise ConfigError(f"{item}: no such file, folder or pattern")
        for path, name in found:
            key = str(path.resolve())
            if key not in seen:
                seen.add(key)
                jobs.append(Job(str(path), name))
    names = [j.name for j in jobs]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ConfigError(f"two plans would write the same map {twice[0]!r}.json; give their folder instead of "
                          "the files, so names keep their paths")
    return jobs


def config_fingerprint(config, overlay: bool) -> str:
    """A short hash of everything that changes a map: the configuration and whether overlays are made."""
    from dataclasses import asdict

    doc = json.dumps({"config": asdict(config), "overlay": overlay}, sort_keys=True, default=str)
    return hashlib.sha1(doc.encode()).hexdigest()[:16]


_PIPELINES = {}  # one pipeline per worker process and configuration


def map_one(job: Job, out: str, config, overlay: bool) -> dict:
    """Map one plan into ``out``; never raises for a bad plan: the error is in the returned row."""
    from .imageio import save_png
    from .pipeline import Pipeline

    t0 = time.perf_counter()
    row = {"plan": job.image, "status": "failed", "rooms": "", "doors": "", "warnings": "", "seconds": "", "error": ""}
    try:
        key = repr(config)
        if key not in _PIPELINES:
            _PIPELINES[key] = Pipeline(config)
        result = _PIPELINES[key].run(job.image)
        target = Path(out) / f"{job.name}.json"
        picture = result.overlay() if overlay else None  # computed before anything is written
        result.save(target)
        if picture is not None:
            save_png(Path(out) / f"{job.name}_overlay.png", picture)
        row.update(status="mapped", rooms=len(result.map.nodes_of("room")), doors=len(result.map.nodes_of("door")),
                   warnings=" ".join(w["code"] for w in result.warnings))
    except Exception as exc:  # noqa: BLE001 -- one bad plan, whatever broke, must not end the batch
        row["error"] = f"{type(exc).__name__}: {exc}"
    row["seconds"] = round(time.perf_counter() - t0, 2)
    row["peak_mib"] = _peak_mib()  # the worker's peak so far (returned, not in summary.csv)
    return row


def _peak_mib() -> float:
    import resource
    import sys

    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB on Linux, bytes on macOS
    return round(peak / (1024 * 1024 if sys.platform == "darwin" else 1024), 1)


def _single_thread() -> None:
    """Worker set-up: one thread each for torch and onnxruntime, so workers do not fight over cores.
    (Not OpenCV: cv2.setNumThreads in a forked pool worker deadlocks once the parent has used cv2.)"""
    os.environ["OMP_NUM_THREADS"] = "1"
    try:
        import torch

        torch.set_num_threads(1)
    except ImportError:
        pass


def _up_to_date(job: Job, out: Path, config_file: Path | None, overlay: bool) -> bool:
    target = out / f"{job.name}.json"
    if not target.is_file():
        return False
    made = target.stat().st_mtime
    if overlay and not (out / f"{job.name}_overlay.png").is_file():
        return False
    newer_than = [Path(job.image).stat().st_mtime] + ([config_file.stat().st_mtime] if config_file else [])
    return all(made > t for t in newer_than)


def map_plans(inputs, out, *, config=None, overrides: dict | None = None, workers: int = 1, engine: str = "local",
              scheduler: str | None = None, overlay: bool = False, force: bool = False,
              progress: bool = True) -> list[dict]:
    """Map every plan of ``inputs`` into ``out``; returns the summary rows (also in OUT/summary.csv).

    ``config`` is what :func:`~floortopo.config.load_config` takes (a config file's time counts
    towards what is up to date); ``overrides`` replace its fields (``{"segmenter": "unet"}``)."""
    from .config import load_config
    from .imageio import write_atomic

    if engine not in ENGINES:
        raise ConfigError(f"The 'engine' parameter of map_plans must be one of {list(ENGINES)}. Got {engine!r} instead.")
    if not isinstance(workers, int) or workers < 1:
        raise ConfigError(f"workers must be a positive integer, got {workers!r}")
    cfg = load_config(config).with_overrides(**(overrides or {}))
    config_file = Path(config) if isinstance(config, (str, Path)) and Path(config).is_file() else None
    jobs = find_plans(inputs)
    if not jobs:
        raise ConfigError("no plan images found in the inputs")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stamp = {"fingerprint": config_fingerprint(cfg, overlay)}
    stamp_path = out / STAMP
    same_config = stamp_path.is_file() and json.loads(stamp_path.read_text() or "{}") == stamp
    rows, todo = {}, []
    for job in jobs:
        if not force and same_config and _up_to_date(job, out, config_file, overlay):
            rows[job.image] = {"plan": job.image, "status": "skipped", "rooms": "", "doors": "", "warnings": "",
                               "seconds": 0, "error": "", "peak_mib": 0.0}
        else:
            todo.append(job)
    write_atomic(stamp_path, json.dumps(stamp).encode())
    run = _run_local if engine == "local" else _run_dask
    for row in run(todo, str(out), cfg, overlay, workers, scheduler, progress):
        rows[row["plan"]] = row
    ordered = [rows[j.image] for j in jobs]
    _write_summary(out / "summary.csv", ordered)
    return ordered


def _bar(total: int, progress: bool):
    from tqdm import tqdm

    return tqdm(total=total, unit="plan", desc="mapping", disable=not progress or total == 0)


def _run_local(todo, out, cfg, overlay, workers, scheduler, progress):
    if scheduler:
        raise ConfigError("--scheduler applies to the dask engine")
    with _bar(len(todo), progress) as bar:
        if workers == 1 or len(todo) <= 1:  # in this process, with all its cores
            for job in todo:
                yield map_one(job, out, cfg, overlay)
                bar.update()
            return
        from concurrent.futures import ProcessPoolExecutor, as_completed

        with ProcessPoolExecutor(max_workers=workers, initializer=_single_thread) as pool:
            futures = [pool.submit(map_one, job, out, cfg, overlay) for job in todo]
            for fut in as_completed(futures):
                yield fut.result()
                bar.update()


def _run_dask(todo, out, cfg, overlay, workers, scheduler, progress):
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise MissingDependencyError("dask[distributed]", "the dask batch engine", 'pip install -e ".[dask]"') from None
    cluster = None if scheduler else LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                                  dashboard_address=None)
    client = Client(scheduler or cluster)
    try:
        client.run(_single_thread)
        futures = [client.submit(map_one, job, out, cfg, overlay, pure=False) for job in todo]
        with _bar(len(todo), progress) as bar:
            for fut in as_completed(futures):
                yield fut.result()
                bar.update()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _write_summary(path: Path, rows: list) -> None:
    from .imageio import write_atomic

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=["plan", "status", "rooms", "doors", "warnings", "seconds", "error"],
                            extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    write_atomic(path, buf.getvalue().encode("utf-8"))
