"""vehicle_ss: random vibration of road vehicles in state space.

Build a vehicle (:func:`tractor_semitrailer`, :func:`quarter_car`,
:func:`half_car`, or :func:`build_vehicle`), choose a road
(:func:`paper_road`, :class:`BandLimitedRoad`, :class:`FirstOrderRoad`,
:func:`iso8608`), and ask for its :func:`random_response` at a speed in m/s
(:func:`kmh` converts). SI units throughout.
"""

from . import covariance, metrics, modal, presets, road, statespace, vehicle
from .covariance import *  # noqa: F401,F403
from .metrics import *  # noqa: F401,F403
from .modal import *  # noqa: F401,F403
from .presets import *  # noqa: F401,F403
from .road import *  # noqa: F401,F403
from .statespace import *  # noqa: F401,F403
from .vehicle import *  # noqa: F401,F403

__version__ = "0.1.0"

__all__ = (
    covariance.__all__
    + metrics.__all__
    + modal.__all__
    + presets.__all__
    + road.__all__
    + statespace.__all__
    + vehicle.__all__
)
