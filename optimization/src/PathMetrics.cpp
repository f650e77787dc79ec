#include "stplan/optimization/PathMetrics.h"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "stplan/optimization/SupportTrajectory.h"
#include "stplan/spaces/StateTimeSpace.h"

namespace stplan::optimization
{
using spaces::StateTimeSpace;

double meanSquaredAcceleration(const ompl::geometric::PathGeometric &path, const Eigen::Vector2d &startVelocity,
                               double timeStep, double endTime)
{
    const std::size_t n = path.getStateCount();
    if (n < 2 || !(timeStep > 0.0))
        return 0.0;
    const double t0 = path.getState(0)->as<StateTimeSpace::StateType>()->time();
    const double t1 = std::min(endTime, path.getState(n - 1)->as<StateTimeSpace::StateType>()->time());
    if (!(t1 > t0))
        return 0.0;
    std::vector<double> times;
    for (double t = t0; t < t1 - 1e-9; t = t0 + static_cast<double>(times.size()) * timeStep)
        times.push_back(t);
    times.push_back(t1);
    double sum = 0.0;
    Eigen::Vector2d previous = startVelocity;
    Eigen::Vector2d from = SupportTrajectory::positionAt(path, times[0]);
    for (std::size_t k = 0; k + 1 < times.size(); ++k)
    {
        const Eigen::Vector2d to = SupportTrajectory::positionAt(path, times[k + 1]);
        const Eigen::Vector2d velocity = (to - from) / (times[k + 1] - times[k]);
        sum += ((velocity - previous) / timeStep).squaredNorm();
        previous = velocity;
        from = to;
    }
    return sum / static_cast<double>(times.size() - 1);
}

double firstInvalidTime(const ompl::geometric::PathGeometric &path)
{
    const auto &si = path.getSpaceInformation();
    const std::size_t n = path.getStateCount();
    for (std::size_t i = 0; i < n; ++i)
    {
        const double t = path.getState(i)->as<StateTimeSpace::StateType>()->time();
        if (!si->isValid(path.getState(i)))
            return t;
        if (i + 1 < n && !si->checkMotion(path.getState(i), path.getState(i + 1)))
            return t;
    }
    return std::numeric_limits<double>::infinity();
}
}  // namespace stplan::optimization
