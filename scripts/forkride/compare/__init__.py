"""Comparison across suppliers: the table, ranking, verdicts and data quality; the parametric study.

- :mod:`forkride.compare.table`       the comparison table, ranking, verdicts, quality items
- :mod:`forkride.compare.parametric`  stiffness and damping sweeps, k x c comfort maps (paper model)
- :mod:`forkride.compare.uncertainty` each tire's standard uncertainty of k and c
- :mod:`forkride.compare.robust`      the Monte Carlo over the test track
- :mod:`forkride.compare.ranking`     P(rank) and tie groups from the Monte Carlo scores
"""

__all__ = ["COLUMNS", "FLOAT_COLUMNS", "INT_COLUMNS", "LIST_COLUMNS", "REFERENCE", "TEXT_COLUMNS",
           "comparison_rows", "quality_items", "ranked_scores", "table_columns", "verdicts"]


def __getattr__(name):
    """The table's names, imported on first use: the ranking jobs import :mod:`forkride.compare.robust`
    without the table's imports."""
    if name in __all__:
        from forkride.compare import table

        return getattr(table, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
