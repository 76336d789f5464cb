"""Scratch arrays on the stack of compiled functions.

``np.empty`` inside a compiled function allocates on the heap through numba's runtime: a
malloc, a free and two atomic reference-count operations per call, which
the hot kernels (the film's table look-up, the point-mass Jacobian) would pay at every
evaluation. :func:`stack_empty` instead reserves a fixed number of float64 in the stack frame
of the compiled function that calls it (LLVM ``alloca`` in its entry block) and views them as a
C-contiguous array without a memory owner, so no allocation and no reference counting happens.

Rules (the caller's responsibility, as for any stack memory): the size must be a compile-time
integer constant; the array must not outlive the function that created it (never return it or
store it in another array); its contents are undefined until written.
"""

from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


def _literal_shape(shape):
    """The shape (tuple of ints) of a literal integer or a tuple of literal integers, else None."""
    if isinstance(shape, types.IntegerLiteral):
        dims = (shape,)
    elif isinstance(shape, types.BaseTuple) and len(shape) > 0:
        dims = tuple(shape)
    else:
        return None
    if not all(isinstance(d, types.IntegerLiteral) and d.literal_value >= 1 for d in dims):
        return None
    return tuple(int(d.literal_value) for d in dims)


@intrinsic
def stack_empty(typingctx, shape):
    """``stack_empty(shape)``: a C-contiguous float64 array of the given shape (a literal integer
    or a tuple of literal integers, e.g. ``stack_empty((5, 3))``) in the calling function's stack
    frame, uninitialised, with no memory owner (no allocation, no reference counting). Valid
    until that function returns."""
    dims = _literal_shape(shape)
    if dims is None:
        return None
    size = 1
    for d in dims:
        size *= d
    array_type = types.Array(types.float64, len(dims), "C")

    def codegen(context, builder, signature, args):
        data = cgutils.alloca_once(builder, context.get_value_type(types.float64), size=size)
        array = context.make_array(array_type)(context, builder)
        strides, step = [], 8
        for d in reversed(dims):
            strides.insert(0, step)
            step *= d
        intp = lambda v: context.get_constant(types.intp, v)  # noqa: E731
        context.populate_array(
            array,
            data=data,
            shape=cgutils.pack_array(builder, [intp(d) for d in dims]),
            strides=cgutils.pack_array(builder, [intp(v) for v in strides]),
            itemsize=intp(8),
            meminfo=None,
        )
        return array._getvalue()

    return array_type(shape), codegen
