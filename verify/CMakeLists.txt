# Verification over core types only: per-step records, containment statistics with Clopper-Pearson
# intervals, the per-cell summary, and the budgeted search over the cube that falsification uses
# (NLopt). It never sees an estimator or a scenario (the trial loop that drives an Estimator and
# the falsification problem live in suites/), so of the project it depends on bb::core alone.
#
# Two libraries over one include folder: the statistics (bb::verify), which the conformance suite
# and so every plugin's test links, and the search (bb::verify_search), the only part that needs
# NLopt.
bb_add_library(verify
  SOURCES
    src/clopper_pearson.cc
    src/noise_check.cc
    src/quantile.cc
    src/step_record.cc
    src/summarize.cc
    src/timing_histogram.cc
  DEPS bb::core Boost::headers fmt::fmt)
bb_add_library(verify_search
  SOURCES
    src/falsify.cc
  DEPS bb::core fmt::fmt NLopt::nlopt)
