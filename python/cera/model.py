"""Cognitive models in Python: what the core layer shows a model and what the model answers,
as the C++ side defines them (src/cera/include/cera/cognitive_model.hpp).

    class Wanderlust(cera.CognitiveModel):
        def __init__(self, ctx):
            super().__init__(ctx)
            self.reach_m = ctx.params.get("reach_m", 3.0)   # <params reach_m="..."/>

        def step(self, core_input):
            for item in core_input.signals:
                if isinstance(item.payload, cera.NoveltyPercept):
                    return cera.CoreCommands(attention=cera.Attention(
                        target=item.payload.target, kernel_scale_m=self.reach_m, reason="wanderlust"))
            return cera.CoreCommands()

Everything in a CoreInput is in the odometry frame (anchored where the robot started). Points
are typed by frame (RobotPoint, OdometryPoint): mixing them raises TypeError, and a Pose2
moves a point from one frame to the other. Every J-index says its frame
(`item.index.referent(cera.OdometryFrame)` reads a referent and raises for any other frame).
An Attention's target must be an OdometryPoint.

This module is plain Python: `cera run --model python:FILE.py:CLASS` imports it into the
interpreter the program embeds, without the episode extension.
"""

import math
from dataclasses import dataclass, field
from typing import Optional

__all__ = [
    "Attention", "BehaviorStatus", "BodyState", "BumperComplexPercept", "CognitiveModel", "CoreCommands", "CoreInput",
    "CorridorPercept", "Item", "JIndex", "Map", "MapPercept", "MismatchPercept", "MissionBehavior", "MissionStatus",
    "ModelContext", "ModelParams", "NearestObstacle", "NoveltyPercept", "ObstacleComplexPercept", "OdometryFrame",
    "OdometryPoint", "OtherPayload", "ParameterCommand", "Point", "Pose2", "PossibleImpact", "Random", "RobotFrame",
    "RobotPoint", "SimpleBehavior", "SonarScanPercept", "WallPercept", "WorldFrame", "WorldPoint",
]


# --- frames and points (cera/geometry.hpp) ---------------------------------------------------

class RobotFrame:
    """x forward, y left, origin at the robot's centre, at a given moment."""
    name = "robot"
    code = 1.0  # its value in the "frame" dimension of a J-index


class OdometryFrame:
    """Where dead reckoning started (the start pose), fixed: the core layer's frame."""
    name = "odometry"
    code = 2.0


class WorldFrame:
    """The simulator's: only ground truth and metrics know it; a model never sees it."""
    name = "world"
    code = 3.0


class Point(tuple):
    """A point given in a frame: (x, y). Points of one frame add displacements and subtract to a
    displacement (a plain (dx, dy) tuple); mixing frames raises TypeError."""

    __slots__ = ()
    frame = None

    def __new__(cls, x, y):
        if cls is Point:
            raise TypeError("cera.Point is abstract: use RobotPoint or OdometryPoint")
        return tuple.__new__(cls, (float(x), float(y)))

    @property
    def x(self):
        return self[0]

    @property
    def y(self):
        return self[1]

    def _displacement(self, other, op):
        if isinstance(other, Point):
            if type(other) is not type(self):
                raise TypeError(f"{type(self).__name__} {op} {type(other).__name__}: the points are in different frames "
                                "(a Pose2 moves a point from one frame to the other)")
            return other
        dx, dy = other
        return float(dx), float(dy)

    def __add__(self, displacement):
        if isinstance(displacement, Point):
            self._displacement(displacement, "+")
            raise TypeError(f"{type(self).__name__} + {type(displacement).__name__}: a point adds a displacement, "
                            "not a point")
        dx, dy = self._displacement(displacement, "+")
        return type(self)(self[0] + dx, self[1] + dy)

    def __sub__(self, other):
        if isinstance(other, Point):
            self._displacement(other, "-")
            return (self[0] - other[0], self[1] - other[1])
        dx, dy = self._displacement(other, "-")
        return type(self)(self[0] - dx, self[1] - dy)

    def distance_to(self, other):
        dx, dy = self - self._displacement(other, "distance_to")
        return math.hypot(dx, dy)

    def __repr__(self):
        return f"{type(self).__name__}({self[0]!r}, {self[1]!r})"


