stplan_add_library(optimization
    # Timed-ESDF: the analytic field over discs and polygons, and the grid-backed one
    src/AnalyticTimedEsdf.cpp
    src/GridTimedEsdf.cpp
    # GP prior and support states
    src/GpPrior.cpp
    src/SupportTrajectory.cpp
    src/PathMetrics.cpp
    # Ceres residuals, one per file (private headers in src/factors/)
    src/factors/GpPriorFactor.cpp
    src/factors/PointObstacleFactor.cpp
    src/factors/SweptObstacleFactor.cpp
    src/factors/ChordObstacleFactor.cpp
    src/factors/VelocityLimitFactor.cpp
    src/factors/SegmentSpeedFactor.cpp
    src/factors/BoundaryFactor.cpp
    src/factors/EndPointFactor.cpp
    src/factors/StackedFactor.cpp
    # the minimizer for the chain of support states
    src/ChainLevenbergMarquardt.cpp
    # the MAP problem
    src/TrajectoryOptimizer.cpp
)
target_include_directories(stplan_optimization PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Ceres stays private: no public header includes it (the residuals live in src/factors/).
target_link_libraries(stplan_optimization
    PUBLIC stplan::ompl_ext stplan::spaces ompl::ompl Eigen3::Eigen
    PRIVATE Ceres::ceres stplan_warnings)
