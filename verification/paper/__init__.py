"""The paper's punch tools in both methods (mirrors :mod:`hybrid.paper`):
:mod:`~verification.paper.compare` the agreement measures of two punch results,
:mod:`~verification.paper.catalogue` the paper's catalogue of extreme cases through both
methods (``python -m verification catalogue``), :mod:`~verification.paper.report` the
verification report. The generic Nitsche layer and the scenes import none of it."""