class RobotPoint(Point):
    __slots__ = ()
    frame = RobotFrame


class OdometryPoint(Point):
    __slots__ = ()
    frame = OdometryFrame


class WorldPoint(Point):
    __slots__ = ()
    frame = WorldFrame


RobotFrame.point = RobotPoint
OdometryFrame.point = OdometryPoint
WorldFrame.point = WorldPoint
_FRAMES = {f.code: f for f in (RobotFrame, OdometryFrame, WorldFrame)}


@dataclass(slots=True, frozen=True)
class Pose2:
    """The robot's pose in the odometry frame (X_OR): moves points between the two frames."""

    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0

    @property
    def position(self):
        return OdometryPoint(self.x, self.y)

    def to_odometry(self, p):
        if not isinstance(p, RobotPoint):
            raise TypeError(f"Pose2.to_odometry: expected a RobotPoint, got {type(p).__name__}")
        c, s = math.cos(self.theta), math.sin(self.theta)
        return OdometryPoint(self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1])

    def to_robot(self, p):
        if not isinstance(p, OdometryPoint):
            raise TypeError(f"Pose2.to_robot: expected an OdometryPoint, got {type(p).__name__}")
        c, s = math.cos(self.theta), math.sin(self.theta)
        dx, dy = p[0] - self.x, p[1] - self.y
        return RobotPoint(c * dx + s * dy, -s * dx + c * dy)


# --- content items -----------------------------------------------------------------------------

@dataclass(slots=True, frozen=True)
class JIndex:
    """A context index (J, CJ, I or CI): referents (x, y, z) (the first is the primary one), a
    timestamp in ms or None, and named dimensions (among them "frame"). Read-only, as items
    and their payloads are: an item that stays among the winners shows the same index and
    payload objects step after step (only the Item, with its activation, is new)."""

    referents: tuple = ()
    time_ms: Optional[int] = None
    dimensions: dict = field(default_factory=dict)

    @property
    def frame(self):
        """RobotFrame, OdometryFrame or WorldFrame; None when the index does not say."""
        return _FRAMES.get(self.dimensions.get("frame"))

    def referent(self, frame, i=0):
        """The i-th referent as a point of `frame`; ValueError when the index is in another frame
        (or says none) or has no such referent (cera::referent_in)."""
        if self.dimensions.get("frame") != frame.code:
            said = self.frame.name if self.frame else "unnamed"
            raise ValueError(f"referent({frame.__name__}): the J-index is in the {said} frame")
        if not 0 <= i < len(self.referents):
            raise ValueError(f"referent: the J-index has {len(self.referents)} referents, asked for #{i}")
        r = self.referents[i]
        return frame.point(r[0], r[1])


@dataclass(slots=True)
class Item:
    """A content item as the core layer sees it, with its activation when it was handed out."""

    id: int
    type: str              # the C++ type's name, e.g. "novelty_mission_percept"
    signal: str            # "none", "match", "mismatch" or "novelty"
    activation: float
    salience: float
    created_ms: int
    expires_ms: int
    producer: str
    provenance: tuple      # the ids of the items it was made from
    index: JIndex
    payload: object        # one of the payload classes below


@dataclass(slots=True, frozen=True)
class NoveltyPercept:
    """An unexplored direction found by scanning the map. J: towards it."""
    target: OdometryPoint
    bearing: float
    path_distance_m: float
    unknown_cells: int
    robot: OdometryPoint


@dataclass(slots=True, frozen=True)
class WallPercept:
    """A wall seen by the sonars. J: midpoint; left/right referents: the endpoints."""
    a: OdometryPoint
    b: OdometryPoint
    support: int


@dataclass(slots=True, frozen=True)
class CorridorPercept:
    axis_a: OdometryPoint
    axis_b: OdometryPoint
    width_m: float


