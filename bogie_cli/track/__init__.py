"""bogie_cli.track: the track a vehicle runs on, as functions of distance (SI units).

Modules
-------
``tables``          :class:`TrackTables`, the sampled track the engine consumes.
``alignment``       tangents, circular curves and clothoid transitions with cant; cant deficiency
                    and balancing speed.
``irregularities``  ERRI B176 and FRA spectra and seeded random-phase synthesis.
``measured``        measured-irregularity CSV files.
``build``           :func:`build_tables`, from plain values to :class:`TrackTables`.

The pydantic schema is ``bogie_cli.config.track`` (this package never imports pydantic).
"""

from bogie_cli.track.tables import TrackTables

__all__ = ["TrackTables"]
