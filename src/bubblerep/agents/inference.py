"""The portable forward pass of a trained actor: the same bits for every batch, kernel and x86-64 CPU.

torch picks its matrix kernels by batch shape and by CPU (ATen's AVX2 or AVX-512 code, MKL's branches),
so the same weights and observation give actions about 1e-7 apart from one call to the next; the
chaotic bubble turns that into another trajectory. Here each observation goes through the network
alone, in float64, in one fixed order of operations: every output starts at its bias and adds
w_ji x_i for i = 0, 1, ... in turn, with a separate multiply and add (numba without fastmath emits no
fused multiply-add and reorders no sum; vectorising over the outputs j changes no element's order).
The activations are ``max(y, 0)`` and ``math.tanh`` (glibc's, which x86-64 CPUs with FMA all run the
same variant of; docs "Chaos and reproducibility"). Training keeps torch: this is the inference of a
finished policy.
"""

from __future__ import annotations

import math

import numba
import numpy as np

ACTIVATION_CODES = {"relu": 0, "tanh": 1}
OUTPUT_CODES = {"tanh": 0, "clip": 1}  # bubblerep.agents.networks.OUTPUTS


class PortableActor:
    """A trained actor as plain float64 arrays: obs (n, obs_dim) -> actions (n, act_dim) float32, bar."""

    def __init__(self, state_dict, activation: str, action_low, action_high, output: str = "tanh"):
        """The network of an exported policy (:func:`bubblerep.agents.policy.write_policy`'s ``state_dict``).

        Args:
            state_dict: the actor's weights, ``net.{k}.weight`` (out, in) and ``net.{k}.bias`` per linear layer.
            activation: ``relu`` or ``tanh`` (hidden layers).
            action_low, action_high: the action bounds, bar.
            output: ``tanh`` (rescaled to the bounds) or ``clip`` (the last layer's output clipped to them).
        """
        layers = sorted({int(key.split(".")[1]) for key in state_dict if key.startswith("net.")})
        weights = [np.asarray(state_dict[f"net.{k}.weight"], np.float64) for k in layers]
        biases = [np.asarray(state_dict[f"net.{k}.bias"], np.float64) for k in layers]
        # each layer's weights transposed to (in, out), so that the innermost loop runs over the outputs
        self.weights = np.concatenate([w.T.ravel() for w in weights])
        self.biases = np.concatenate(biases)
        self.sizes = np.array([weights[0].shape[1], *(w.shape[0] for w in weights)], np.int64)
        self.activation = ACTIVATION_CODES[activation]
        self.output = OUTPUT_CODES[output]
        low, high = (np.asarray(a, np.float32).astype(np.float64) for a in (action_low, action_high))
        self.scale, self.offset = (high - low) / 2.0, (high + low) / 2.0

    @property
    def obs_dim(self) -> int:
        return int(self.sizes[0])

    def __call__(self, obs) -> np.ndarray:
        """The actions of a batch of observations, each computed alone.

        Args:
            obs: (n, obs_dim) finite observations (cast to float32 first, as torch's path took them).

        Returns:
            (n, act_dim) float32 actions, bar.
        """
        obs = np.ascontiguousarray(np.asarray(obs, np.float32), np.float64)
        return _forward_batch(obs, self.weights, self.biases, self.sizes, self.activation, self.output, self.scale,
                              self.offset).astype(np.float32)


@numba.njit(cache=True)
def _dense(a, b, n_in, n_out, weights, w_at, biases, b_at):
    """b[j] = bias_j + sum_i w_ji a_i, the sum taken in the order i = 0, 1, ... for every j."""
    for j in range(n_out):
        b[j] = biases[b_at + j]
    for i in range(n_in):
        xi = a[i]
        row = weights[w_at + i * n_out:w_at + (i + 1) * n_out]  # a slice: LLVM then vectorises over j (5x)
        for j in range(n_out):
            b[j] += row[j] * xi


@numba.njit(cache=True)
def _forward_one(x, out, work_a, work_b, weights, biases, sizes, activation, output, scale, offset):
    """One observation ``x`` through the network into ``out``; ``work_a``, ``work_b``: scratch of the widest
    layer, each layer's input and output in turn."""
    n_layers = sizes.size - 1
    for i in range(sizes[0]):
        work_a[i] = x[i]
    w_at, b_at = 0, 0
    for layer in range(n_layers):
        n_in, n_out = sizes[layer], sizes[layer + 1]
        b = work_b if layer % 2 == 0 else work_a
        if layer % 2 == 0:
            _dense(work_a, work_b, n_in, n_out, weights, w_at, biases, b_at)
        else:
            _dense(work_b, work_a, n_in, n_out, weights, w_at, biases, b_at)
        if layer < n_layers - 1:
            for j in range(n_out):
                if activation == 0:
                    b[j] = b[j] if b[j] > 0.0 else 0.0
                else:
                    b[j] = math.tanh(b[j])
        w_at += n_in * n_out
        b_at += n_out
    last = work_b if n_layers % 2 == 1 else work_a
    for j in range(sizes[n_layers]):
        if output == 0:
            out[j] = scale[j] * math.tanh(last[j]) + offset[j]
        else:  # float32 bounds, as torch.clamp compares
            out[j] = min(max(last[j], offset[j] - scale[j]), offset[j] + scale[j])


@numba.njit(cache=True)
def _forward_batch(obs, weights, biases, sizes, activation, output, scale, offset):
    n = obs.shape[0]
    out = np.empty((n, sizes[-1]))
    work_a, work_b = np.empty(sizes.max()), np.empty(sizes.max())
    for k in range(n):
        _forward_one(obs[k], out[k], work_a, work_b, weights, biases, sizes, activation, output, scale, offset)
    return out
