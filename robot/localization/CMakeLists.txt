# Localization: point-to-line scan matching on the wall map, a sliding window solved with
# Ceres (SuiteSparse), lost detection and recovery by correlative search; scan-to-scan odometry.
cobot_library(cobot_localization
  SRCS segment_index.cc distance_field.cc correlative_search.cc scan.cc scan_matcher.cc
       scan_odometry.cc localizer.cc
  DEPS cobot_common Eigen3::Eigen
  PRIVATE_DEPS Ceres::ceres)
