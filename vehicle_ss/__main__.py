"""``python -m vehicle_ss``: the same as the ``vehicle-ss`` command."""

from .cli import main

raise SystemExit(main())
