"""Data parallelism over devices: programs vmapped over a leading batch axis (seeds, policies,
instances) run SPMD on a 1-D mesh.

`DataParallel.map(fn, in_axes)` is `vmap(fn, in_axes)` under `shard_map`: every device runs the same
vmapped program on its slice of the batch (the arguments with in_axes 0); the others (a dataset, the
instances) are replicated. No device talks to another. A batch whose length is not a multiple of the
device count is padded by repeating its last row, and the padding is cut from the outputs: rows of a
vmap are independent, so padding changes no other row. Carries that stay on the devices between calls
(training runners) are padded once, by `shard`, so the program neither pads nor copies them.

Multi-host use (jax.distributed) is designed in docs/sharding.md.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Any, Callable, Sequence

import jax
import jax.numpy as jnp
import numpy as np
from jax.sharding import Mesh, NamedSharding, PartitionSpec as P

from learners.errors import LearnerError

AXIS = "batch"


@dataclasses.dataclass(frozen=True)
class DataParallel:
    """A 1-D mesh (axis `AXIS`) over the devices that share a batch."""

    mesh: Mesh

    @property
    def size(self) -> int:
        return int(self.mesh.size)

    @property
    def devices(self) -> list[str]:
        return [str(d) for d in self.mesh.devices.flat]

    def describe(self) -> str:
        """For logs: "4 × NVIDIA H100 80GB HBM3"."""
        return f"{self.size} × {self.mesh.devices.flat[0].device_kind}"

    def padded(self, n: int) -> int:
        """The smallest multiple of the device count that holds `n` rows."""
        return -(-n // self.size) * self.size

    def sharded(self) -> NamedSharding:
        return NamedSharding(self.mesh, P(AXIS))

    def replicated(self) -> NamedSharding:
        return NamedSharding(self.mesh, P())

    def shard(self, tree):
        """`tree` with its leading axis padded to a multiple of the device count and split over the devices."""
        return jax.device_put(jax.tree.map(lambda x: _pad(x, self.padded(len(x))), tree), self.sharded())

    def replicate(self, tree):
        """A copy of `tree` on every device."""
        return jax.device_put(tree, self.replicated())

    def take(self, tree, n: int):
        """The first `n` rows of a `shard`ed tree: itself without padding, else a replicated copy."""
        if len(jax.tree.leaves(tree)[0]) == n:
            return tree
        return _head(tree, n, self.replicated())

    def layout(self, tree):
        """Shapes, dtypes and placement for restoring `tree` (n rows) from a checkpoint: split over the
        devices when n is a multiple of their count, else replicated (then `shard` pads it)."""
        def one(x):
            sharding = self.sharded() if len(x) % self.size == 0 else self.replicated()
            return jax.ShapeDtypeStruct(x.shape, x.dtype, sharding=sharding)

        return jax.tree.map(one, tree)

    def map(self, fn: Callable, in_axes: Sequence[int | None]) -> Callable:
        """`vmap(fn, in_axes)` over this mesh (jit it); in_axes are 0 (split) or None (replicated) per
        positional argument, and every output has the batch as its leading axis."""
        if any(a not in (0, None) for a in in_axes):
            raise ValueError(f"in_axes must be 0 or None per argument, got {in_axes}")
        specs = tuple(P() if a is None else P(AXIS) for a in in_axes)
        # No collectives inside, so nothing to check; the check would reject scans whose initial
        # carry is a constant (the same on every device) and whose output carry is not.
        body = jax.shard_map(jax.vmap(fn, in_axes=tuple(in_axes)), mesh=self.mesh, in_specs=specs,
                             out_specs=P(AXIS), check_vma=False)

        def mapped(*args):
            n = len(jax.tree.leaves(next(a for a, ax in zip(args, in_axes) if ax == 0))[0])
            m = self.padded(n)
            args = [a if ax is None else jax.tree.map(lambda x: _pad(x, m), a) for a, ax in zip(args, in_axes)]
            out = body(*args)
            return out if m == n else jax.tree.map(lambda x: x[:n], out)

        return mapped


def data_parallel(devices: int | Sequence[Any] | None = None) -> DataParallel:
    """A mesh over `devices`: a list of devices, the first k of `jax.devices()`, or (None) all of them."""
    if devices is None:
        devices = jax.devices()
    elif isinstance(devices, int):
        available = jax.devices()
        if not 1 <= devices <= len(available):
            raise LearnerError(f"asked for {devices} devices; {len(available)} are visible "
                               "(CUDA_VISIBLE_DEVICES and XLA_FLAGS choose them)")
        devices = available[:devices]
    return DataParallel(Mesh(np.asarray(devices), (AXIS,)))


@functools.partial(jax.jit, static_argnums=(1, 2))
def _head(tree, n: int, sharding):
    return jax.tree.map(lambda x: jax.lax.with_sharding_constraint(x[:n], sharding), tree)


def _pad(x, n: int):
    """`x` with its last row repeated up to `n` rows."""
    if len(x) == n:
        return x
    return jnp.concatenate([x, jnp.repeat(x[-1:], n - len(x), axis=0)])
