"""hybrid: the runtime — robot model, plants, controllers, supervisor, trajectories, simulator.

Heavy modules load on first use, so ``import hybrid`` stays cheap.
"""

from importlib import import_module

__all__ = ["Robot", "Supervisor", "Command", "Saturation", "load_trajectory", "simulate", "SimulationResult"]

_HOME = {
    "Robot": "hybrid.robot.model",
    "Supervisor": "hybrid.supervisor",
    "Command": "hybrid.supervisor",
    "Saturation": "hybrid.actuation",
    "load_trajectory": "hybrid.plan.format",
    "simulate": "hybrid.sim.simulator",
    "SimulationResult": "hybrid.sim.result",
}


def __getattr__(name: str):
    if name in _HOME:
        return getattr(import_module(_HOME[name]), name)
    raise AttributeError(f"module 'hybrid' has no attribute {name!r}")
