"""Network building blocks, initialised like PyTorch's defaults (as robomimic's networks are)."""

from __future__ import annotations

from functools import partial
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
    matrix product, and only the recurrent product runs inside the time loop, forwards and (for the
    gradient, `_run_layer`) backwards. The loop is a `lax.scan` over time-major arrays, or (`unroll`)
    a Python loop over the batch-major ones: no loop on the device and no change of layout, more to
    compile.
    Weights and biases ~ U(-1/sqrt(hidden), 1/sqrt(hidden)) as torch.nn.LSTM (whose two biases are
    summed here).
    """

    hidden: int
    layers: int
    unroll: bool = False

    @nn.compact
    def __call__(self, xs, carry):
        h0, c0 = carry
        init = _uniform(self.hidden ** -0.5)
        if not self.unroll:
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
        return (xs if self.unroll else jnp.moveaxis(xs, 0, -2)), (jnp.stack(hs), jnp.stack(cs))


def _time_axis(unroll: bool) -> int:
    """Where time is in the layer's arrays: leading for the scan, after the batch axes when unrolled."""
    return -2 if unroll else 0


def _over_time(step, carry, xs, unroll: bool, reverse: bool = False):
    """`lax.scan(step, carry, xs)` over the time axis (`_time_axis`) of every array in xs; unrolled, the
    outputs are stacked on that axis too."""
    if not unroll:
        return jax.lax.scan(step, carry, xs, reverse=reverse)
    steps = jax.tree.leaves(xs)[0].shape[-2]
    ys = [None] * steps
    for t in reversed(range(steps)) if reverse else range(steps):
        carry, ys[t] = step(carry, jax.tree.map(lambda x: x[..., t, :], xs))
    return carry, jax.tree.map(lambda *y: jnp.stack(y, axis=-2), *ys)


def _shifted(first, xs, axis: int):
    """[first, xs[0], ..., xs[T-2]] along the time axis: the previous step's value at every step."""
    previous = jax.lax.slice_in_dim(xs, 0, xs.shape[axis] - 1, axis=axis)
    return jnp.concatenate([jnp.expand_dims(first, axis), previous], axis=axis)


@partial(jax.custom_vjp, nondiff_argnums=(3,))
def _run_layer(projected, w_rec, carry, unroll: bool):
    """One LSTM layer over time given the input projections (4H features, time on `_time_axis`): hidden
    states (H features) and the final (h, c).

    Its gradient (`_layer_bwd`) runs only the recurrent product backwards in time and forms the gradient
    of `w_rec` after the loop, as one product over all T steps, where differentiating the loop would add
    T small products into it inside the loop."""
    (hs, _, _), final = _layer_scan(projected, w_rec, carry, unroll)
    return hs, final


def _layer_scan(projected, w_rec, carry, unroll: bool):
    """The forward loop: hidden states, cell states and gate activations (i, f, g, o) over time, and the
    final (h, c)."""
    def step(carry, x_proj):
        h, c = carry
        i, f, g, o = jnp.split(x_proj + h @ w_rec, 4, axis=-1)
        i, f, g, o = nn.sigmoid(i), nn.sigmoid(f), jnp.tanh(g), nn.sigmoid(o)
        c = f * c + i * g
        h = o * jnp.tanh(c)
        return (h, c), (h, c, jnp.concatenate([i, f, g, o], axis=-1))

    final, (hs, cs, gates) = _over_time(step, carry, projected, unroll)
    return (hs, cs, gates), final


def _layer_fwd(projected, w_rec, carry, unroll: bool):
    (hs, cs, gates), final = _layer_scan(projected, w_rec, carry, unroll)
    return (hs, final), (w_rec, carry, hs, cs, gates)


def _layer_bwd(unroll: bool, saved, cotangents):
    w_rec, (h0, c0), hs, cs, gates = saved
    ct_hs, (ct_h, ct_c) = cotangents
    axis = _time_axis(unroll)

    def step(carry, xs):
        dh_next, dc_next = carry
        ct_h_t, c_t, c_prev_t, gates_t = xs
        i, f, g, o = jnp.split(gates_t, 4, axis=-1)
        dh = ct_h_t + dh_next
        tanh_c = jnp.tanh(c_t)
        dc = dc_next + dh * o * (1 - tanh_c ** 2)
        dz = jnp.concatenate([dc * g * i * (1 - i), dc * c_prev_t * f * (1 - f), dc * i * (1 - g ** 2),
                              dh * tanh_c * o * (1 - o)], axis=-1)  # d loss / d pre-activations
        return (dz @ w_rec.T, dc * f), dz

    (dh0, dc0), dz = _over_time(step, (ct_h, ct_c), (ct_hs, cs, _shifted(c0, cs, axis), gates), unroll,
                                reverse=True)
    h_prev = _shifted(h0, hs, axis)
    batch_and_time = tuple(range(h_prev.ndim - 1))
    d_w_rec = jnp.tensordot(h_prev, dz, axes=(batch_and_time, batch_and_time))
    return dz, d_w_rec, (dh0, dc0)


_run_layer.defvjp(_layer_fwd, _layer_bwd)
