# The sparse (high-dimensional) track: estimators over SparseLinearModel that never form an n x n
# matrix (sm-box, kf-sparse on CHOLMOD), their registry, box noise and the trial loop.
# OpenMP: only to keep CHOLMOD's own OpenMP regions on one thread (src/kf_sparse.cc says why).
find_package(OpenMP REQUIRED COMPONENTS CXX)
bb_add_library(sparse
  SOURCES
    src/box_noise.cc
    src/kf_sparse.cc
    src/sparse_estimator.cc
    src/sparse_registry.cc
    src/sparse_sm_box.cc
    src/sparse_track.cc
  DEPS bb::core CHOLMOD::cholmod OpenMP::OpenMP_CXX fmt::fmt Boost::headers)
