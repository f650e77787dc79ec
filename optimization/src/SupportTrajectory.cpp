#include "stplan/optimization/SupportTrajectory.h"

#include <algorithm>
#include <cmath>

#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::optimization
{
using spaces::StateTimeSpace;

namespace
{
/** A state-time path's states' field(state) at time t: linear between states, held beyond the path's ends. */
template <class Field>
Eigen::Vector2d interpolateAt(const ompl::geometric::PathGeometric &path, double t, Field field)
{
    const std::size_t n = path.getStateCount();
    const auto *first = path.getState(0)->as<StateTimeSpace::StateType>();
    if (t <= first->time())
        return field(*first);
    for (std::size_t i = 0; i + 1 < n; ++i)
    {
        const auto *a = path.getState(i)->as<StateTimeSpace::StateType>();
        const auto *b = path.getState(i + 1)->as<StateTimeSpace::StateType>();
        if (t <= b->time())
        {
            const double dt = b->time() - a->time();
            const double s = dt > 0.0 ? (t - a->time()) / dt : 1.0;
            return field(*a) + s * (field(*b) - field(*a));
        }
    }
    return field(*path.getState(n - 1)->as<StateTimeSpace::StateType>());
}
}  // namespace

Eigen::Vector2d SupportTrajectory::positionAt(const ompl::geometric::PathGeometric &path, double t)
{
    return interpolateAt(path, t, [](const StateTimeSpace::StateType &s) { return s.position(); });
}

Eigen::Vector2d SupportTrajectory::annotatedVelocityAt(const ompl::geometric::PathGeometric &path, double t)
{
    return interpolateAt(path, t, [](const StateTimeSpace::StateType &s) { return s.velocity(); });
}

SupportTrajectory SupportTrajectory::fromPath(const ompl::geometric::PathGeometric &path, double timeStep,
                                              int slackSteps)
{
    if (!(timeStep > 0.0) || slackSteps < 0)
        throw world::Exception("SupportTrajectory: the time step must be positive and the slack steps >= 0");
    SupportTrajectory support;
    const std::size_t n = path.getStateCount();
    if (n == 0)
        return support;
    const double t0 = path.getState(0)->as<StateTimeSpace::StateType>()->time();
    const double t1 = path.getState(n - 1)->as<StateTimeSpace::StateType>()->time();
    const double duration = t1 - t0;
    if (duration > 0.0 && !(duration / timeStep + slackSteps + 2.0 <= static_cast<double>(MAX_STATES)))
        throw world::Exception("SupportTrajectory: the path's duration over the time step, plus the slack, is more than "
                        "100000 support states");
    support.times_.push_back(t0);
    if (duration > 0.0)
    {
        // F intervals: F - 1 of length dt and a last one in [dt/2, 3 dt/2).
        const long intervals = std::max(1L, std::lround(duration / timeStep));
        for (long i = 1; i < intervals; ++i)
            support.times_.push_back(t0 + static_cast<double>(i) * timeStep);
        support.times_.push_back(t1);
    }
    support.inputEndIndex_ = support.times_.size() - 1;
    if (duration > 0.0)
        for (int j = 1; j <= slackSteps; ++j)
            support.times_.push_back(t1 + j * timeStep);
    for (double t : support.times_)
        support.positions_.push_back(positionAt(path, t));
    const std::size_t m = support.times_.size();
    support.velocities_.assign(m, Eigen::Vector2d::Zero());
    for (std::size_t i = 0; i + 1 < m; ++i)
        support.velocities_[i] =
            (support.positions_[i + 1] - support.positions_[i]) / (support.times_[i + 1] - support.times_[i]);
    if (m > 1)
        support.velocities_[m - 1] = support.velocities_[m - 2];
    return support;
}

ompl::geometric::PathGeometric SupportTrajectory::toPath(const ompl::base::SpaceInformationPtr &si) const
{
    ompl::geometric::PathGeometric path(si);
    const std::size_t m = times_.size();
    const double vMax = si->getStateSpace()->as<StateTimeSpace>()->getVMax();
    ompl::base::State *state = si->allocState();
    for (std::size_t i = 0; i < m; ++i)
    {
        const Eigen::Vector2d velocity = velocities_[i].cwiseMax(-vMax).cwiseMin(vMax);
        state->as<StateTimeSpace::StateType>()->set(positions_[i], velocity, times_[i]);
        path.append(state);
    }
    si->freeState(state);
    return path;
}
}  // namespace stplan::optimization
