#pragma once

#include <Eigen/Core>
#include <vector>

#include "stplan/world/DynamicEnvironment.h"
#include "stplan/world/MovingObstacles.h"
#include "stplan/world/StaticObstacles.h"
#include "stplan/world/WorkspaceBoundary.h"

namespace stplan::planners::detail
{
/** \brief One obstacle as the velocity-obstacle construction sees it from the robot at one instant. */
struct VelocityObstacle
{
    /** Obstacle centre minus robot position, m. */
    Eigen::Vector2d relativePosition{0.0, 0.0};
    /** Obstacle velocity, m/s: the apex of its velocity obstacle. */
    Eigen::Vector2d velocity{0.0, 0.0};
    /** Combined radius (the safe distance plus any margin), m. */
    double radius{0.0};
};

/** \brief Choice of a velocity outside the union of time-horizon velocity obstacles (Fiorini and Shiller 1998; for
    a holonomic robot the generalized velocity obstacle of Wilkie et al. 2009 is the same set), closest to a
    preferred velocity, inside the per-axis speed box, and keeping the next control period inside the workspace.

    The velocity obstacle of obstacle i over the time horizon tau is the set of robot velocities v for which
    min over s in [0, tau] of |(p - o_i) + (v - w_i) s| < r_i; membership is tested exactly with that clamped
    quadratic. The closest admissible velocity lies at the preferred velocity, on one VO boundary (a leg of the
    truncated cone or its cut-off circle) or where two boundaries meet; those candidates (projections of the
    preferred velocity onto every boundary, pairwise intersections of the legs of the nearest obstacles) plus a
    polar grid over the speed box are tested and the closest admissible one wins. When every candidate is inside
    some velocity obstacle, the one with the smallest penalty 1 / (time to collision) + |v - preferred| / vMax
    (the penalty of van den Berg et al.'s RVO, normalised) is taken instead. */
class VelocitySelection
{
public:
    struct Options
    {
        /** Speed limit per axis, m/s. */
        double vMax{1.8};
        /** Time horizon tau of the velocity obstacles, s. */
        double timeHorizon{2.0};
        /** The robot holds the velocity this long (the control period), s: its end must stay in the workspace. */
        double stepDuration{0.1};
        /** At most this many of the nearest obstacles contribute pairwise leg intersections. */
        int pairwiseObstacles{12};
        /** Headings of the polar candidate grid. */
        int gridHeadings{24};
        /** Speed rings of the polar candidate grid. */
        int gridSpeeds{4};
    };

    /** \brief The obstacles present at time t as seen from position p, with their velocities over [t, t + window]
        (s, positive) and radius plus margin (m). Obstacles whose velocity obstacle cannot meet the speed box within
        the time horizon are left out. */
    static std::vector<VelocityObstacle> collect(const world::MovingObstacles &obstacles, const Eigen::Vector2d &p,
                                                 double t, double margin, double window, const Options &options);

    /** \brief True when v lies inside the obstacle's velocity obstacle over the horizon (s). */
    static bool inside(const VelocityObstacle &obstacle, const Eigen::Vector2d &v, double horizon);

    /** \brief The chosen velocity; *admissible tells whether it is outside every velocity obstacle. Static
        polygons are velocity obstacles too: v is admissible only if the straight motion p + v s, s in [0, tau],
        stays clear of them (and, with the other candidates, the next control period must at least be clear). */
    static Eigen::Vector2d select(const std::vector<VelocityObstacle> &obstacles, const Eigen::Vector2d &preferred,
                                  const world::WorkspaceBoundary &boundary,
                                  const world::StaticObstacles &staticObstacles, const Eigen::Vector2d &p,
                                  const Options &options, bool *admissible);

    /** \brief One step of a velocity-obstacle follower (VO, DC's channel follower): the velocity select() chooses
        from p at time t (s) among the environment's obstacles, collected over duration (s, the control period,
        also the options' stepDuration) with their radii plus margin (m), closest to preferred (m/s). */
    static Eigen::Vector2d selectAvoiding(const world::DynamicEnvironment &environment,
                                          const Eigen::Vector2d &preferred, const Eigen::Vector2d &p, double t,
                                          double duration, double margin, const Options &options);
};
}  // namespace stplan::planners::detail
