"""The LSTM layer's hand-written gradient equals automatic differentiation of its forward loop."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from learners.nets import _layer_scan, _run_layer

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


@pytest.mark.parametrize("unroll", [False, True])
def test_gradient_matches_autodiff_for_every_input(inputs, unroll):
    args, weights = inputs
    mine = jax.grad(_loss(lambda p, w, c: _run_layer(p, w, c, unroll), *weights), argnums=(0, 1, 2, 3))(*args)
    reference = jax.grad(_loss(_autodiff_layer, *weights), argnums=(0, 1, 2, 3))(*args)
    for name, a, b in zip(("projected", "w_rec", "h0", "c0"), mine, reference):
        assert float(jnp.abs(b).max()) > 0.1, name  # the check is not vacuous
        np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-5, err_msg=name)


def test_gradient_matches_autodiff_vmapped_over_seeds(inputs):
    """As learners train: every seed has its own inputs and weights (vmap), sharing the initial carry."""
    (projected, w_rec, h0, c0), weights = inputs
    seeds = jnp.stack([projected, 0.5 * projected, -projected]), jnp.stack([w_rec, -w_rec, 2 * w_rec])

    def grads(layer):
        return jax.vmap(jax.grad(_loss(layer, *weights), argnums=(0, 1)), in_axes=(0, 0, None, None))(*seeds, h0, c0)

    for a, b in zip(grads(lambda p, w, c: _run_layer(p, w, c, False)), grads(_autodiff_layer)):
        np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-5)
