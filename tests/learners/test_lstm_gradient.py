"""The LSTM layer's hand-written gradient equals automatic differentiation of its forward loop."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from learners.nets import LSTM, _layer_scan, _run_layer

T, B, H = 7, 5, 8


def _loss(layer, weights_hs, weights_h):
    """A loss that depends on every output: all hidden states, the final h and the final c."""
    def loss(projected, w_rec, h0, c0):
        hs, (h, c) = layer(projected, w_rec, (h0, c0))
        return jnp.sum(jnp.sin(hs) * weights_hs) + jnp.sum(h * weights_h) + jnp.sum(c ** 2)
    return loss


def _autodiff_layer(projected, w_rec, carry):
    (hs, _, _), final = _layer_scan(projected, w_rec, carry, False)
    return hs, final


@pytest.fixture
def inputs():
    k = jax.random.split(jax.random.PRNGKey(0), 6)
    projected = jax.random.normal(k[0], (T, B, 4 * H))
    w_rec = 0.3 * jax.random.normal(k[1], (H, 4 * H))
    h0, c0 = jax.random.normal(k[2], (B, H)), jax.random.normal(k[3], (B, H))
    return (projected, w_rec, h0, c0), (jax.random.normal(k[4], (T, B, H)), jax.random.normal(k[5], (B, H)))


def _hand_written(unroll):
    """The layer with its hand-written gradient, on time-major arrays (the unrolled one takes time
    after the batch axes: swapped in and out)."""
    def run(projected, w_rec, carry):
        if not unroll:
            return _run_layer(projected, w_rec, carry, False)
        hs, final = _run_layer(jnp.swapaxes(projected, 0, -2), w_rec, carry, True)
        return jnp.swapaxes(hs, 0, -2), final
    return run


@pytest.mark.parametrize("unroll", [False, True])
def test_gradient_matches_autodiff_for_every_input(inputs, unroll):
    args, weights = inputs
    mine = jax.grad(_loss(_hand_written(unroll), *weights), argnums=(0, 1, 2, 3))(*args)
    reference = jax.grad(_loss(_autodiff_layer, *weights), argnums=(0, 1, 2, 3))(*args)
    for name, a, b in zip(("projected", "w_rec", "h0", "c0"), mine, reference):
        assert float(jnp.abs(b).max()) > 0.1, name  # the check is not vacuous
        np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-5, err_msg=name)


@pytest.mark.parametrize("unroll", [False, True])
def test_gradient_matches_autodiff_vmapped_over_seeds(inputs, unroll):
    """As learners train: every seed has its own inputs and weights (vmap), sharing the initial carry."""
    (projected, w_rec, h0, c0), weights = inputs
    seeds = jnp.stack([projected, 0.5 * projected, -projected]), jnp.stack([w_rec, -w_rec, 2 * w_rec])

    def grads(layer):
        return jax.vmap(jax.grad(_loss(layer, *weights), argnums=(0, 1)), in_axes=(0, 0, None, None))(*seeds, h0, c0)

    for a, b in zip(grads(_hand_written(unroll)), grads(_autodiff_layer)):
        np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-5)


def test_unrolled_lstm_equals_scanned():
    """The stacked LSTM on batch-major inputs (B, T, D): the same outputs, final carry and parameter
    gradients with its time loop unrolled as with lax.scan."""
    k = jax.random.split(jax.random.PRNGKey(1), 3)
    xs = jax.random.normal(k[0], (B, T, 3))
    carry = jax.random.normal(k[1], (2, 2, B, H))
    params = LSTM(H, 2, unroll=False).init(k[2], xs, tuple(carry))

    def run(unroll):
        def loss(p):
            ys, (h, c) = LSTM(H, 2, unroll=unroll).apply(p, xs, tuple(carry))
            return jnp.sum(jnp.sin(ys)) + jnp.sum(h) + jnp.sum(c ** 2), ys
        return jax.value_and_grad(loss, has_aux=True)(params)

    (loss_u, ys_u), grads_u = run(True)
    (loss_s, ys_s), grads_s = run(False)
    assert ys_u.shape == (B, T, H)
    np.testing.assert_allclose(ys_u, ys_s, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(loss_u, loss_s, rtol=1e-5)
    for a, b in zip(jax.tree.leaves(grads_u), jax.tree.leaves(grads_s)):
        assert float(jnp.abs(b).max()) > 0.01
        np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-5)
