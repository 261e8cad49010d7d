"""Where a compiled program spends its time: trace calls with jax.profiler, sum the executed ops by name.

Benchmarks use it to split a program's wall time into its kernels (GPU) or thunks (CPU) without
TensorBoard: `op_times(fn)` runs `fn()` under a trace and reads the trace back with
`jax.profiler.ProfileData`.
"""

from __future__ import annotations

import math
import re
import tempfile
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path

import jax


def op_times(fn: Callable[[], object], top: int = 20, hlo_text: str | None = None) -> dict:
    """Run `fn()` (which must block until its results are ready) under the profiler.

    `hlo_text` (the compiled program's `as_text()`) adds each op's JAX source path (`op_name`).

    Returns
    - "total_ms": the summed time of every op read;
    - "ops": the `top` ops by total time, each {"op", "ms", "calls", "share", "source"};
    - "categories": ms per `hlo_category`, where the trace's events carry one;
    - "lines": ms per trace line read, to check what was summed.

    On a GPU the ops are the device plane's "XLA Ops" line when the trace has one (HLO names), else its
    stream lines (kernel names); on a CPU, the host events that carry an `hlo_op` stat."""
    with tempfile.TemporaryDirectory() as tmp:
        with jax.profiler.trace(tmp):
            fn()
        traces = sorted(Path(tmp).rglob("*.xplane.pb"))
        if not traces:
            raise RuntimeError(f"the profiler wrote no trace under {tmp}")
        events = list(_op_events(jax.profiler.ProfileData.from_file(str(traces[-1])).planes))
    ops, calls = defaultdict(float), defaultdict(int)
    categories, lines = defaultdict(float), defaultdict(float)
    for line, op, category, ns in events:
        ops[op] += ns
        calls[op] += 1
        lines[line] += ns
        if category is not None:
            categories[category] += ns
    sources = op_sources(hlo_text) if hlo_text else {}
    total = sum(ops.values())
    ranked = sorted(ops, key=ops.get, reverse=True)[:top]
    return {"total_ms": round(total / 1e6, 3),
            "ops": [{"op": op, "ms": round(ops[op] / 1e6, 3), "calls": calls[op],
                     "share": round(ops[op] / total, 4) if total else 0.0, "source": sources.get(op, "")}
                    for op in ranked],
            "categories": _ms(categories), "lines": _ms(lines)}


def op_sources(hlo_text: str) -> dict[str, str]:
    """{HLO instruction name: its JAX `op_name` metadata} of a compiled program's text."""
    return {m[1]: m[2] for m in re.finditer(r'%([\w.\-]+) = [^\n]*?metadata=\{op_name="([^"]*)"', hlo_text)}


def moved_bytes(hlo_text: str, ops: tuple[str, ...] = ("copy", "transpose")) -> dict[str, int]:
    """Bytes the `ops` instructions of a compiled program write in one call of it, read from its text
    (`as_text()`): each instruction counted once per run of its computation, so inside a while loop's
    body once per trip (XLA's known trip counts; nested loops multiply; a loop of unknown count counts
    once). Copies are where buffers could not be updated in place; transposes are layout changes."""
    computations = dict(re.findall(r"(?m)^(?:ENTRY )?%([\w.\-]+) [^\n]*\{\n(.*?)\n\}", hlo_text, re.S))
    entry = re.search(r"(?m)^ENTRY %([\w.\-]+)", hlo_text)[1]
    runs = defaultdict(int)

    def visit(name: str, times: int) -> None:
        runs[name] += times
        for line in computations.get(name, "").splitlines():
            trip = re.search(r'"known_trip_count":\{"n":"(\d+)"', line)
            for key, callee in re.findall(r"\b(calls|body|condition|to_apply)=%([\w.\-]+)", line):
                visit(callee, times * (int(trip[1]) if trip and key in ("body", "condition") else 1))

    visit(entry, 1)
    moved = dict.fromkeys(ops, 0)
    for name, body in computations.items():
        for op in ops:
            for dtype, dims in re.findall(r"= (\w+)\[([\d,]*)\]\S* " + op + r"\(", body):
                if dtype not in _BYTES:
                    raise ValueError(f"moved_bytes: no size known for the element type {dtype!r} of a {op} in {name}")
                moved[op] += runs[name] * _BYTES[dtype] * math.prod(int(d) for d in dims.split(",") if d)
    return moved


_BYTES = {"c128": 16, "c64": 8, "f64": 8, "s64": 8, "u64": 8, "f32": 4, "s32": 4, "u32": 4, "bf16": 2, "f16": 2,
          "s16": 2, "u16": 2, "s8": 1, "u8": 1, "pred": 1}


def _ms(totals: dict[str, float]) -> dict[str, float]:
    return {k: round(v / 1e6, 3) for k, v in sorted(totals.items(), key=lambda kv: -kv[1])}


def _op_events(planes):
    """(line, op, hlo_category or None, duration ns) of every executed op: from the GPU planes when the
    trace has them, else from the host's. Only innermost events count (a while loop's own event holds
    its body's ops)."""
    planes = list(planes)
    gpus = [p for p in planes if p.name.startswith("/device:GPU")]
    for plane in gpus:
        lines = list(plane.lines)
        chosen = [ln for ln in lines if ln.name == "XLA Ops"] or [ln for ln in lines if not ln.name.startswith("XLA ")]
        for line in chosen:
            for event in _innermost(line.events):
                category = dict(event.stats).get("hlo_category")
                yield f"{plane.name} {line.name}", event.name, category, event.duration_ns
    if gpus:
        return
    for plane in planes:
        for line in plane.lines:
            ops = [e for e in line.events if any(k == "hlo_op" for k, _ in e.stats)]
            for event in _innermost(ops):
                stats = dict(event.stats)
                yield f"{plane.name} {line.name}", stats["hlo_op"], stats.get("hlo_category"), event.duration_ns


def _innermost(events):
    """The events of one line that hold no other event of it."""
    ordered = sorted(events, key=lambda e: (e.start_ns, -e.end_ns))
    for event, after in zip(ordered, ordered[1:] + [None]):
        if after is None or after.start_ns >= event.end_ns:
            yield event
