"""vehicle_ss: random vibration of road vehicles in state space.

Build a vehicle (:func:`tractor_semitrailer`, :func:`quarter_car`,
:func:`half_car`, or :func:`build_vehicle`), choose a road
(:func:`paper_road`, :class:`BandLimitedRoad`, :class:`FirstOrderRoad`,
:func:`iso8608`), and ask for its :func:`random_response` at a speed in m/s
(:func:`kmh` converts). SI units throughout.
"""

from . import active as _active
from . import comfort as _comfort
from . import covariance as _covariance
from . import files as _files
from . import frequency as _frequency
from . import friction as _friction
from . import metrics as _metrics
from . import modal as _modal
from . import optimize as _optimize
from . import plotting as _plotting
from . import presets as _presets
from . import profiles as _profiles
from . import road as _road
from . import statespace as _statespace
from . import spectrum as _spectrum
from . import stability as _stability
from . import study as _study
from . import sweeps as _sweeps
from . import systems as _systems
from . import timedomain as _timedomain
from . import vehicle as _vehicle
from .active import *  # noqa: F401,F403
from .comfort import *  # noqa: F401,F403
from .covariance import *  # noqa: F401,F403
from .files import *  # noqa: F401,F403
from .frequency import *  # noqa: F401,F403
from .friction import *  # noqa: F401,F403
from .metrics import *  # noqa: F401,F403
from .modal import *  # noqa: F401,F403
from .optimize import *  # noqa: F401,F403
from .plotting import *  # noqa: F401,F403
from .presets import *  # noqa: F401,F403
from .profiles import *  # noqa: F401,F403
from .road import *  # noqa: F401,F403
from .statespace import *  # noqa: F401,F403
from .spectrum import *  # noqa: F401,F403
from .stability import *  # noqa: F401,F403
from .study import *  # noqa: F401,F403
from .sweeps import *  # noqa: F401,F403
from .systems import *  # noqa: F401,F403
from .timedomain import *  # noqa: F401,F403
from .vehicle import *  # noqa: F401,F403

__version__ = "0.1.0"

__all__ = [
    name
    for module in (_active, _comfort, _covariance, _files, _frequency, _friction, _metrics, _modal, _optimize, _plotting, _presets, _profiles, _road, _spectrum, _statespace, _stability, _study, _sweeps, _systems, _timedomain, _vehicle)
    for name in module.__all__
]
