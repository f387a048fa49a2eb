"""Comparison across suppliers: the table, ranking, verdicts and data quality; the parametric study.

- :mod:`forkride.compare.table`       the comparison table, ranking, verdicts, quality items
- :mod:`forkride.compare.parametric`  stiffness and damping sweeps, k x c comfort maps
"""

from forkride.compare.table import COLUMNS, REFERENCE, comparison_rows, quality_items, ranking, verdicts

__all__ = ["COLUMNS", "REFERENCE", "comparison_rows", "quality_items", "ranking", "verdicts"]
