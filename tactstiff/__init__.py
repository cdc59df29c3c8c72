"""tactstiff: executable analysis of Son, Monteverde & Howe (1996),
*Tactile Sensing and Stiffness Control with Multifingered Hands*.

Modules follow the paper: :mod:`~tactstiff.params` (every constant), :mod:`~tactstiff.friction`
(Sec. 2), :mod:`~tactstiff.grasp` and :mod:`~tactstiff.stiffness` (Sec. 3),
:mod:`~tactstiff.tactile` (Sec. 4.2), :mod:`~tactstiff.simulation`, :mod:`~tactstiff.insertion`
and :mod:`~tactstiff.budget` (Sec. 5). :mod:`~tactstiff.studies` computes each figure's and
table's data, :mod:`~tactstiff.plots` draws it, :mod:`~tactstiff.pipeline` writes it, and
:mod:`~tactstiff.claims` holds every number the paper states next to its reproduction.
Importing the package is cheap: sympy derivations run on first use.
"""

__version__ = "0.1.0"
