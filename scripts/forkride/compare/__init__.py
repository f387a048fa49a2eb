"""Comparison across suppliers: the table, ranking, verdicts and data quality; the parametric study.

- :mod:`forkride.compare.table`       the comparison table, ranking, verdicts, quality items
- :mod:`forkride.compare.parametric`  stiffness and damping sweeps, k x c comfort maps (paper model)
- :mod:`forkride.compare.uncertainty` each tire's standard uncertainty of k and c
- :mod:`forkride.compare.robust`      the Monte Carlo over the test track, P(rank), tie groups
"""

from forkride.compare.table import (COLUMNS, LIST_COLUMNS, REFERENCE, comparison_rows, quality_items, ranked_scores,
                                    verdicts)

__all__ = ["COLUMNS", "LIST_COLUMNS", "REFERENCE", "comparison_rows", "quality_items", "ranked_scores", "verdicts"]
