bb_add_library(core
  SOURCES
    src/belief.cc
    src/box.cc
    src/ellipsoid.cc
    src/intersection.cc
    src/linalg.cc
    src/linear_model.cc
    src/minkowski.cc
    src/mvee.cc
    src/noise_bound.cc
    src/params.cc
    src/random.cc
    src/smooth_map.cc
    src/step_status.cc
    src/text_file.cc
    src/system_model.cc
  DEPS Eigen3::Eigen fmt::fmt Boost::headers)
