"""The trivial Python model of model_overhead.py: answers nothing, as the C++ null model does."""

import cera


class Trivial(cera.CognitiveModel):
    """no modulation, from Python"""

    def step(self, core_input):
        return cera.CoreCommands()
