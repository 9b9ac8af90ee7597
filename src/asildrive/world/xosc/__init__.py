"""ASAM OpenSCENARIO 1.3 files to and from our scenario model (``asildrive scenario``).

:mod:`.write` turns a named scenario, resolved for a seed, into an ``.xosc`` file (built with
``scenariogeneration``) and its road network into an ``.xodr`` file (SUMO's ``netconvert
--opendrive-output``); :mod:`.read` reads an ``.xosc`` (``lxml``, validated against the
OpenSCENARIO schema that ``scenariogeneration`` ships) back into a :class:`Scenario`, from the
standard elements only; :mod:`.environment` maps our weather presets to the standard's
environment and back. The subset both sides speak is in :data:`.read.SUBSET`.
"""

from asildrive.errors import UserError


class XoscMissingError(UserError):
    """``scenario import`` / ``export`` without the ``xosc`` extra installed."""


def require() -> None:
    """A one-line error unless scenariogeneration and lxml are installed."""
    try:
        import lxml.etree  # noqa: F401
        import scenariogeneration  # noqa: F401
    except ImportError:
        raise XoscMissingError(
            "OpenSCENARIO needs scenariogeneration and lxml: pip install 'asildrive[xosc]'"
        ) from None
