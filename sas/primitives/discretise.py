"""Exact discretisation of the DMP's linear transformation system, and its vectorised response.

Eq. (2) of the paper is, per dimension and in normalised time u = t/τ, a linear system

    x' = A x + B b(u),   x = (p − g, v),   A = [[0, 1], [−K, −D]],   B = (0, 1),

driven by the known input b(u) = K (f(s(u)) − (g − p0) s(u)). Holding b linear between samples
(first-order hold) the step from u_k to u_k + h is exact for such an input:

    x_{k+1} = Φ x_k + Γa b_k + Γb b_{k+1},

with Φ = e^{Ah} and Γa, Γb read off the exponential of an augmented matrix. Each step uses the
phase at *both* ends of the step, which is what keeps the forcing term in phase with the state.
A whole rollout is then a free response Φ^k x_0 plus a discrete convolution of the input with
the impulse response, computed with the FFT (:func:`forced_response`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from sas.arrays import FloatArray

_TAYLOR_TERMS = 13


def expm(matrices: FloatArray) -> FloatArray:
    """Matrix exponential of a batch of small square matrices, shape (..., n, n).

    Scaling and squaring with a Taylor series: after scaling the norm is ≤ 1/4, where 13 terms are
    exact to double precision. (Kept here so the core package needs no SciPy.)
    """
    norm = float(np.max(np.sum(np.abs(matrices), axis=-1))) if matrices.size else 0.0
    squarings = max(0, int(np.ceil(np.log2(norm / 0.25)))) if norm > 0.25 else 0
    scaled = matrices / (2.0**squarings)
    identity = np.broadcast_to(np.eye(matrices.shape[-1]), matrices.shape)
    result = identity.copy()
    term = identity.copy()
    for order in range(1, _TAYLOR_TERMS + 1):
        term = term @ scaled / order
        result = result + term
    for _ in range(squarings):
        result = result @ result
    return result


@dataclass(frozen=True, eq=False)
class Discretisation:
    """One time step of the spring-damper per dimension: ``Φ`` shape (d, 2, 2), ``gamma_now`` and
    ``gamma_next`` shape (d, 2) (weights of the input at the start and at the end of the step)."""

    transition: FloatArray
    gamma_now: FloatArray
    gamma_next: FloatArray

    def step(self, states: FloatArray, input_now: FloatArray, input_next: FloatArray) -> FloatArray:
        """Advance states shape (d, 2) by one step with inputs shape (d,) at both ends."""
        return (
            np.einsum("dij,dj->di", self.transition, states)
            + self.gamma_now * input_now[:, None]
            + self.gamma_next * input_next[:, None]
        )

    def advance(self, states: FloatArray, inputs: FloatArray) -> FloatArray:
        """Advance states shape (d, 2) by n steps with inputs shape (n + 1, d) at the step
        boundaries: x_n = Φ^n x_0 + Σ_j Φ^(n−1−j) (Γa b_j + Γb b_(j+1)), vectorised."""
        count = inputs.shape[0] - 1
        powers = transition_powers(self.transition, count + 1)
        drives = (
            self.gamma_now[:, None, :] * inputs[:-1].T[:, :, None]
            + self.gamma_next[:, None, :] * inputs[1:].T[:, :, None]
        )
        advanced: FloatArray = np.einsum("dij,dj->di", powers[:, count], states) + np.einsum(
            "dkij,dkj->di", np.flip(powers[:, :count], axis=1), drives
        )
        return advanced


def discretise(stiffness: FloatArray, damping: FloatArray, step: float) -> Discretisation:
    """Exact first-order-hold discretisation of x' = [[0,1],[−K,−D]] x + (0,1) b per dimension.

    ``stiffness``/``damping`` shape (d,) are K and D in normalised time; ``step`` is h = dt/τ.
    """
    count = stiffness.shape[0]
    augmented = np.zeros((count, 4, 4))
    augmented[:, 0, 1] = step
    augmented[:, 1, 0] = -stiffness * step
    augmented[:, 1, 1] = -damping * step
    augmented[:, 1, 2] = step
    augmented[:, 2, 3] = 1.0
    exponential = expm(augmented)
    hold = exponential[:, :2, 2]
    ramp = exponential[:, :2, 3]
    return Discretisation(exponential[:, :2, :2], hold - ramp, ramp)


def transition_powers(transition: FloatArray, count: int) -> FloatArray:
    """Φ^k for k = 0 … count−1, shape (d, count, 2, 2), by repeated doubling (vectorised)."""
    dims = transition.shape[0]
    powers = np.empty((dims, count, 2, 2))
    powers[:, 0] = np.eye(2)
    filled = 1
    doubling = transition.copy()
    while filled < count:
        block = min(filled, count - filled)
        powers[:, filled : filled + block] = powers[:, :block] @ doubling[:, None]
        filled += block
        doubling = doubling @ doubling
    return powers


@dataclass(frozen=True, eq=False)
class ResponseKernel:
    """Everything needed to map inputs on a uniform grid of ``count`` samples to states.

    ``powers`` Φ^k shape (d, count, 2, 2); ``gamma_next_powers`` Φ^k Γb shape (d, 2, count);
    ``impulse_spectrum`` the FFT of the impulse response H, shape (d, 2, fft_length // 2 + 1).
    """

    powers: FloatArray
    gamma_next_powers: FloatArray
    fft_length: int
    impulse_spectrum: npt.NDArray[np.complex128]

    @property
    def count(self) -> int:
        """Number of samples on the grid."""
        return int(self.powers.shape[1])


def response_kernel(discretisation: Discretisation, count: int) -> ResponseKernel:
    """Precompute Φ^k and the spectrum of the impulse response H of the input sequence.

    x_k = Φ^k x_0 + Σ_{i=0..k} H_{k−i} b_i − (Φ^k Γb) b_0, with H_0 = Γb and
    H_m = Φ^{m−1} Γa + Φ^m Γb: the first-order-hold step unrolled.
    """
    powers = transition_powers(discretisation.transition, count)
    gamma_now_powers = np.einsum("dkij,dj->dik", powers, discretisation.gamma_now)
    gamma_next_powers = np.einsum("dkij,dj->dik", powers, discretisation.gamma_next)
    impulse = gamma_next_powers.copy()
    impulse[:, :, 1:] += gamma_now_powers[:, :, :-1]
    fft_length = _fast_length(2 * count - 1)
    spectrum = np.fft.rfft(impulse, n=fft_length, axis=-1)
    return ResponseKernel(powers, gamma_next_powers, fft_length, spectrum)


def shared_response_kernel(
    stiffness: FloatArray, damping: FloatArray, step: float, count: int
) -> ResponseKernel:
    """:func:`response_kernel` of :func:`discretise` (``stiffness``, ``damping``, ``step``) over
    ``count`` samples, kept (read-only) for the next rollout that asks for the same: a NOA
    segment's position and orientation DMPs run over the same duration with the same default
    gains, and a trial worker plays the same primitives trial after trial. The same numbers
    (the same function of the same arguments)."""
    return _kept_kernel(tuple(stiffness.tolist()), tuple(damping.tolist()), step, count)


@functools.lru_cache(maxsize=64)
def _kept_kernel(
    stiffness: tuple[float, ...], damping: tuple[float, ...], step: float, count: int
) -> ResponseKernel:
    kernel = response_kernel(discretise(np.array(stiffness), np.array(damping), step), count)
    for array in (kernel.powers, kernel.gamma_next_powers, kernel.impulse_spectrum):
        array.flags.writeable = False
    return kernel


def free_response(kernel: ResponseKernel, initial_states: FloatArray) -> FloatArray:
    """Φ^k x_0 for every sample, shape (d, 2, count), from initial states shape (d, 2)."""
    states: FloatArray = np.einsum("dkij,dj->dik", kernel.powers, initial_states)
    return states


def forced_response(
    kernel: ResponseKernel, inputs: FloatArray, *, positions_only: bool = False
) -> FloatArray:
    """States driven from rest by inputs shape (d, c, count): c input sequences per dimension.

    Returns shape (d, c, 2, count) (or (d, c, 1, count), the positions, if ``positions_only``):
    the discrete convolution of each sequence with H, via the FFT.
    """
    rows = 1 if positions_only else 2
    spectrum = np.fft.rfft(inputs, n=kernel.fft_length, axis=-1)
    product = kernel.impulse_spectrum[:, None, :rows, :] * spectrum[:, :, None, :]
    convolution = np.fft.irfft(product, n=kernel.fft_length, axis=-1)[..., : kernel.count]
    correction = kernel.gamma_next_powers[:, None, :rows, :] * inputs[:, :, None, :1]
    states: FloatArray = convolution - correction
    return states


def _fast_length(minimum: int) -> int:
    """The smallest 2^a 3^b ≥ ``minimum`` (a size the FFT handles fast)."""
    best = 1 << max(0, int(np.ceil(np.log2(max(minimum, 1)))))
    threes = 1
    while threes < best:
        twos = threes
        while twos < minimum:
            twos *= 2
        best = min(best, twos)
        threes *= 3
    return best
