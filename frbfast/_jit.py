"""numba options shared by the compiled kernels.

FMA: the fastmath flags of the hot kernels, contraction of a * b + c into fused multiply-adds
only (each rounds once instead of twice; no reassociation, no finite-math assumptions). Measured on
run-up states: table_kernel.integrals_core 0.85x, the fused point-mass Jacobian 0.93x of the time
without them.

Every compiled function of the package states its fastmath flags (FMA or False), because numba
lets a function that states none inherit them from whichever caller compiles it first: the exact
solver compiled first from the table kernel would run with FMA, compiled first from Python without,
and results would depend on the order of compilation (tests/test_runup.py checks that every
dispatcher states them). An inline="always" callee runs with its caller's flags (its own are
not used): the tricubic contractions inside integrals_core get FMA, the closed forms called from
it (not inlined) do not. The dense LU (integrate.common) is compiled without: with FMA, the
rtol 1e-9 settling run of tests/test_equilibrium.py (exact films, literal thesis) crept near its
equilibrium (59,290 steps and 7,894 Newton failures to t = 4 s instead of 1,074 and 2).
"""

FMA = {"contract"}
