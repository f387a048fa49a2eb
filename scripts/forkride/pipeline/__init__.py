"""Workflow glue: one function per Snakemake job and the records they exchange.

- :mod:`forkride.pipeline.suppliers`   the data folder: which entries are suppliers, strict-mode problems
- :mod:`forkride.pipeline.manifest`    one supplier's manifest and export files, validated
- :mod:`forkride.pipeline.safe_yaml`   the bounded, plain-YAML loader of the manifests
- :mod:`forkride.pipeline.stages`      the stages (fit a tire position, ride a load case)
- :mod:`forkride.pipeline.quality`     plausibility flags
- :mod:`forkride.pipeline.provenance`  hashes, versions, configuration
- :mod:`forkride.pipeline.jsonio`      deterministic JSON and CSV writing, atomic writes
- :mod:`forkride.pipeline.configcheck` the config's types and ranges, and --config overrides
"""
