bb_add_library(core
  SOURCES
    src/belief.cc
    src/box.cc
    src/containment.cc
    src/control.cc
    src/ellipsoid.cc
    src/ellipsoidal_intersector.cc
    src/householder_ql.cc
    src/instruction_set.cc
    src/interval_box.cc
    src/intersection_status.cc
    src/linalg.cc
    src/linear_model.cc
    src/mersenne_twister.cc
    src/minkowski.cc
    src/mvee.cc
    src/noise_bound.cc
    src/psd_factor.cc
    src/number_text.cc
    src/params.cc
    src/polynomial_roots.cc
    src/quote.cc
    src/random.cc
    src/smooth_map.cc
    src/sparse_linear_model.cc
    src/step_clock.cc
    src/step_status.cc
    src/strip_intersector.cc
    src/symmetric_eigen.cc
    src/text_file.cc
    src/system_model.cc
    src/triangular_solve.cc
  DEPS Eigen3::Eigen fmt::fmt Boost::headers)

# The instruction-set check runs before anything else, so it is compiled for the baseline of the
# architecture (cmake/BbArch.cmake), and every executable that links bb::core links it in: its
# start-up constructor is referenced by nothing else.
set_source_files_properties(src/instruction_set.cc PROPERTIES COMPILE_OPTIONS "${BB_ARCH_BASELINE}")
target_include_directories(bb_core PRIVATE ${BB_GENERATED_DIR})
target_link_options(bb_core INTERFACE "LINKER:--undefined=bb_refuse_cpu_without_build_features")
