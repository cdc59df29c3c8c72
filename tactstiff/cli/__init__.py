"""The command-line interface, ``python -m tactstiff <command> --help``.

:mod:`.app` builds the parser and runs :func:`main`; the commands live by paper section in
:mod:`.geometry` (Secs 2-3: ``limit``, ``stiffness-error``), :mod:`.touch` (Sec. 4.2:
``locate``, ``touch-error``), :mod:`.control` (Sec. 5: ``simulate``, ``stiffness-limit``,
``budget``, ``design``) and :mod:`.outputs` (the pipeline and the committed data:
``figures``, ``sensitivity``, ``design-robustness``, ``check-data``, ``claims``,
``readme``, ``config``); :mod:`.arguments` holds the option types they share.
"""

from __future__ import annotations

from .app import build_parser, main
from .arguments import UNITS, UsageError
from .outputs import DataMismatch

__all__ = ["UNITS", "DataMismatch", "UsageError", "build_parser", "main"]
