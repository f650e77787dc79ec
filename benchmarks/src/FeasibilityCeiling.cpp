#include "stplan/benchmarks/FeasibilityCeiling.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <memory>

#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/optimization/PathMetrics.h"
#include "stplan/planners/reference/SafeIntervalPlanner.h"
#include "stplan/spaces/StateTimeSpace.h"

namespace stplan::benchmarks
{
FeasibilityCeiling::FeasibilityCeiling(const scenarios::Scenario &scenario, const EvalOptions &options,
                                       Settings settings)
    : scenario_(scenario), options_(options), settings_(settings)
{
}

FeasibilityCeiling::Witness FeasibilityCeiling::search(const world::World &world, double startTime) const
{
    for (const double resolution : settings_.resolutions)
    {
        Witness witness = searchOnLattice(world, startTime, resolution);
        if (witness.feasible)
            return witness;
    }
    return {};
}

FeasibilityCeiling::Witness FeasibilityCeiling::searchOnLattice(const world::World &world, double startTime,
                                                                double resolution) const
{
    ext::StateTimeSetup::Options setupOptions;
    setupOptions.goalTolerance = options_.goalTolerance;
    setupOptions.horizon = options_.maxTime;
    ext::StateTimeSetup setup(world.boundary(), scenario_.limits, setupOptions);
    auto sipp = std::make_shared<planners::SafeIntervalPlanner>(setup.getSpaceInformation());
    sipp->setResolution(resolution);
    sipp->setDepartureStep(settings_.departureStep);
    sipp->setHorizon(options_.maxTime);
    sipp->setGoalReach("disc");
    setup.setPlanner(sipp);
    setup.getEnvironment()->setStaticObstacles(world.staticObstacles());
    const double deadline = startTime + options_.maxTime;
    setup.setObstacles(world.groundTruthWindow(startTime, deadline + 1.0));
    setup.setQuery(scenario_.start, Eigen::Vector2d::Zero(), startTime, scenario_.goal);

    Witness witness;
    if (setup.solve(ompl::base::timedPlannerTerminationCondition(settings_.timeLimit)) !=
        ompl::base::PlannerStatus::EXACT_SOLUTION)
        return witness;
    // The witness is checked again, independently of how it was found.
    const ompl::geometric::PathGeometric &path = setup.getSolutionPath();
    if (const double invalid = optimization::firstInvalidTime(path); std::isfinite(invalid))
    {
        OMPL_ERROR("ceiling: the witness of the trial at %.3f s fails the validity checks at %.3f s", startTime,
                   invalid);
        return witness;
    }
    const auto *end = path.getState(path.getStateCount() - 1)->as<spaces::StateTimeSpace::StateType>();
    if ((end->position() - scenario_.goal).norm() > options_.goalTolerance + 1e-9 || end->time() > deadline)
        return witness;
    witness.feasible = true;
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
    {
        const auto *s = path.getState(i)->as<spaces::StateTimeSpace::StateType>();
        witness.waypoints.emplace_back(s->position().x(), s->position().y(), s->time());
    }
    return witness;
}
}  // namespace stplan::benchmarks
