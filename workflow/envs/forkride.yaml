# The jobs' environment for `snakemake --software-deployment-method conda` (--sdm conda): third-party
# packages only, all from conda-forge. forkride itself comes from the workflow's own scripts/ folder
# (the Snakefile puts it on PYTHONPATH), so the environment is the same wherever the workflow sits
# (--conda-prefix, a module of another workflow, --containerize). Versions are those of the locks in
# requirements/runtime.txt, which tests/test_deploy.py keeps in step. Pango, fontconfig and DejaVu Sans
# are what WeasyPrint draws the report with; no system package is needed.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - numpy=2.4.6
  - scipy=1.17.1
  - pandas=3.1.2
  - matplotlib-base=3.11.2
  - pyuff=2.5.8
  - pyyaml=6.0.4
  - jsonschema=4.26.0
  - jinja2=3.1.6
  - weasyprint=70.0
  - pango
  - fontconfig
  - font-ttf-dejavu
