"""The memory pool for the arrays a flight returns (slungload.buffers).

Reused memory must never be memory someone still holds: an array, a view of it, a buffer
export or a result. What the pool remembers stays bounded. A flight's record comes from
it, and its reference too when the trajectory fills a packed block in place.
"""

from __future__ import annotations

import dataclasses
import threading

import numpy as np
import pytest

import slungload as sl
from slungload import buffers
from slungload.trajectories import Circle
from slungload.trajectories.base import REF_WIDTH, Reference

N = 100_000  # 800 kB of float64, above MIN_BYTES


def _address(a: np.ndarray) -> int:
    return a.__array_interface__["data"][0]


@pytest.fixture(autouse=True)
def _fresh_pool():
    buffers.forget()
    yield
    buffers.forget()


def test_the_memory_of_a_dropped_array_is_given_again_for_the_same_size():
    a = buffers.empty(N)
    where = _address(a)
    del a
    b = buffers.empty((N // 4, 4))  # another shape, the same bytes
    assert _address(b) == where
    assert b.shape == (N // 4, 4) and b.dtype == np.float64
    assert b.flags.c_contiguous and b.flags.writeable and b.flags.aligned
    c = buffers.empty(2 * N, np.int32)  # another type, the same bytes
    assert _address(c) != where  # b still holds it
    del b
    assert _address(buffers.empty(N)) == where


_HOLDERS = {  # a way to keep referring to an array, and how to read its first number
    "view": (lambda a: a.view(np.int64), lambda k: k.view(np.float64)[0]),
    "memoryview": (memoryview, lambda k: np.frombuffer(k, dtype=np.float64)[0]),
    "slice": (lambda a: a[:10], lambda k: k[0]),
}


@pytest.mark.parametrize("hold", sorted(_HOLDERS))
def test_memory_still_referred_to_is_never_given_again(hold):
    keep_of, first_of = _HOLDERS[hold]
    a = buffers.empty(N)
    a[:] = 7.0
    where = _address(a)
    keep = keep_of(a)
    del a
    b = buffers.empty(N)
    assert _address(b) != where
    b[:] = -1.0
    assert first_of(keep) == 7.0  # what is held is untouched
    del keep
    assert _address(buffers.empty(N)) == where


def test_small_arrays_are_plain_numpy():
    a = buffers.empty(10)
    assert a.base is None and buffers.held_bytes() == 0


def test_what_the_pool_keeps_is_bounded(monkeypatch):
    monkeypatch.setattr(buffers, "POOL_BYTES", 4 * 2**20)
    alive = [buffers.empty(2**20 // 8) for _ in range(20)]  # 20 blocks of 1 MiB, all held
    assert buffers.held_bytes() == 0  # blocks in use are their holders' alone
    for i, a in enumerate(alive):
        a[:] = float(i)
    assert all((a == float(i)).all() for i, a in enumerate(alive))
    del alive, a  # all given back: the pool keeps four, the others are freed
    assert buffers.held_bytes() == buffers.POOL_BYTES
    again = [buffers.empty(2**20 // 8) for _ in range(4)]
    assert buffers.held_bytes() == 0 and len({_address(x) for x in again}) == 4


def test_object_arrays_are_numpys_own_and_every_array_is_writable():
    a = buffers.empty(N, object)  # numpy's own: the pool holds numbers only
    assert a.base is None and a[0] is None
    b = buffers.empty(N)
    assert b.flags.writeable and b.flags.c_contiguous and b.flags.aligned


def test_memory_held_only_through_a_reference_cycle_is_not_given_again():
    import gc

    class Holder:
        pass

    h = Holder()
    h.me, h.array = h, buffers.empty(N)  # a cycle: only the garbage collector frees it
    h.array[:] = 5.0
    where = _address(h.array)
    del h
    gc.disable()
    try:
        b = buffers.empty(N)
        assert _address(b) != where  # the cycle may still be read by a finalizer
    finally:
        gc.enable()
    gc.collect()  # the cycle is freed: its block is given back, and so is b's
    del b
    c, d = buffers.empty(N), buffers.empty(N)
    assert where in {_address(c), _address(d)}


def test_threads_never_share_a_block():
    errors = []

    def work(value: float) -> None:
        for _ in range(200):
            a = buffers.empty(N)
            a[:] = value
            if not (a == value).all():
                errors.append(value)
            del a

    threads = [threading.Thread(target=work, args=(float(i),)) for i in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors


def test_packed_into_out_is_packed_and_checks_out():
    t = np.linspace(-1.0, 45.0, 777)
    ref = Circle().evaluate(t)
    want = np.column_stack([ref.pos, ref.vel, ref.acc, ref.yaw, ref.yaw_rate, ref.yaw_acc])
    assert np.array_equal(ref.packed(), want)
    out = np.full((t.size, REF_WIDTH), np.nan)
    assert ref.packed(out=out) is out and np.array_equal(out, want)
    with pytest.raises(ValueError, match=r"^out: expected a float64 array of shape \(777, 12\)"):
        ref.packed(out=np.empty((t.size, 11)))


def test_packed_refuses_arrays_of_the_wrong_shape():
    t = np.linspace(0.0, 1.0, 5)
    ref = Circle().evaluate(t)
    bad = dataclasses.replace(ref, yaw=np.zeros(1))
    with pytest.raises(ValueError, match=r"^reference: yaw has shape \(1,\), expected \(5,\)"):
        bad.packed()
    with pytest.raises(ValueError, match=r"^reference: pos has shape \(3,\), expected \(5, 3\)"):
        dataclasses.replace(ref, pos=np.zeros(3)).packed()


def test_a_block_is_flown_only_while_the_arrays_are_its_columns():
    t = np.arange(1000) * 1e-3
    ref = Circle().evaluate(t)
    assert ref.packed_view() is ref.block
    moved = dataclasses.replace(ref, pos=ref.pos + 1.0)  # replace() drops the block
    assert moved.block is None and moved.packed_view() is None
    swapped = Reference.from_packed(t, ref.block)  # the same columns, no block: packed
    assert swapped.packed_view() is None
    object.__setattr__(swapped, "block", ref.block)
    assert swapped.packed_view() is ref.block
    wrong = Reference(t=t, pos=ref.vel, vel=ref.pos, acc=ref.acc, yaw=ref.yaw,
                      yaw_rate=ref.yaw_rate, yaw_acc=ref.yaw_acc)
    object.__setattr__(wrong, "block", ref.block)  # a block whose columns are not these
    assert wrong.packed_view() is None
    short = Reference.from_packed(t[:10], ref.block[:10])
    object.__setattr__(short, "block", ref.block)  # of another length
    assert short.packed_view() is None


def test_a_circle_fills_its_packed_block_in_place():
    t = np.arange(40_001) * 1e-3
    ref = Circle().evaluate(t)
    assert isinstance(ref, Reference) and ref.block is not None
    for name, col in (("pos", 0), ("vel", 3), ("acc", 6)):
        assert np.shares_memory(getattr(ref, name), ref.block)
        assert np.array_equal(getattr(ref, name), ref.block[:, col:col + 3])
    assert np.array_equal(ref.packed(), ref.block)
    assert not np.shares_memory(ref.packed(), ref.block)  # packed() still copies


def test_results_kept_alive_never_share_memory_and_dropped_ones_are_reused():
    p = sl.Params.sadr2014()
    first = sl.simulate(p, [p.hover_thrust, 0.0, 0.0, 0.0], Circle(), 20.0)
    second = sl.simulate(p, [p.hover_thrust, 0.0, 0.0, 0.0], Circle(), 20.0)
    for name in ("t", "state", "U_cmd", "U", "tension", "reference", "load"):
        a, b = getattr(first, name), getattr(second, name)
        assert not np.shares_memory(a, b), name
        assert np.array_equal(a, b), name  # the same flight, twice
    where = _address(first.state)
    state = first.state.copy()
    del first
    third = sl.simulate(p, [p.hover_thrust, 0.0, 0.0, 0.0], Circle(), 20.0)
    assert _address(third.state) == where  # the dropped result's memory, given again
    assert np.array_equal(third.state, state)


def test_runs_flown_as_lanes_share_no_memory_with_each_other():
    from slungload.scenario import run_scenarios
    from slungload.sim.lanes import MIN_LANES

    calls = [dict(scenario="circle", duration=3.0, params=sl.Params.sadr2014(m_load=m))
             for m in np.linspace(0.2, 0.4, MIN_LANES)]
    got = [res for _, res in sorted(run_scenarios(calls), key=lambda x: x[0])]
    for a, b in zip(got, got[1:], strict=False):
        for name in ("t", "state", "reference", "load"):
            assert not np.shares_memory(getattr(a, name), getattr(b, name)), name
    assert all(np.array_equal(g.reference, got[0].reference) for g in got)
    alone = sl.run_scenario(**calls[-1])
    assert np.array_equal(got[-1].state, alone.state)
