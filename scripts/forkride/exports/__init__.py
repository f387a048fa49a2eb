"""Accelerometer exports: readers (:mod:`forkride.exports.readers`) and writers (:mod:`forkride.exports.writers`).

The writers are re-exported here (``exports.write_uff``); the readers are imported from their package.
"""

from forkride.exports.writers import write_delimited, write_pulse, write_uff

__all__ = ["write_delimited", "write_pulse", "write_uff"]
