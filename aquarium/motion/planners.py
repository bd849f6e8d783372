"""The steering planners' names: light to import, since the command line lists them before
anything compiles (:mod:`aquarium.motion.steering` implements them)."""

PLANNERS = ("lookahead", "greedy")
