"""Time integration of implicit index-1 DAEs: variable-order BDF with events and breakpoints."""

from hitecc.integrate.bdf import BDFStepper
from hitecc.integrate.dense import BdfDense
from hitecc.integrate.driver import IntegrationStats, IntegratorOptions, initial_step, integrate
from hitecc.integrate.events import crossed, locate_crossing
from hitecc.integrate.problem import DAEProblem

__all__ = [
    "BDFStepper", "BdfDense", "DAEProblem", "IntegrationStats", "IntegratorOptions", "crossed",
    "initial_step", "integrate", "locate_crossing",
]
