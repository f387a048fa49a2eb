# The forkride image for `snakemake --software-deployment-method apptainer`: the pinned run-time and
# workflow packages, forkride itself, and the system libraries and font the PDF is drawn with, so that
# no host package is needed. Build from the repository's top folder:
#   docker build -f workflow/Dockerfile -t forkride/forkride:0.1.0 .
# The Snakefile's `container:` line names this image; push it to your registry under that name, or
# change the line to where you push it (an apptainer .sif path works too).
FROM python:3.11-slim-bookworm

# Pango for WeasyPrint, DejaVu Sans for the report and its figures (the byte-identical PDF needs both:
# Debian 12 ships pango 1.50 and DejaVu 2.37)
RUN apt-get update \
    && apt-get install -y --no-install-recommends libpango-1.0-0 libpangoft2-1.0-0 fonts-dejavu-core \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /opt/forkride
COPY requirements/ requirements/
RUN pip install --no-cache-dir --disable-pip-version-check -r requirements/workflow.txt
COPY pyproject.toml README.md LICENSE ./
COPY scripts/ scripts/
RUN pip install --no-cache-dir --disable-pip-version-check --no-deps .

ENV MPLBACKEND=Agg
CMD ["forkride", "--help"]
