"""Drivers: the decision stack and any other driving policy behind one slot (``base.Driver``)."""

from asildrive.drivers.base import Driver, driver_decision
from asildrive.drivers.registry import DRIVERS, UnknownDriverError, make_driver, register
from asildrive.drivers.stack import StackConfig, StackDriver

__all__ = [
    "DRIVERS",
    "Driver",
    "StackConfig",
    "StackDriver",
    "UnknownDriverError",
    "driver_decision",
    "make_driver",
    "register",
]
