"""Array views without reference counting, for the arrays the compiled loop hands to closed_loop.

Numba counts the references of every array it passes to a function it has not inlined: closed_loop, called
four times per RK4 step, took and dropped six references on entry and exit, and the loop around it seven,
about 60 atomic increments and decrements per step (counted with a debugger on NRT_incref/NRT_decref; the
port ratio of make bench measures what removing them saves). An array whose meminfo is NULL is not counted
(NRT_incref and NRT_decref return at once), so the loops pass ``borrowed`` views of arrays that stay alive
for the loop's whole run: they are arguments of the function that borrows them (a caller holds its arguments
until the call returns), never a local that numba may release after its last use.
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
