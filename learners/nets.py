"""Network building blocks, initialised like PyTorch's defaults (as robomimic's networks are)."""

from __future__ import annotations

from typing import Sequence

import flax.linen as nn
import jax
import jax.numpy as jnp


def _uniform(bound: float):
    return lambda key, shape, dtype=jnp.float32: jax.random.uniform(key, shape, dtype, -bound, bound)


class Dense(nn.Module):
    """Affine layer with weights and bias ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in)) (torch.nn.Linear)."""

    features: int

    @nn.compact
    def __call__(self, x):
        init = _uniform(x.shape[-1] ** -0.5)
        kernel = self.param("kernel", init, (x.shape[-1], self.features))
        bias = self.param("bias", init, (self.features,))
        return x @ kernel + bias


class MLP(nn.Module):
    """ReLU hidden layers `hidden`, then a linear output of `out` features."""

    hidden: Sequence[int]
    out: int

    @nn.compact
    def __call__(self, x):
        for width in self.hidden:
            x = nn.relu(Dense(width)(x))
        return Dense(self.out)(x)


class LSTM(nn.Module):
    """Stacked LSTM over inputs (..., T, D); carry (h, c), each (layers, ..., hidden).

    Gates (i, f, g, o) of one layer share one kernel; the input projection of a whole sequence is one
    matrix product, and only the recurrent product runs inside the time loop (`unroll`: unroll it,
    which compiles slower and may run faster on GPUs). Weights and biases ~ U(-1/sqrt(hidden),
    1/sqrt(hidden)) as torch.nn.LSTM (whose two biases are summed here).
    """

    hidden: int
    layers: int
    unroll: bool = False

    @nn.compact
    def __call__(self, xs, carry):
        h0, c0 = carry
        init = _uniform(self.hidden ** -0.5)
        xs = jnp.moveaxis(xs, -2, 0)  # (T, ..., D)
        hs, cs = [], []
        for layer in range(self.layers):
            w_in = self.param(f"w_in_{layer}", init, (xs.shape[-1], 4 * self.hidden))
            w_rec = self.param(f"w_rec_{layer}", init, (self.hidden, 4 * self.hidden))
            bias = self.param(f"bias_{layer}", lambda k, s: init(k, s) + init(jax.random.fold_in(k, 1), s),
                              (4 * self.hidden,))
            xs, (h, c) = _run_layer(xs @ w_in + bias, w_rec, (h0[layer], c0[layer]), self.unroll)
            hs.append(h)
            cs.append(c)
        return jnp.moveaxis(xs, 0, -2), (jnp.stack(hs), jnp.stack(cs))


def _run_layer(projected, w_rec, carry, unroll: bool):
    """One LSTM layer over time given the input projections (T, ..., 4H)."""
    def step(carry, x_proj):
        h, c = carry
        i, f, g, o = jnp.split(x_proj + h @ w_rec, 4, axis=-1)
        c = nn.sigmoid(f) * c + nn.sigmoid(i) * jnp.tanh(g)
        h = nn.sigmoid(o) * jnp.tanh(c)
        return (h, c), h

    carry, hs = jax.lax.scan(step, carry, projected, unroll=unroll)
    return hs, carry
