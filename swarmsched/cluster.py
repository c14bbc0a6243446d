"""The Dask client that sweeps, Monte Carlo runs and the fleet decomposition share.

:func:`dask_client` connects to an existing scheduler (``--scheduler tcp://host:8786``) or
starts an embedded ``LocalCluster`` whose workers ignore Ctrl-C (this process shuts them
down).  ``distributed`` is imported on first use: it is heavy, and most runs never need it.
"""
from __future__ import annotations

import contextlib
import logging
import signal
import threading
import warnings

from swarmsched.errors import InputError

__all__ = ["dask_client", "CONNECT_TIMEOUT_S"]

#: How long a client waits for an existing scheduler to answer [s].
CONNECT_TIMEOUT_S = 10


def _one_line(error: BaseException) -> str:
    return " ".join(f"{type(error).__name__}: {error}".split())


def _quiet_cluster(local_cluster, n_workers: int):
    """A LocalCluster whose worker processes ignore SIGINT: Ctrl-C stops this process only.

    An ignored signal stays ignored in the processes started meanwhile (and Python then
    installs no KeyboardInterrupt handler in them), so the workers do not each print a
    traceback; this process shuts them down.
    """
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if _main_thread() else None
    try:
        with warnings.catch_warnings():
            # the scheduler's metrics server takes another port when 8787 is taken (another
            # cluster on this machine): nothing for the user to act on
            warnings.filterwarnings("ignore", message="Port .* is already in use")
            return local_cluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                                 dashboard_address=None, silence_logs=logging.CRITICAL)
    finally:
        if previous is not None:
            signal.signal(signal.SIGINT, previous)


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


@contextlib.contextmanager
def dask_client(scheduler_address: str | None, workers: int | None):
    """A ``distributed.Client`` of an existing scheduler (``scheduler_address``, InputError
    if it does not answer) or of an embedded LocalCluster of ``workers`` processes
    (default 2, one thread each, no dashboard); closed (and the cluster shut) on exit."""
    from distributed import Client, LocalCluster

    cluster = None
    if scheduler_address:
        try:
            client = Client(scheduler_address, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError, ValueError) as error:
            raise InputError.one("--scheduler", "", scheduler_address,
                                 f"a reachable Dask scheduler address like tcp://host:8786 ({_one_line(error)})") from None
    else:
        cluster = _quiet_cluster(LocalCluster, workers or 2)
        client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


