"""Supplier colours and names, shared by the report's figures and its tables; no plotting stack.

:func:`supplier_colors` assigns each supplier a fixed colour from its position in the sorted list
of suppliers; the report uses the same mapping for its table swatches, so a supplier has one
colour in every figure and table. The paper's reference tires are always dark grey, dashed.
"""

from __future__ import annotations

from forkride.contracts import REFERENCE

REFERENCE_LABEL = "Reference (Table 1)"
REFERENCE_COLOR = "#3a3a3a"

#: Colour-blind-safe qualitative palette (Okabe & Ito 2008, plus Tol's muted set for more
#: than eight suppliers); cycled with line styles beyond that.
PALETTE = (
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#882255", "#117733",
    "#999933", "#AA4499", "#44AA99", "#332288",
)
LINESTYLES = ("-", "--", "-.", ":", (0, (6, 1.5, 1, 1.5, 1, 1.5)))


def supplier_colors(suppliers) -> dict[str, tuple[str, str]]:
    """Colour and line style per supplier: ``{supplier: (colour, linestyle)}``.

    Deterministic from the sorted set of supplier ids; the reference is dark grey, dashed.
    """
    out = {}
    ordinary = sorted({s for s in suppliers if s != REFERENCE})
    for i, s in enumerate(ordinary):
        out[s] = (PALETTE[i % len(PALETTE)], LINESTYLES[(i // len(PALETTE)) % len(LINESTYLES)])
    out[REFERENCE] = (REFERENCE_COLOR, "--")
    return out


def display_name(supplier: str) -> str:
    """Label used in figures for a supplier id."""
    return REFERENCE_LABEL if supplier == REFERENCE else str(supplier)
