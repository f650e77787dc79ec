#pragma once

#include <Eigen/Core>

namespace stplan::optimization
{
/** \brief A Timed-ESDF: a Euclidean signed distance field over the workspace with a time key (Zhu et al., Section
    V-B), answering the two queries the back end's obstacle factors need.

    - distance(p, t): the signed distance from p to the nearest obstacle at time t, minus that obstacle's safe
      distance (for a moving disc: |p - o_k(t)| - C_s; for a static polygon: its signed distance minus its margin),
      so that a negative value is a collision. This is the paper's d(s, t).
    - sweptDistance(p, v, t, duration): the same for the robot's segment p + v s, s in [0, duration], against the
      obstacles over [t, t + duration]: the distance behind the paper's extended velocity obstacle VO(t_i, t_i+1),
      which guards the motion between two support states and not only the states themselves.

    Both return +inf (with zero gradients) when no obstacle exists at all, so that a hinge on them is inactive.
    Implementations are immutable after construction and may be queried from several threads. */
class TimedEsdf
{
public:
    virtual ~TimedEsdf() = default;

    /** \brief d(p, t) in m. If gradient is not null it receives the gradient with respect to p (dimensionless). */
    virtual double distance(const Eigen::Vector2d &p, double t, Eigen::Vector2d *gradient) const = 0;

    /** \brief The swept distance of the robot segment p + v s, s in [0, duration] (duration in s, >= 0), against the
        obstacles over [t, t + duration], in m. Gradients with respect to p (dimensionless) and v (s) are written to
        the non-null pointers. */
    virtual double sweptDistance(const Eigen::Vector2d &p, const Eigen::Vector2d &v, double t, double duration,
                                 Eigen::Vector2d *gradientPosition, Eigen::Vector2d *gradientVelocity) const = 0;

    /** \brief distance(p, t) where it is below bound; elsewhere any value >= bound, with zero gradient. A hinge at
        bound needs nothing more, and a field may then skip every obstacle that cannot come closer than bound. This
        default answers exactly. */
    virtual double distanceBelow(const Eigen::Vector2d &p, double t, double bound, Eigen::Vector2d *gradient) const
    {
        (void)bound;
        return distance(p, t, gradient);
    }

    /** \brief sweptDistance() where it is below bound; elsewhere any value >= bound, with zero gradients. This default
        answers exactly. */
    virtual double sweptDistanceBelow(const Eigen::Vector2d &p, const Eigen::Vector2d &v, double t, double duration,
                                      double bound, Eigen::Vector2d *gradientPosition,
                                      Eigen::Vector2d *gradientVelocity) const
    {
        (void)bound;
        return sweptDistance(p, v, t, duration, gradientPosition, gradientVelocity);
    }
};
}  // namespace stplan::optimization
