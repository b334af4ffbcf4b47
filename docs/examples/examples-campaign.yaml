# Every built-in example × the mrrt planner × 20 seeds (140 tasks), as in docs/benchmarks.md
# ("campaign"). Run it here with `afford campaign run examples-campaign.yaml --jobs 2`, or on
# Slurm with `afford campaign submit examples-campaign.yaml --slurm`; then `collect` and
# `report`. Results go to examples-campaign.results/ beside this file.
name: examples-mrrt
problems:
  - example: all
planners:
  - planner: mrrt
seeds: 20
time_limit: 60
