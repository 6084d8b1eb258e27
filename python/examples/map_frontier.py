"""A model that reads the robot's map as a numpy array: once a second it attends to the nearest
frontier, a free cell beside unknown space, weighing each by its distance and by how much unknown
space lies around it.

    cera run --model python:python/examples/map_frontier.py:MapFrontier
    cera run --model python:python/examples/map_frontier.py:MapFrontier --set model.params.unknown_weight=0

The map (core_input.map) is the agent's own grid, shown without a copy: `log_odds` is a read-only
float32 array indexed [iy, ix]; free(), occupied() and unknown() classify it with the map's
own thresholds; center_of(ix, iy) is a cell's centre as an OdometryPoint.
"""

import numpy

import cera


class MapFrontier(cera.CognitiveModel):
    """attends to the nearest frontier of the numpy map"""

    def __init__(self, ctx):
        super().__init__(ctx)
        self.period_ms = int(ctx.params.get("period_s", 1.0) * 1000)
        self.min_distance_m = ctx.params.get("min_distance_m", 1.0)  # nearer frontiers are behind the robot's sensors
        self.unknown_weight = ctx.params.get("unknown_weight", 0.5)  # metres of preference per unknown neighbour
        self.next_ms = 0
        self.frontier_cells = 0

    def step(self, core_input):
        m = core_input.map
        if m is None or core_input.now_ms < self.next_ms:
            return cera.CoreCommands()
        self.next_ms = core_input.now_ms + self.period_ms
        free, unknown = m.free(), m.unknown()
        # free cells with an unknown 4-neighbour
        around = numpy.zeros(free.shape, dtype=numpy.int8)
        around[1:, :] += unknown[:-1, :]
        around[:-1, :] += unknown[1:, :]
        around[:, 1:] += unknown[:, :-1]
        around[:, :-1] += unknown[:, 1:]
        iy, ix = numpy.nonzero(free & (around > 0))
        self.frontier_cells = len(ix)
        if len(ix) == 0:
            return cera.CoreCommands()
        x = m.origin.x + (ix + 0.5) * m.resolution
        y = m.origin.y + (iy + 0.5) * m.resolution
        distance = numpy.hypot(x - core_input.pose.x, y - core_input.pose.y)
        cost = numpy.where(distance < self.min_distance_m, numpy.inf, distance - self.unknown_weight * around[iy, ix])
        best = int(numpy.argmin(cost))
        if not numpy.isfinite(cost[best]):
            return cera.CoreCommands()
        target = m.center_of(int(ix[best]), int(iy[best]))
        return cera.CoreCommands(attention=cera.Attention(target=target, kernel_scale_m=1.5, reason="map frontier"))

    def state(self):
        return {"frontier_cells": self.frontier_cells}


if __name__ == "__main__":
    import sys

    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 30.0
    r = cera.run(None, model=MapFrontier, **{"run.duration_s": seconds, "video.enabled": False})
    print(r.status, r.metrics["coverage_final"], r.out_dir)
