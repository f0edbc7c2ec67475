"""The readable text reports of rvcomp's results, in a chosen unit system.

Each result's ``summary(units=...)`` and the matching ``rvcomp`` command print
the same text: the command only adds its files and notices. A report takes the
result and a :class:`rvcomp.display.DisplayUnits` (``--units``), and formats
every number through :mod:`rvcomp.display`.

Modules: :mod:`~rvcomp.reports.simulation` (``simulate``),
:mod:`~rvcomp.reports.targeting` (``compensate``, the miss, the closed form),
:mod:`~rvcomp.reports.studies` (``montecarlo``, ``sweep``, ``trade``),
:mod:`~rvcomp.reports.tables` (``table``), :mod:`~rvcomp.reports.paper`
(``paper``, ``verify``).
"""

__all__: list = []
