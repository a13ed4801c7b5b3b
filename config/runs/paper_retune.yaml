# paper_nominal (the paper's arm and gains) for 30 s, to retune live:
#   adaptarm launch config/stacks/paper_live.yaml --set run=config/runs/paper_retune.yaml
extends: paper_nominal.yaml
scenario: ../scenarios/paper_retune.yaml
