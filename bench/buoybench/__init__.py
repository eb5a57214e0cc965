"""buoybench: `make bench`, the paper's numerical results regenerated with buoyplan.

Layout (see bench/README.md):
  config       what is run: sweeps, budgets, the paper's quoted figures
  scenarios    scenario files derived from examples/, and solve-time estimates
  running      one solver process per run, the re-check, the plan summary
  recorded     the runs of an earlier bench read back from its results directory
  verdicts     each claim of the paper, its tolerance, and the function that decides it
  geometry     measurements of a plan (turning, lap axis, distance to the buoy served)
  sections/    one module per figure or part of the page
  page         the page's head and tail, runs.json and bench.json
  bench        the driver: run (or read back) every section's runs, then write the page
  cli          the command line of bench/run.py
"""
