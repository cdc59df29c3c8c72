"""tactstiff: executable analysis of Son, Monteverde & Howe (1996),
*Tactile Sensing and Stiffness Control with Multifingered Hands*.

Modules follow the paper: :mod:`~tactstiff.params` (every constant), :mod:`~tactstiff.friction`
(Sec. 2), :mod:`~tactstiff.figures` (one function per figure), :mod:`~tactstiff.io`
(atomic writes). Importing the package is cheap: sympy derivations run on first use.
"""

__version__ = "0.1.0"
