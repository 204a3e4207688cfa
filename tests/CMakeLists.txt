add_subdirectory(support)
add_subdirectory(core)
add_subdirectory(estimators)
add_subdirectory(envs)
add_subdirectory(policies)
add_subdirectory(verify)
add_subdirectory(reports)
add_subdirectory(suites)
add_subdirectory(cli)
add_subdirectory(conformance)
add_subdirectory(sparse)

# The benchmark program must keep running (a smoke test on the smallest size, on the closed loop and
# on the trial loop; it measures nothing and enforces no ratio: speed targets are read from full
# bb_bench runs, see docs/benchmarks.md).
if(TARGET bb_bench)
  add_test(NAME bench_smoke
           COMMAND bb_bench "--benchmark_filter=/n:2$|^loop/|^trial-loop/" --benchmark_min_time=0.001)
endif()
add_subdirectory(install)
