find_package(Boost 1.74 REQUIRED COMPONENTS serialization)

# Suites: the suite-file schema, its expansion into cells, the trial loop that drives an Estimator
# over a Trajectory, the threaded runner and the conversion of a run into a Report. The one library
# that sees every other one. Also the falsification problem (decision space, objective, search) and
# the data-file writer for its counterexamples. And the closed-loop episode: a policy acting on a
# task from an estimator's belief (or the raw observation), checked step by step.
bb_add_library(suites
  SOURCES
    src/belief_env.cc
    src/block_runner.cc
    src/closed_loop.cc
    src/closed_loop_episodes.cc
    src/closed_loop_runner.cc
    src/closed_loop_setup.cc
    src/closed_loop_stats.cc
    src/data_file_text.cc
    src/falsification.cc
    src/falsification_space.cc
    src/launcher_environment.cc
    src/memory_estimate.cc
    src/outcome_archive.cc
    src/parallel_for.cc
    src/plugin_loader.cc
    src/ppo_trainer.cc
    src/read_suite_file.cc
    src/runner.cc
    src/suite_file.cc
    src/suite_report.cc
    src/suite_trial.cc
    src/trial.cc
    src/validate.cc
    src/version.cc
  DEPS bb::core bb::yaml bb::estimators bb::envs bb::verify bb::verify_search bb::policies
       bb::reports yaml-cpp Threads::Threads Boost::serialization ${CMAKE_DL_LIBS})

# Suite runs across MPI ranks (work_group.h): MPI's collectives when the build has MPI, else a
# single process that refuses to be started as several.
if(BB_MPI)
  target_sources(bb_suites PRIVATE src/mpi_work_group.cc)
  target_link_libraries(bb_suites PRIVATE MPI::MPI_CXX)
else()
  target_sources(bb_suites PRIVATE src/single_process_work_group.cc)
endif()
target_compile_definitions(bb_suites PRIVATE BB_VERSION="${PROJECT_VERSION}")

# The git commit, for policy files and results: a header regenerated at every build (rewritten
# only when the commit changes).
set(BB_GIT_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/bb_git_commit.h)
add_custom_target(bb_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${BB_GIT_COMMIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteGitCommit.cmake
  BYPRODUCTS ${BB_GIT_COMMIT_HEADER}
  VERBATIM)
add_dependencies(bb_suites bb_git_commit)
target_include_directories(bb_suites PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
