"""Tire identification from a dropped-wheel bounce test (paper section 2, Eq. 1-7).

- :mod:`forkride.identify.bounce`   drop-test physics and the record synthesiser (paper Eq. 1-3)
- :mod:`forkride.identify.segment`  impact segmentation, release time, free-fall high-pass corner
- :mod:`forkride.identify.methods`  the three methods: paper Eq. 5-7, impacts, waveform fit
- :mod:`forkride.identify.fit`      one drop end to end, validation trace
- :mod:`forkride.identify.combine`  repeat drops of one tire combined
"""

from forkride.identify.combine import combine_drops
from forkride.identify.fit import format_text, identify_record, validation_trace

__all__ = ["combine_drops", "format_text", "identify_record", "validation_trace"]
