"""pbdvr from Python: robot programming by demonstration (J. Aleotti, 2006).

The library stages of the ``pbdvr`` command line with NumPy arrays in and out: sessions and
their tables, demonstrations, filtering, equalization, distance matrix, average link (SciPy
linkage matrix), STFT and vector quantization, HMMs, the learning pipeline (``learn``), NURBS
curves, robot-ready trajectories, robot kinematics and simulation, grasp classification and the
chapter 6 statistics. Errors raise :class:`pbdvr.Error` (a ``ValueError``) with pbdvr's one-line
message. Stage options are dicts of the CLI's keys, e.g. ``{"hmm.states": 10}``;
``pbdvr.options("learn")`` lists them.

From a build tree: ``PYTHONPATH=build/python python3 -c "import pbdvr"``.
"""

from ._pbdvr import *  # noqa: F401,F403
from ._pbdvr import Error, UsageError, __version__  # noqa: F401
