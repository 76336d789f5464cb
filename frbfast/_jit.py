"""numba options shared by the compiled kernels.

FMA: the fastmath flags of the hot kernels, contraction of a * b + c into fused multiply-adds
only (each rounds once instead of twice; no reassociation, no finite-math assumptions, so results
stay deterministic). numba applies a function's flags to the code inlined into it: an
inline="always" callee's own flags do not survive, the caller's do. Measured on run-up states:
table_kernel.integrals_core 0.85x, the fused point-mass Jacobian 0.93x of the time without them.
"""

FMA = {"contract"}