@dataclass(slots=True, frozen=True)
class NearestObstacle:
    point: RobotPoint      # in the robot frame of sensed_from
    distance_m: float
    bearing: float
    sensed_from: Pose2


@dataclass(slots=True, frozen=True)
class PossibleImpact:
    point: RobotPoint      # in the robot frame of sensed_from
    distance_m: float
    time_to_impact_s: float
    approaching: bool
    sensed_from: Pose2


@dataclass(slots=True, frozen=True)
class MismatchPercept:
    """A sensory predictor's signal: a sonar reading differs from its prediction."""
    transducer: int
    predicted_m: float
    measured_m: float      # inf: no echo where one was expected
    sensed_from: Pose2


@dataclass(slots=True, frozen=True)
class BumperComplexPercept:
    panels: tuple
    front: bool
    left_angle: float
    right_angle: float
    sensed_from: Pose2


@dataclass(slots=True, frozen=True)
class ObstacleComplexPercept:
    points: tuple          # RobotPoints in the robot frame of sensed_from
    transducers: tuple
    nearest_m: float
    sensed_from: Pose2


@dataclass(slots=True, frozen=True)
class SonarScanPercept:
    ranges_m: tuple        # per transducer; inf: nothing seen
    sensed_from: Pose2
    scan: int


@dataclass(slots=True, frozen=True)
class BodyState:
    pose: Pose2
    v: float
    w: float
    time_ms: int


@dataclass(slots=True, frozen=True)
class MissionBehavior:
    kind: str              # "explore_towards"
    target: OdometryPoint
    from_attention: bool


@dataclass(slots=True, frozen=True)
class SimpleBehavior:
    kind: str              # "go_to", "evade_bump", "avoid_obstacle", "stop"
    priority: str          # "mission", "avoidance", "reflex"
    target: OdometryPoint
    speed: float
    back_off_m: float
    turn_rad: float
    mission_behavior: int
    stimulus_ms: int
    planned_from: Pose2


@dataclass(slots=True, frozen=True)
class BehaviorStatus:
    behavior: int
    mission_behavior: int
    kind: str
    outcome: str
    planned_from: Pose2


@dataclass(slots=True, frozen=True)
class MissionStatus:
    """The mission's progress (goal accomplishment): outcome "started", "completed", "aborted",
    "preempted" or "failed"."""
    mission_behavior: int
    outcome: str
    target: OdometryPoint
    known_area_m2: float


@dataclass(slots=True, frozen=True)
class OtherPayload:
    """A type with no class of its own here: its traced fields."""
    fields: dict


class Map:
    """The robot's own map (a log-odds occupancy grid in the odometry frame). `log_odds` is a
    read-only numpy array indexed [iy, ix] (row 0 at the origin's y); 0 is unknown."""

    __slots__ = ("log_odds", "resolution", "origin", "free_log_odds", "occupied_log_odds", "robot", "known_free_m2")

    def __init__(self, log_odds, resolution, origin, free_log_odds, occupied_log_odds, robot, known_free_m2):
        self.log_odds = log_odds
        self.resolution = resolution
        self.origin = origin
        self.free_log_odds = free_log_odds
        self.occupied_log_odds = occupied_log_odds
        self.robot = robot                 # the robot's pose when the map was taken
        self.known_free_m2 = known_free_m2

    @property
    def shape(self):
        return self.log_odds.shape

    def free(self):
        """Boolean array: the cells the map calls free."""
        return self.log_odds < self.free_log_odds

    def occupied(self):
        return self.log_odds > self.occupied_log_odds

    def unknown(self):
        return (self.log_odds >= self.free_log_odds) & (self.log_odds <= self.occupied_log_odds)

    def cell_at(self, p):
        """(ix, iy) of an OdometryPoint, or None outside the grid."""
        if not isinstance(p, OdometryPoint):
            raise TypeError(f"Map.cell_at: expected an OdometryPoint, got {type(p).__name__}")
        ix = math.floor((p[0] - self.origin[0]) / self.resolution)
        iy = math.floor((p[1] - self.origin[1]) / self.resolution)
        height, width = self.log_odds.shape
        return (ix, iy) if 0 <= ix < width and 0 <= iy < height else None

    def center_of(self, ix, iy):
        return OdometryPoint(self.origin[0] + (ix + 0.5) * self.resolution, self.origin[1] + (iy + 0.5) * self.resolution)


