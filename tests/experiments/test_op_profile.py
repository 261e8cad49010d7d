"""The op profile reads back what a traced program ran: its ops, their counts and JAX sources."""

from types import SimpleNamespace

import jax
import jax.numpy as jnp

from experiments.op_profile import _innermost, op_sources, op_times


def test_the_matrix_product_dominates_and_is_counted_per_call():
    f = jax.jit(lambda x: jnp.tanh(x @ x).sum() + x[0, 0])
    x = jnp.ones((384, 384))
    f(x).block_until_ready()
    hlo = f.lower(x).compile().as_text()
    profile = op_times(lambda: [f(x).block_until_ready() for _ in range(3)], hlo_text=hlo)
    top = profile["ops"][0]
    assert top["share"] > 0.5 and top["calls"] == 3, profile   # the (fused) product, once per call
    assert top["source"].startswith("jit(<lambda>)/"), profile
    assert abs(sum(o["share"] for o in profile["ops"]) - 1) < 1e-3  # every op is listed at this size
    assert abs(sum(profile["lines"].values()) - profile["total_ms"]) < 1e-2


def test_only_innermost_events_count():
    event = lambda name, start, end: SimpleNamespace(name=name, start_ns=start, end_ns=end, stats=[])
    loop, body_a, body_b, after = event("while", 0, 10), event("a", 1, 4), event("b", 5, 9), event("c", 10, 12)
    assert [e.name for e in _innermost([after, body_b, loop, body_a])] == ["a", "b", "c"]


def test_sources_come_from_the_op_name_metadata():
    text = '  %dot.3 = f32[2,2]{1,0} dot(%a, %b), metadata={op_name="jit(f)/dot_general" source_line=3}\n' \
           '  %copy.1 = f32[2]{0} copy(%c)\n'
    assert op_sources(text) == {"dot.3": "jit(f)/dot_general"}
