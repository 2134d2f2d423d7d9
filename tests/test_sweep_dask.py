"""A study on a real Dask LocalCluster of two worker processes: the same table as here, and
nothing listening beyond the loopback interface."""

from __future__ import annotations

import ipaddress
from urllib.parse import urlparse

import pandas as pd
import psutil
import pytest

from slungload.sweep import run
from slungload.sweep.cluster import LOOPBACK, dask_executor

SPEC = {"sweep": {"scenario": "hover", "runs": 3, "seed": 4},
        "factors": {"params.m_load": {"normal": [0.3, 0.02]},
                    "shaper.kind": {"values": ["none", "zv"]}}}


def _host(address: str) -> str:
    return urlparse(address).hostname


def test_local_cluster_gives_the_same_table_and_listens_on_loopback_only() -> None:
    here = run(SPEC, workers=1)
    with dask_executor(local_workers=2) as (executor, workers, client):
        assert workers == 2
        cluster = client.cluster
        assert _host(cluster.scheduler_address) == LOOPBACK
        assert _host(cluster.dashboard_link) == LOOPBACK
        info = client.scheduler_info()["workers"]
        assert len(info) == 2 and all(_host(a) == LOOPBACK for a in info)
        there = run(SPEC, executor=executor, workers=workers, chunk_size=2)
        me = psutil.Process()
        listening = [c.laddr for p in (me, *me.children(recursive=True))
                     for c in p.net_connections(kind="inet") if c.status == psutil.CONN_LISTEN]
        assert listening, "no listening socket found: the check would be empty"
        assert all(ipaddress.ip_address(a.ip).is_loopback for a in listening), listening
    pd.testing.assert_frame_equal(there, here, check_exact=True)


def test_bad_dask_arguments() -> None:
    with pytest.raises(ValueError, match="give one of"), dask_executor():
        pass
    with pytest.raises(ValueError, match="tcp://HOST:PORT"), dask_executor("localhost"):
        pass
    with pytest.raises(ValueError, match="dask-local = 0"), dask_executor(local_workers=0):
        pass
