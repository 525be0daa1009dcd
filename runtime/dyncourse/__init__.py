"""dyncourse's student runtime: what a student's environment installs.

It holds the tools the course's notebooks use -- :func:`simulate`, :class:`Event`, :class:`Model`,
the input checks (``validation``) and the plotting helpers -- the interactive widgets
(``dyncourse.widgets``) and the formative :func:`check`, which judges a student's function from the
public check data released with each assignment.  It holds no implementation of any graded function
and no catalogued mistake: those, the case generators and the grader live on the instructor side
(the ``dyncourse-instructor`` distribution), which never reaches a student's machine.
"""

from .formative import CheckFailed, check
from .model import Model, Parameter, State
from .simulate import Event, SimulationResult, simulate

__all__ = ["CheckFailed", "Event", "Model", "Parameter", "SimulationResult", "State", "check", "simulate"]

__version__ = "0.2.0"
