"""The op profile reads back what a traced program ran: its ops, their counts and JAX sources."""

from types import SimpleNamespace

import jax
import jax.numpy as jnp

from experiments.op_profile import _innermost, moved_bytes, op_sources, op_times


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


def test_moved_bytes_count_every_trip_of_nested_loops():
    text = """HloModule m

%fused (p: f32[2,3]) -> f32[2,3] {
  %p = f32[2,3]{1,0} parameter(0)
  ROOT %copy.2 = f32[2,3]{0,1} copy(%p)
}

%inner (t: (s32[], f32[2,3])) -> (s32[], f32[2,3]) {
  %f = f32[2,3]{1,0} fusion(%x), kind=kLoop, calls=%fused
}

%outer (t: (s32[], f32[2,3])) -> (s32[], f32[2,3]) {
  %w = (s32[], f32[2,3]) while(%t), condition=%cond, body=%inner, backend_config={"known_trip_count":{"n":"3"}}
  %tr = f32[5]{0} transpose(%y), dimensions={0}
}

ENTRY %main (a: f32[2,3]) -> f32[2,3] {
  %w2 = (s32[], f32[2,3]) while(%t), condition=%cond, body=%outer, backend_config={"known_trip_count":{"n":"4"}}
  %c = s32[7]{0} copy(%z)
}
"""
    # the fused copy (24 bytes) runs 4 x 3 times, the transpose (20 bytes) 4 times, the entry's copy once
    assert moved_bytes(text) == {"copy": 12 * 24 + 28, "transpose": 4 * 20}


def test_moved_bytes_of_a_compiled_loop_grow_with_its_trip_count():
    def transposes(trips):
        f = jax.jit(lambda a, xs: jax.lax.scan(lambda a, x: (jnp.sin((a.T + x).T), None), a, xs)[0])
        return moved_bytes(f.lower(jnp.ones((8, 16)), jnp.ones((trips, 16, 8))).compile().as_text())["transpose"]

    assert transposes(3) > 0 and transposes(6) == 2 * transposes(3)
