"""A Dask cluster to fly a study on: one started here on the loopback, or one that exists.

:func:`dask_executor` gives a :class:`concurrent.futures.Executor` (Dask's
``client.get_executor()``) for :func:`slungload.sweep.run`, and the number of workers
behind it:

- ``local_workers=N`` starts a ``LocalCluster`` of ``N`` worker processes, one thread each,
  whose scheduler, workers and dashboard listen on 127.0.0.1 only: nothing is opened to
  the network;
- ``scheduler="tcp://HOST:PORT"`` connects to a cluster that is already running (the
  user's explicit choice to use the network). For a cluster across machines use Dask's TLS:
  pass ``security=distributed.security.Security(tls_ca_file=..., tls_client_cert=...,
  tls_client_key=..., require_encryption=True)`` and a ``tls://`` address.

The workers need slungload installed (the same version), and Dask is the ``dask`` extra:
``pip install "slungload[dask]"``.
"""

from __future__ import annotations

from collections.abc import Iterator
from concurrent.futures import Executor
from contextlib import contextmanager
from typing import Any

from slungload import validation as check

__all__ = ["dask_executor", "LOOPBACK"]

#: The only interface a local cluster listens on.
LOOPBACK = "127.0.0.1"


def _distributed() -> Any:
    return check.require("dask.distributed", "dask", "running a study on Dask")


@contextmanager
def dask_executor(scheduler: str | None = None, local_workers: int | None = None,
                  security: Any = None) -> Iterator[tuple[Executor, int, Any]]:
    """An executor on a Dask cluster, closed (and a local cluster stopped) on exit.

    Parameters
    ----------
    scheduler : str, optional
        The address of a running scheduler (``tcp://HOST:PORT``, ``tls://HOST:PORT``).
    local_workers : int, optional
        Start a loopback ``LocalCluster`` of this many worker processes (>= 1) instead.
    security : distributed.security.Security, optional
        TLS settings for ``scheduler`` (see the module).

    Yields
    ------
    executor : concurrent.futures.Executor
        Dask's ``client.get_executor()``.
    workers : int
        Workers in the cluster when it was joined (at least 1).
    client : distributed.Client
        The client (its ``cluster`` is the local one, if started).

    Raises
    ------
    ValueError
        If neither or both of ``scheduler`` and ``local_workers`` are given.
    """
    if (scheduler is None) == (local_workers is None):
        raise ValueError("give one of scheduler (an address) or local_workers (a number)")
    dd = _distributed()
    cluster = None
    if local_workers is not None:
        n = check.integer("dask-local", local_workers, 1)
        cluster = dd.LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                  host=LOOPBACK, dashboard_address=f"{LOOPBACK}:0",
                                  scheduler_port=0, silence_logs=40)
        address: Any = cluster
    else:
        if not isinstance(scheduler, str) or "://" not in scheduler:
            raise ValueError(f"scheduler = {check.show(scheduler, 80)}: must be an address "
                             "such as tcp://HOST:PORT")
        address = scheduler
    try:
        try:
            client = dd.Client(address, security=security, timeout=30)
        except OSError as exc:
            raise ValueError(f"scheduler {check.show(scheduler, 80)}: cannot connect "
                             f"({exc})") from None
        try:
            workers = len(client.scheduler_info().get("workers", {})) or 1
            yield client.get_executor(), workers, client
        finally:
            client.close()
    finally:
        if cluster is not None:
            cluster.close()
