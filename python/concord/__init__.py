"""Concord: consensus control of multi-agent systems under constraints.

The Python door to the C++ toolkit (docs/python.md):

* ``concord.riccati.care/dare`` and ``concord.lqr/dlqr`` (python-control's order);
* ``concord.sdp.solve`` (SDPA files or numpy blocks);
* ``concord.gains.load/save`` and ``concord.design`` (Theorem 2.1, LQR consensus);
* ``concord.online`` (controllers stepped on numpy arrays) and
  ``concord.robotarium`` (the Robotarium's barrier certificates);
* ``concord.simulate`` (a problem file run in process).

Bad arguments raise TypeError or ValueError naming the argument and the rule;
a solver that ends without an answer returns its status.
"""

from . import _concord
from ._concord import riccati, sdp, __version__
from . import gains, design, online, robotarium
from ._lqr import lqr, dlqr, LqrTuple
from ._simulate import simulate

__all__ = ["riccati", "sdp", "gains", "design", "online", "robotarium", "lqr", "dlqr", "LqrTuple",
           "simulate", "__version__"]
