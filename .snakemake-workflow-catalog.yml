# Read by the Snakemake workflow catalog.
usage:
  mandatory-flags:
    desc: >-
      None. Put one folder per supplier (drop-test exports and a supplier.yaml, see README "Adding a
      supplier") under raw_data/ and adapt config.yaml; every key is described in the README's
      Configuration section and in workflow/schemas/config.schema.yaml. The workflow profile
      profiles/default sets 2 cores; profiles/slurm runs it on SLURM (--workflow-profile profiles/slurm).
    flags: ""
  software-stack-deployment:
    conda: true
    apptainer: true
    apptainer+conda: true
  report: true
