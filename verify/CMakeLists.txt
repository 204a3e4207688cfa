# Monte Carlo verification over core types only: per-step records, containment statistics with
# Clopper-Pearson intervals, and the per-cell summary. It never sees an estimator or a scenario
# (the trial loop that drives an Estimator lives in suites/), so it depends on bb::core alone.
bb_add_library(verify
  SOURCES
    src/clopper_pearson.cc
    src/quantile.cc
    src/step_record.cc
    src/summarize.cc
  DEPS bb::core Boost::headers fmt::fmt)
