#include "stplan/benchmarks/ScenarioSnapshot.h"

#include "stplan/benchmarks/ClosedLoopRunner.h"
#include "stplan/ompl_ext/ConstantVelocityPredictor.h"

namespace stplan::benchmarks
{
std::vector<ScenarioSnapshot> drawSnapshots(const scenarios::Scenario &scenario, int count, std::uint64_t seed,
                                            bool oracle)
{
    const planners::PlannerRegistry registry;
    const ClosedLoopRunner runner(scenario, registry, EvalOptions());
    const ext::ConstantVelocityPredictor predictor;
    std::vector<ScenarioSnapshot> snapshots;
    snapshots.reserve(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i)
    {
        ScenarioSnapshot snapshot;
        snapshot.time = runner.drawStartTime(ClosedLoopRunner::trialSeed(seed, i));
        snapshot.start = scenario.start;
        snapshot.goal = scenario.goal;
        snapshot.obstacles = oracle ? scenario.world.groundTruthWindow(snapshot.time, snapshot.time + 40.0)
                                    : predictor.predict(scenario.world.observe(snapshot.time));
        snapshots.push_back(std::move(snapshot));
    }
    return snapshots;
}
}  // namespace stplan::benchmarks
