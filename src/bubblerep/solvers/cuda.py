"""GPU backend: one CUDA thread per trajectory, running the same integrator source as the CPU.

Needs the ``numba-cuda`` package (``pip install 'bubblerep[gpu]'``) and a GPU,
or the CUDA simulator (``NUMBA_ENABLE_CUDASIM=1``, read when numba is first
imported), with which the tests check indexing and results on the CPU.
"""

from __future__ import annotations

import functools

import numpy as np
from numba import float64

try:  # module level: the simulator swaps this global inside kernels
    from numba import cuda
except ImportError:  # numba without a CUDA target
    cuda = None

from ..physics.model import NCOEF
from .core import integrate_one

THREADS_PER_BLOCK = 64  # float64 RK state in registers: small blocks keep occupancy up


def cuda_available() -> bool:
    """Whether a CUDA GPU (or the simulator) can run the kernel.

    Returns:
        True with numba-cuda and a device (or ``NUMBA_ENABLE_CUDASIM=1``).
    """
    return cuda is not None and bool(cuda.is_available())


@functools.cache
def _kernel():
    integrate_one_device = cuda.jit(device=True)(integrate_one)

    @cuda.jit
    def integrate_rows_kernel(y0, tau0, h0, coef, n_cycles, n_record, atol, rtol, h_min, h_max, method,
                              step_budget, y_out, tau_out, h_out, accepted_out, rejected_out, status_out,
                              x_mean, r_min, r_max):
        i = cuda.grid(1)
        if i < y0.shape[0]:
            # a local copy: rows of device arrays cannot be passed on (and registers are faster)
            c = cuda.local.array(NCOEF, float64)
            for j in range(NCOEF):
                c[j] = coef[i, j]
            out = (y_out, tau_out, h_out, accepted_out, rejected_out, status_out, x_mean, r_min, r_max)
            integrate_one_device(i, y0, tau0, h0, c, n_cycles, n_record, (atol, rtol, h_min, h_max, method),
                                 step_budget, out)

    return integrate_rows_kernel


def run_rows_cuda(y0, tau0, h0, coef, n_cycles, n_record, settings, step_budget, outputs) -> None:
    """:func:`bubblerep.solvers.core.integrate_rows_parallel` on the GPU: one thread per row.

    Args:
        y0, tau0, h0, coef: per-row initial states, times (cycles), step proposals (cycles), coefficients.
        n_cycles, n_record: cycles to integrate and to record.
        settings: ``(atol, rtol, h_min, h_max, method)``.
        step_budget: (n,) steps allowed per row.
        outputs: the host output arrays, overwritten with the device's results.

    Raises:
        RuntimeError: no CUDA device (nor the simulator).
    """
    if not cuda_available():
        raise RuntimeError("backend 'cuda' needs a CUDA GPU and the numba-cuda package "
                           "(pip install 'bubblerep[gpu]'), or NUMBA_ENABLE_CUDASIM=1")
    n = y0.shape[0]
    if n == 0:
        return
    inputs = [cuda.to_device(np.ascontiguousarray(a)) for a in (y0, tau0, h0, coef)]
    budget = cuda.to_device(np.ascontiguousarray(step_budget, dtype=np.int64))
    device_out = [cuda.to_device(a) for a in outputs]
    blocks = -(-n // THREADS_PER_BLOCK)
    atol, rtol, h_min, h_max, method = settings
    _kernel()[blocks, THREADS_PER_BLOCK](*inputs, np.int64(n_cycles), np.int64(n_record), float(atol), float(rtol),
                                         float(h_min), float(h_max), np.int64(method), budget, *device_out)
    cuda.synchronize()
    for host, dev in zip(outputs, device_out):
        dev.copy_to_host(host)


def device_name() -> str | None:
    """The CUDA device the kernel runs on.

    Returns:
        its name (``CUDA simulator`` under the simulator), or None without one.
    """
    if not cuda_available():
        return None
    try:
        name = cuda.get_current_device().name
    except Exception:  # the simulator's device has no usable name on some versions
        return "CUDA simulator"
    return name.decode() if isinstance(name, bytes) else str(name)
