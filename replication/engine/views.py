"""Arrays without reference counting, for the arrays the compiled loops hand to the closed loop.

Numba counts the references of every array it passes to a function it has not inlined, and of the arrays the
inlined functions receive: closed_loop, called four times per RK4 step, took and dropped six references on
entry and exit, and the loop around it seven, about 60 atomic increments and decrements per step (counted
with a debugger on NRT_incref/NRT_decref). An array whose meminfo is NULL is not counted (NRT_incref and
NRT_decref return at once), and a data pointer has no count at all: the loops work on ``borrowed`` views and
call the closed loop's right-hand side with data pointers (``pointer``). Both are only for arrays that stay alive while
they are used: arguments of the function that borrows them (a caller holds its arguments until the call
returns), never a local that numba may release after its last use. The results are bit-identical to those
of counted arrays.
"""

from __future__ import annotations

from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def borrowed(typingctx, arr):
    """The same array (data, shape, strides, type) with no meminfo: not reference counted, not owned.
    Only for an array its borrower does not outlive."""

    def codegen(context, builder, signature, args):
        src = context.make_array(signature.args[0])(context, builder, args[0])
        view = context.make_array(signature.return_type)(context, builder)
        for field in ("parent", "nitems", "itemsize", "data", "shape", "strides"):
            setattr(view, field, getattr(src, field))
        view.meminfo = cgutils.get_null_value(view.meminfo.type)
        return view._getvalue()

    return arr(arr), codegen


@intrinsic
def pointer(typingctx, arr):
    """The data pointer of a C-contiguous array, for a function that only indexes it (x[i], x[i] = v): a
    pointer argument has no reference count to take or drop at all.  Only while the array is alive.

    A pointer has no strides: p[i] is the i-th element of the memory from the array's first element on,
    which is the array's i-th element only if the array is contiguous.  So only arrays numba knows to be
    C-contiguous (layout "C") are accepted, at compile time; a column or a strided slice (layout "A")
    would read its neighbours' data, and is refused."""
    from numba.core import types
    from numba.core.errors import TypingError

    if not isinstance(arr, types.Array) or arr.layout != "C":
        raise TypingError(
            f"pointer() needs a C-contiguous array, got {arr} (a strided view has no data pointer to index: "
            "pass np.ascontiguousarray(...) or the array itself)"
        )

    def codegen(context, builder, signature, args):
        return context.make_array(signature.args[0])(context, builder, args[0]).data

    return types.CPointer(arr.dtype)(arr), codegen
