"""Arrays lent to the compiled loop without their reference counts.

Numba counts the references to every array: each binding of an array to a name (an
argument of a function, inlined or not; an array taken out of a tuple; a view) adds one
and its end takes one away, each an atomic operation on the array's memory record. Numba
removes the pairs it can prove redundant, but not across the branches of the closed loop
(the modes of the cable, the model and controller dispatch): measured with ``perf`` on the
40 s MBA circle, some 120 such pairs ran per control period and took about 60 % of the
flight's time, more than the model and the controller together.

:func:`borrowed` gives the same array (same data, shape and strides) with no memory record,
so that the counting becomes a test of a null pointer. The contract: a borrowed array must
not outlive its owner. The compiled loop borrows only its own arguments, which its caller
holds for the whole call, and never stores a borrowed array anywhere that outlives the
call. Views of a borrowed array are borrowed too.
"""

from __future__ import annotations

from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["borrowed"]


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
    ndarray or tuple of ndarray
        The same arrays (same type, data, shape and strides), with no memory record.
    """
    if isinstance(obj, types.Array):
        def codegen(context, builder, signature, args):
            return _strip(context, builder, obj, args[0])
        return obj(obj), codegen
    if isinstance(obj, types.BaseTuple) and all(isinstance(t, types.Array) for t in obj):
        def codegen_tuple(context, builder, signature, args):
            out = args[0]
            for i, ty in enumerate(obj):
                item = builder.extract_value(out, i)
                out = builder.insert_value(out, _strip(context, builder, ty, item), i)
            return out
        return obj(obj), codegen_tuple
    return None