@dataclass(slots=True)
class MapPercept:
    map: Map
    robot: Pose2
    known_free_m2: float


@dataclass(slots=True)
class CoreInput:
    """What reaches the core layer each core period."""

    now_ms: int
    pose: Pose2                 # the robot's own (odometry) estimate
    explicit_content: list      # this cycle's winners, highest first (Items)
    signals: list               # mismatch/novelty items among them
    behaviors: list             # mission and simple behaviors in progress
    goal_reports: list          # mission status items since the last cycle
    map: Optional[Map]          # the latest map, None before the first


# --- what a model answers ------------------------------------------------------------------------

@dataclass(slots=True)
class Attention:
    """Where attention points: a contextual J-index in the odometry frame."""

    target: OdometryPoint
    location_weight: float = 1.0
    time_weight: float = 0.0
    kernel_scale_m: float = 2.0   # relevance halves at this distance
    reason: str = ""              # which rule produced it (traced)


@dataclass(slots=True)
class ParameterCommand:
    """A workspace parameter command: each field that is not None is set."""

    item_threshold: Optional[float] = None
    processor_threshold: Optional[float] = None
    decay_rate_per_s: Optional[float] = None
    capacity: Optional[int] = None
    winners_per_cycle: Optional[int] = None
    item_ttl_ms: Optional[int] = None


@dataclass(slots=True)
class CoreCommands:
    """A model's answer; every field None: keep the current context."""

    attention: Optional[Attention] = None
    physical: Optional[ParameterCommand] = None
    mission: Optional[ParameterCommand] = None


# --- the model and its context ---------------------------------------------------------------------

class ModelParams:
    """A model's parameters from the scenario's <params>. A model reads each one it knows with
    get(); one the scenario gives that the model never reads is an error (bad input)."""

    def __init__(self, values):
        self._values = dict(values)
        self._used = {}

    def get(self, name, default):
        value = float(self._values.get(name, default))
        self._used[name] = value
        return value

    def __contains__(self, name):
        return name in self._values


class Random:
    """The model's own stream of the episode's seeded generator (cranium::Random): the only
    randomness a model may use, so that an episode stays a pure function of its seed."""

    __slots__ = ("_uniform", "_normal", "_below", "_next_u64", "seed")

    def __init__(self, functions, seed):
        self._uniform, self._normal, self._below, self._next_u64 = functions
        self.seed = seed

    def uniform(self, lo=0.0, hi=1.0):
        """Uniform in [lo, hi)."""
        return self._uniform(float(lo), float(hi))

    def normal(self, mean=0.0, sd=1.0):
        return self._normal(float(mean), float(sd))

    def bernoulli(self, p):
        return self._uniform(0.0, 1.0) < p

    def below(self, n):
        """Uniform integer in [0, n); n > 0."""
        if n <= 0:
            raise ValueError(f"Random.below: expected n > 0, got {n}")
        return self._below(int(n))

    def choice(self, sequence):
        return sequence[self.below(len(sequence))]

    def next_u64(self):
        return self._next_u64()


@dataclass(slots=True)
class ModelContext:
    params: ModelParams
    random: Random


class CognitiveModel:
    """The base of a Python cognitive model. Subclasses implement step(core_input) ->
    CoreCommands, and may implement state() -> {name: number} (shown in the video's overlay
    and traced each core cycle). The constructor takes the ModelContext."""

    def __init__(self, ctx):
        self.ctx = ctx

    def step(self, core_input):
        raise NotImplementedError(f"{type(self).__name__}.step")

    def state(self):
        return {}
