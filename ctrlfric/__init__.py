"""ctrlfric: friction-aware rest-to-rest design for flexible systems.

A python-control extension implementing "Desensitized control of vibratory
systems with friction: linear programming approach" (Optimal Control
Applications and Methods, 2004).
"""

from importlib.metadata import version as _version

from . import config, paper, plant, plots
from .baseline import rigid_body_pulse
from .batch import design_sweep, sweep_grid
from .chain import MassSpringChain, mass_spring_chain
from .compare import PulseComparison, compare_pulse_designs
from .constraints import SlewRate, StateBound, deflection_limit, velocity_limit
from .design import design_fixed_time, design_rest_to_rest, rigid_translation
from .energy import residual_energy
from .equivalent import equivalent_control, stuck_intervals
from .exceptions import (
                         CtrlfricError,
                         InfeasibleError,
                         ModelError,
                         NonCollocatedError,
                         SamplingWarning,
                         SolverError,
                         VerificationError,
                         VerificationWarning,
)
from .friction import Friction
from .manoeuvre import Manoeuvre
from .plots import residual_energy_plot
from .pulses import PulseSequence
from .quantize import QuantizedInput
from .refine import RefinedDesign, refine
from .result import DesignResult
from .robust import RangeRobustness
from .sensitivity import SensitivityModel, augment_sensitivity
from .simulate import FrictionResponseData, simulate_friction
from .sweep import residual_energy_sweep
from .switching import SwitchingMap, classify_region, switching_map
from .tradeoff import RobustTradeoff, robust_tradeoff

__version__ = _version("ctrlfric")

__all__ = [
    "MassSpringChain", "mass_spring_chain", "Friction",
    "design_rest_to_rest", "rigid_translation", "DesignResult", "Manoeuvre",
    "design_fixed_time", "StateBound", "SlewRate", "deflection_limit", "velocity_limit",
    "equivalent_control", "stuck_intervals",
    "simulate_friction", "FrictionResponseData", "residual_energy",
    "PulseSequence", "QuantizedInput", "rigid_body_pulse", "refine", "RefinedDesign",
    "compare_pulse_designs", "PulseComparison", "switching_map", "SwitchingMap",
    "classify_region", "augment_sensitivity", "SensitivityModel",
    "residual_energy_sweep", "residual_energy_plot", "RangeRobustness",
    "design_sweep", "sweep_grid",
    "robust_tradeoff", "RobustTradeoff",
    "CtrlfricError", "ModelError", "NonCollocatedError", "InfeasibleError", "SolverError",
    "VerificationError", "VerificationWarning", "SamplingWarning",
    "config", "paper", "plant", "plots",
]
