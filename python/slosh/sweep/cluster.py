"""Running a sweep's points on `dask.distributed`: a local cluster, or an existing scheduler.

Each point is one task; the scheduler places them, and reschedules the points of a worker
that dies (up to its `allowed-failures`). Dask is imported here only, when a sweep runs; it is the
`sweep` extra, and `require_distributed` says how to install it where it is missing.
"""

from __future__ import annotations

import importlib
import logging
import os
import uuid
from collections import Counter
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._version import DISTRIBUTION
from ..errors import ClusterError
from .plan import Point
from .point import PointSettings, run_point
from .progress import SweepProgress
from .store import point_dir

CONNECT_TIMEOUT_S = 30.0
"""How long to wait for a scheduler to answer, and for the workers asked for to join it."""
POLL_S = 1.0
"""Interval between refreshes of the progress display."""


def available_cores() -> int:
    """The cores this process may run on (its affinity mask where the system has one)."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


SCHEMES = ("tcp", "tls")
"""The scheduler transports slosh connects through (distributed's others need extra packages)."""
LOOPBACK = ("127.", "localhost", "[::1]", "::1")
"""Host names and prefixes of this machine's loopback: a plain tcp:// scheduler there is reached from
this machine only."""


INSTALL_SWEEP = f'pip install "{DISTRIBUTION}[sweep]"'
"""The command that installs Dask: the `sweep` extra, not a dependency, since only a sweep needs it."""


def require_distributed() -> None:
    """Raises ClusterError, with the command that installs it, where `dask.distributed` cannot be imported."""
    try:
        importlib.import_module("distributed")
    except ImportError as e:
        raise ClusterError(
            f"slosh sweep needs dask.distributed, which cannot be imported ({e}); install it with {INSTALL_SWEEP}"
        ) from None


@dataclass(frozen=True)
class Access:
    """How to reach a scheduler: TLS files for `distributed.security.Security` (all or none), or
    `insecure` to accept a plain tcp:// scheduler off this machine. Dask pickles its tasks, so
    anyone who reaches a plain scheduler runs code as the sweep's user."""

    tls_ca_file: str | None = None
    tls_cert: str | None = None
    tls_key: str | None = None
    insecure: bool = False

    def security(self) -> Any:
        """The `Security` of the TLS files, None without them."""
        files = (self.tls_ca_file, self.tls_cert, self.tls_key)
        if not any(files):
            return None
        if not all(files):
            raise ClusterError("--tls-ca-file, --tls-cert and --tls-key go together: give all three")
        from distributed.security import Security

        return Security(tls_ca_file=self.tls_ca_file, tls_client_cert=self.tls_cert, tls_client_key=self.tls_key,
                        require_encryption=True)  # fmt: skip


LOCAL_ACCESS = Access()
"""No TLS, and no plain scheduler off this machine."""


def refuse_exposed(scheduler: str, access: Access) -> None:
    """A plain tcp:// scheduler off the loopback is refused unless `access.insecure`."""
    scheme, _, rest = scheduler.partition("://") if "://" in scheduler else ("tcp", "", scheduler)
    host = rest.rsplit(":", 1)[0] if rest.count(":") == 1 or rest.startswith("[") else rest
    if scheme == "tcp" and not host.startswith(LOOPBACK) and not access.insecure:
        raise ClusterError(
            f"--scheduler {scheduler}: a plain tcp:// scheduler off this machine runs, unauthenticated, the "
            "pickled code of anyone who reaches it; give tls:// with --tls-ca-file, --tls-cert and --tls-key, "
            "or --insecure on a network only you use"
        )


@contextmanager
def connect(scheduler: str | None, workers: int | None, points: int, access: Access = LOCAL_ACCESS) -> Iterator[Any]:
    """A Dask client: of a new local cluster of `workers` single-task processes (default: one per
    core, no more than the points), or of the scheduler at `scheduler`, once `workers` (default 1)
    have joined it. Raises ClusterError if there is none to be had."""
    from distributed import Client, LocalCluster

    if scheduler is None:
        n = workers or max(1, min(available_cores(), points))
        # One task per worker process: the solver's own threads are the parallelism inside a point.
        cluster = LocalCluster(
            n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.ERROR
        )
        with cluster, Client(cluster) as client:
            yield client
        return
    scheme = scheduler.split("://", 1)[0] if "://" in scheduler else "tcp"
    if scheme not in SCHEMES:
        raise ClusterError(
            f"--scheduler {scheduler}: the {scheme}:// transport is not supported; give "
            + " or ".join(f"{s}://host:port" for s in SCHEMES)
        )
    refuse_exposed(scheduler, access)
    try:
        client = Client(scheduler, timeout=CONNECT_TIMEOUT_S, security=access.security())
    except (OSError, TimeoutError, ValueError, TypeError) as e:
        raise ClusterError(f"cannot reach the Dask scheduler at {scheduler} ({e})") from None
    with client:
        try:
            client.wait_for_workers(workers or 1, timeout=CONNECT_TIMEOUT_S)
        except TimeoutError:
            joined = len(client.scheduler_info(n_workers=-1)["workers"])
            raise ClusterError(
                f"the Dask scheduler at {scheduler} has {joined} workers after {CONNECT_TIMEOUT_S:g} s; "
                f"{workers or 1} are needed"
            ) from None
        yield client


def _write_probe(folder: str, name: str) -> str:
    """On a worker: write `name` into `folder`; the worker's address or the reason it cannot."""
    try:
        (Path(folder) / name).write_text("slosh sweep: can this worker write here?\n")
    except OSError as e:
        return f"cannot write there ({e.strerror or e})"
    return ""


def check_shared_folder(client: Any, out_dir: Path) -> None:
    """Every worker writes a file into `out_dir` (absolute) and the client reads each back: the
    points' outputs land where the sweep reads them. Raises ClusterError naming the workers that
    cannot."""
    names = {
        address: f".worker-check-{uuid.uuid4().hex[:12]}" for address in client.scheduler_info(n_workers=-1)["workers"]
    }
    failures = {}
    for address, name in names.items():
        reason = client.run(_write_probe, str(out_dir), name, workers=[address])[address]
        probe = out_dir / name
        if reason or not probe.is_file():
            failures[address] = reason or "wrote the file where this machine does not see it"
        probe.unlink(missing_ok=True)
    if failures:
        listed = "; ".join(f"{address}: {reason}" for address, reason in failures.items())
        raise ClusterError(
            f"the workers must share the sweep folder {out_dir} with this machine, and some do not ({listed}); "
            "give --out a folder on a file system they all mount at the same path"
        )


def threads_per_point(client: Any) -> int:
    """Solver threads for every point: on each host, its cores shared among the task slots of the
    workers there, and the least of these over the hosts. One number for all points keeps a
    point's result independent of the worker that ran it (the core is bitwise reproducible on a
    given thread count)."""
    workers = client.scheduler_info(n_workers=-1)["workers"]
    cores = client.run(available_cores)
    slots = Counter()
    for info in workers.values():
        slots[info["host"]] += info["nthreads"]
    return max(1, min(cores[address] // slots[info["host"]] for address, info in workers.items() if address in cores))


def run_points(
    client: Any, points: list[Point], out_dir: Path, settings: PointSettings, progress: SweepProgress, already: int
) -> dict[str, str]:
    """Run `points` (none of them finished yet), each into its run directory; returns the error of
    each point that failed, by id. `already` points of the sweep were finished before."""
    from distributed import wait

    # Keys unique to this sweep: a task of an earlier client may still be known to the scheduler.
    token = uuid.uuid4().hex[:8]
    futures = {
        client.submit(
            run_point, p.case, str(point_dir(out_dir, p.id)), p.id, p.parameters, settings,
            key=f"slosh-point-{p.id}-{token}", pure=False,
        ): p
        for p in points
    }  # fmt: skip
    keys = {f.key for f in futures}
    failures: dict[str, str] = {}
    pending, done = set(futures), 0
    try:
        while pending:
            try:
                finished, pending = wait(pending, timeout=POLL_S, return_when="FIRST_COMPLETED")
            except TimeoutError:
                finished = set()
            for future in finished:
                point = futures[future]
                if future.status == "finished":
                    done += 1
                else:
                    failures[point.id] = _failure(future)
                    progress.note(f"point {point.id} {point.parameters} failed: {failures[point.id]}")
            progress.update(already + done, _running(client, keys), len(failures))
    finally:
        client.cancel(list(pending))
    return failures


def _running(client: Any, keys: set[str]) -> int:
    """How many of the tasks `keys` are running: those a worker holds, at most its threads per worker
    (the scheduler hands a worker a few more than it runs at once)."""
    slots = client.nthreads()
    held = client.processing()
    return sum(min(slots.get(worker, 0), sum(key in keys for key in tasks)) for worker, tasks in held.items())


def _failure(future: Any) -> str:
    """Why a task did not finish: its exception, or that it was cancelled."""
    if future.status == "cancelled":
        return "cancelled by the scheduler"
    error = future.exception()
    return f"{type(error).__name__}: {error}"
