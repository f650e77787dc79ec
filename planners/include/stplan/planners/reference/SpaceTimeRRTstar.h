#pragma once

#include <ompl/base/Planner.h>
#include <ompl/util/RandomNumbers.h>

#include <memory>

#include "stplan/ompl_ext/SelfValidatingPlanner.h"

namespace stplan::planners
{
OMPL_CLASS_FORWARD(SpaceTimeRRTstar);

/** \brief ST-RRT*, registered as `STRRTstar` (and `STRRTstar+TESDF`): the space-time RRT* of Grothe, Hartmann,
    Orthey and Toussaint (ICRA 2022), written for stplan's state-time space, where a state's velocity is the chord
    of the motion that reaches it. It minimizes the arrival time.

    Two trees grow towards each other: one forward in time from the start, one backward in time from goal states
    (the goal position at sampled arrival times). Samples are drawn in a time bound that grows in batches: the bound
    starts at `initial_time_bound_factor` times the shortest travel time after the start and is multiplied by
    `time_bound_factor` after every `batch_size` samples without a solution, up to 1e7 s after the start, each new
    bound bringing new goal states. A sample's time is drawn conditionally, within the times at which it can be reached from the start and
    can reach the goal by the bound, both at vMax per axis. Each iteration extends one tree towards the sample (at
    most `range`, in the space-time distance |dp| + vMax |dt|) from its nearest vertex that can reach it, or be
    reached from it, within the per-axis speed limit, and then greedily connects the other tree to the new vertex
    (at most 10000 extensions, looking at the termination condition every 64); the trees alternate. A connection is a solution; after the first, the bound is the best arrival time, the
    vertices that cannot lead to an earlier arrival are pruned (in the start tree: time plus the shortest travel
    time to the goal; in the goal tree: the arrival of their goal state), and the search goes on improving until
    the termination condition.

    Every edge is checked with the exact motion validator before it is added, and the returned path is checked
    again. Without a solution, the path to the start-tree vertex nearest the goal is returned as an approximate
    solution (its distance to the goal as the difference); with only the start, nothing is returned (TIMEOUT).
    Requires a stplan::spaces::StateTimeSpace and a stplan::ext::StateTimeGoalRegion; obstacles are the motion
    validator's business.

    @par External documentation
    F. Grothe, V. N. Hartmann, A. Orthey, M. Toussaint, ST-RRT*: Asymptotically-Optimal Bidirectional Motion
    Planning through Space-Time, ICRA 2022. */
class SpaceTimeRRTstar : public ompl::base::Planner, public ext::SelfValidatingPlanner
{
public:
    explicit SpaceTimeRRTstar(const ompl::base::SpaceInformationPtr &si);
    ~SpaceTimeRRTstar() override;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    void getPlannerData(ompl::base::PlannerData &data) const override;
    void clear() override;

    /** \brief The longest extension, in |dp| + vMax |dt| (m), in [0.05, 1000] (range). */
    void setRange(double range);
    double getRange() const { return range_; }
    /** \brief Samples per batch before the time bound grows, in [1, 1000000] (batch_size). */
    void setBatchSize(int size);
    int getBatchSize() const { return batchSize_; }
    /** \brief Growth of the time bound after a batch, in (1, 100] (time_bound_factor). */
    void setTimeBoundFactor(double factor);
    double getTimeBoundFactor() const { return timeBoundFactor_; }
    /** \brief The first time bound over the shortest travel time, in [1, 100] (initial_time_bound_factor). */
    void setInitialTimeBoundFactor(double factor);
    double getInitialTimeBoundFactor() const { return initialTimeBoundFactor_; }

    /** \brief Arrival time of the best solution of the last solve, s after its start (+inf without one). */
    double getBestArrival() const;
    /** \brief Wall-clock time from the last solve's start to its first solution, s (+inf without one); also the
        PlannerData property `first_solution_time_s`, which OMPL's Benchmark records per run. */
    double getFirstSolutionSeconds() const;
    /** \brief Arrival time of the last solve's first solution, s after its start (+inf without one). */
    double getFirstArrival() const;
    /** \brief Solutions the last solve found (each earlier than the one before). */
    int getSolutionCount() const;
    /** \brief Live vertices in the two trees after the last solve. */
    std::size_t getVertexCount() const;

private:
    struct Search;
    std::unique_ptr<Search> search_;

    double range_{3.0};
    int batchSize_{256};
    double timeBoundFactor_{2.0};
    double initialTimeBoundFactor_{2.0};
    ompl::RNG rng_;
};
}  // namespace stplan::planners
