"""Python cognitive models for the tests (test_models.py, test_env.py): run in-process with
cera.run(..., model=Class) and by `cera run --model python:THIS_FILE:CLASS`."""

import math
import time

import numpy

import cera


class Wanderlust(cera.CognitiveModel):
    """attends to the first novelty it sees"""

    def __init__(self, ctx):
        super().__init__(ctx)
        self.reach_m = ctx.params.get("reach_m", 3.0)
        self.attended = 0

    def step(self, core_input):
        for item in core_input.signals:
            if isinstance(item.payload, cera.NoveltyPercept):
                self.attended += 1
                return cera.CoreCommands(attention=cera.Attention(
                    target=item.payload.target, kernel_scale_m=self.reach_m, reason="wanderlust"))
        return cera.CoreCommands()

    def state(self):
        return {"attended": self.attended}


class Watcher(cera.CognitiveModel):
    """keeps what it was shown (in-process tests read Watcher.seen)"""

    seen = []
    params = {}

    def __init__(self, ctx):
        super().__init__(ctx)
        Watcher.seen = []
        Watcher.params = {"gain": ctx.params.get("gain", 1.0), "other": ctx.params.get("other", 7.0)}
        Watcher.draws = [ctx.random.uniform() for _ in range(3)] + [ctx.random.below(10), ctx.random.normal(0, 1)]
        Watcher.seed = ctx.random.seed

    def step(self, core_input):
        Watcher.seen.append(core_input)
        return cera.CoreCommands()


class RandomFocus(cera.CognitiveModel):
    """a random focus around the robot every second, from the episode's generator"""

    def __init__(self, ctx):
        super().__init__(ctx)
        self.random = ctx.random
        self.next_ms = 0
        self.draws = 0

    def step(self, core_input):
        if core_input.now_ms < self.next_ms:
            return cera.CoreCommands()
        self.next_ms = core_input.now_ms + 1000
        bearing = self.random.uniform(-math.pi, math.pi)
        distance = self.random.uniform(1.0, 4.0)
        self.draws += 2
        target = core_input.pose.position + (distance * math.cos(bearing), distance * math.sin(bearing))
        return cera.CoreCommands(attention=cera.Attention(target=target, reason="random focus"))

    def state(self):
        return {"draws": self.draws}


class MapFrontier(cera.CognitiveModel):
    """attends to the free cell nearest the robot that borders unknown space (numpy map)"""

    def step(self, core_input):
        m = core_input.map
        if m is None or core_input.now_ms % 1000:
            return cera.CoreCommands()
        free, unknown = m.free(), m.unknown()
        border = numpy.zeros_like(free)
        border[1:-1, 1:-1] = free[1:-1, 1:-1] & (unknown[:-2, 1:-1] | unknown[2:, 1:-1] | unknown[1:-1, :-2] |
                                                 unknown[1:-1, 2:])
        iy, ix = numpy.nonzero(border)
        if len(ix) == 0:
            return cera.CoreCommands()
        centres_x = m.origin.x + (ix + 0.5) * m.resolution
        centres_y = m.origin.y + (iy + 0.5) * m.resolution
        nearest = numpy.argmin(numpy.hypot(centres_x - core_input.pose.x, centres_y - core_input.pose.y))
        target = m.center_of(int(ix[nearest]), int(iy[nearest]))
        return cera.CoreCommands(attention=cera.Attention(target=target, reason="map frontier"))


def scripted_commands(obs):
    """A pure function of what the core layer shows: the commands Scripted answers and the Env
    test sends."""
    if obs.now_ms % 1000 == 0 and obs.now_ms > 0:
        ahead = obs.pose.to_odometry(cera.RobotPoint(2.0, 0.5 if (obs.now_ms // 1000) % 2 else -0.5))
        physical = cera.ParameterCommand(item_threshold=0.1) if obs.now_ms == 2000 else None
        return cera.CoreCommands(attention=cera.Attention(target=ahead, kernel_scale_m=1.5, reason="scripted"),
                                 physical=physical)
    return cera.CoreCommands()


class Scripted(cera.CognitiveModel):
    def step(self, core_input):
        return scripted_commands(core_input)


class Raises(cera.CognitiveModel):
    def step(self, core_input):
        if core_input.now_ms >= 1000:
            return helper_that_fails(core_input.now_ms)
        return cera.CoreCommands()


def helper_that_fails(now_ms):
    return now_ms / 0


class Sleeps(cera.CognitiveModel):
    """blocks without the GIL"""

    def step(self, core_input):
        if core_input.now_ms >= 500:
            time.sleep(3600)
        return cera.CoreCommands()


class Spins(cera.CognitiveModel):
    """blocks holding the GIL (but for Python's switch interval)"""

    def step(self, core_input):
        while core_input.now_ms >= 500:
            pass
        return cera.CoreCommands()


class WrongFrame(cera.CognitiveModel):
    def step(self, core_input):
        return cera.CoreCommands(attention=cera.Attention(target=cera.RobotPoint(1.0, 0.0)))


class NotACommand(cera.CognitiveModel):
    def step(self, core_input):
        return 42


class NotAModel:
    def step(self, core_input):
        return cera.CoreCommands()


class SetOrder(cera.CognitiveModel):
    """names its focus after the order of a set of strings (which str hashing decides)"""

    NAMES = {"alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta"}

    def step(self, core_input):
        if core_input.now_ms % 1000:
            return cera.CoreCommands()
        return cera.CoreCommands(attention=cera.Attention(target=core_input.pose.position + (1.0, 0.0),
                                                          reason=",".join(self.NAMES)))
