"""The README's wanderlust model in Python: attends to the first novelty it sees.

    cera run --model python:python/examples/wanderlust.py:Wanderlust
    python3 python/examples/wanderlust.py [SECONDS]   # an episode (30 s) from Python

Everything a model sees is in the odometry frame; a NoveltyPercept's target is an
OdometryPoint, as an Attention's target must be.
"""

import cera


class Wanderlust(cera.CognitiveModel):
    """attends to the first novelty it sees"""

    def __init__(self, ctx):
        super().__init__(ctx)
        self.reach_m = ctx.params.get("reach_m", 3.0)  # <params reach_m="..."/> in a scenario

    def step(self, core_input):
        for item in core_input.signals:  # this cycle's novelty and mismatch winners
            if isinstance(item.payload, cera.NoveltyPercept):  # attend to novelty percepts only
                return cera.CoreCommands(attention=cera.Attention(
                    target=item.payload.target, kernel_scale_m=self.reach_m, reason="wanderlust"))
        return cera.CoreCommands()  # empty: keep the current context


if __name__ == "__main__":
    import sys

    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 30.0
    r = cera.run(None, model=Wanderlust, **{"run.duration_s": seconds, "video.enabled": False})
    print(r.status, r.metrics["coverage_final"], r.out_dir)
