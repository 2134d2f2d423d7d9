"""Arrays lent to the compiled loop without their reference counts, which cannot leave it.

Numba counts the references to every array: each binding of an array to a name (an
argument of a function, inlined or not; an array taken out of a tuple; a view) adds one
and its end takes one away, each an atomic operation on the array's memory record. Numba
removes the pairs it can prove redundant, but not across the branches of the closed loop
(the modes of the cable, the model and controller dispatch), where they cost more than
the model and the controller together (``docs/performance.md``).

:func:`borrowed` gives the same array (same data, shape and strides) with no memory record,
so that the counting becomes a test of a null pointer. The contract: a borrowed array must
not outlive its owner. It is kept by the type, not by a convention:

- A borrowed array has the type :class:`BorrowedArray` (an array type, so that every
  array operation applies), and so does every view of it.
- It cannot become a Python object, and so a compiled function (numba's dispatcher, whose
  entry from Python boxes what it returns) cannot return one: returning one, printing
  it, anything that would box it is refused when the function compiles, with a message
  that names :func:`borrowed`. That is where a view that outlived its owner would read
  freed memory.
- Within a function it is an array like any other, passed to what the function calls
  (inlined functions and numba's own array functions may give it back: they return
  their argument). What is left to the borrower, and kept by the engine's functions:
  borrow only arrays that outlive the call (its own arguments, which its caller holds).
  The compiled loop (:mod:`slungload.sim.loop`, :mod:`slungload.sim.lanes`) borrows only
  its arguments and returns numbers.
"""

from __future__ import annotations

from numba import types
from numba.core import cgutils, errors
from numba.core.datamodel.models import ArrayModel
from numba.extending import box, intrinsic, register_model

__all__ = ["borrowed"]  # (BorrowedArray is numba's type of its result, not an API)

_REFUSED = ("a borrowed array (slungload.sim.borrow.borrowed) cannot be returned by a "
            "compiled function nor become a Python object (it could outlive its owner); "
            "return a copy (arr.copy()) or a number instead")


class BorrowedArray(types.Array):
    """The type of an array lent by :func:`borrowed`: an array with no memory record.

    Parameters
    ----------
    dtype : numba type
        Element type.
    ndim : int
        Number of dimensions.
    layout : {"C", "F", "A"}
        Memory layout.
    readonly : bool
        Whether writes are refused.
    aligned : bool
        Whether the data are aligned.
    """

    def __init__(self, dtype: types.Type, ndim: int, layout: str, readonly: bool = False,
                 aligned: bool = True) -> None:
        kind = "readonly " if readonly else ""
        name = f"borrowed {kind}array({dtype}, {ndim}d, {layout})"
        super().__init__(dtype, ndim, layout, readonly=readonly, name=name, aligned=aligned)

    @classmethod
    def of(cls, ty: types.Array) -> BorrowedArray:
        """The borrowed type of the array type ``ty``."""
        return cls(ty.dtype, ty.ndim, ty.layout, readonly=not ty.mutable,
                   aligned=ty.aligned)

    def copy(self, dtype: types.Type | None = None, ndim: int | None = None,
             layout: str | None = None, readonly: bool | None = None) -> BorrowedArray:
        """The type of a view (another shape, layout or dtype): borrowed too."""
        return BorrowedArray.of(super().copy(dtype=dtype, ndim=ndim, layout=layout,
                                             readonly=readonly))

    def unify(self, typingctx: object, other: types.Type) -> types.Type | None:
        """A value that is borrowed on one branch is borrowed after it."""
        out = super().unify(typingctx, other)
        return BorrowedArray.of(out) if isinstance(out, types.Array) else out

    def can_convert_to(self, typingctx: object, other: types.Type) -> object:
        """Into another borrowed array type only: never into a plain (counted) array."""
        if isinstance(other, BorrowedArray):
            return super().can_convert_to(typingctx, other)
        return None


register_model(BorrowedArray)(ArrayModel)


@box(BorrowedArray)
def _box_borrowed(typ, val, c):
    raise errors.TypingError(_REFUSED)


def _strip(context, builder, ty, value):
    """The array value ``value`` of type ``ty`` with a null memory record."""
    ary = context.make_array(ty)(context, builder, value=value)
    ary.meminfo = cgutils.get_null_value(ary.meminfo.type)
    ary.parent = cgutils.get_null_value(ary.parent.type)
    return ary._getvalue()


@intrinsic
def borrowed(typingctx, obj):
    """The array, or each array of a tuple of arrays, lent without reference counting.

    Parameters
    ----------
    obj : ndarray or tuple of ndarray
        Arrays the caller keeps alive for as long as the result is used (see the module).

    Returns
    -------
    BorrowedArray or tuple of BorrowedArray
        The same arrays (same data, shape and strides), with no memory record.
    """
    if isinstance(obj, types.Array):
        out = BorrowedArray.of(obj)

        def codegen(context, builder, signature, args):
            return _strip(context, builder, obj, args[0])
        return out(obj), codegen
    if isinstance(obj, types.BaseTuple) and all(isinstance(t, types.Array) for t in obj):
        out_tuple = types.Tuple([BorrowedArray.of(t) for t in obj])

        def codegen_tuple(context, builder, signature, args):
            out = args[0]
            for i, ty in enumerate(obj):
                item = builder.extract_value(out, i)
                out = builder.insert_value(out, _strip(context, builder, ty, item), i)
            return out
        return out_tuple(obj), codegen_tuple
    return None
