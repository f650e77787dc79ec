#include "stplan/planners/frontend/StateTimeAStar.h"

#include <ompl/base/PlannerData.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>

#include "SearchTreeData.h"
#include "frontend/SliceArchive.h"
#include "frontend/TimedGraphAStar.h"
#include "stplan/ompl_ext/StateTimeValidityChecker.h"
#include "stplan/planners/PlanningQuery.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

namespace
{
/** With goal_reach = disc, GoalReached may aim for the disc of this fraction of the goal tolerance around the goal
    (well inside the tolerance, so that the closed loop's own goal test is met with room to spare). */
constexpr double GOAL_REACH_FRACTION = 0.5;
using CostMode = StateTimeAStar::CostMode;
using PlacementScore = StateTimeAStar::PlacementScore;
using detail::TimedGraphAStar;
using Node = TimedGraphAStar::Node;
using Primitive = TimedGraphAStar::Primitive;

/** The motion primitives of PlaceNode: P headings, each at `speeds` speeds (full speed, vMax on the longer axis,
    times k / speeds, k = speeds..1), times Q durations up to maxDuration, then Q waits when allowed. Without waits,
    only the headings that make progress along the query's start-goal line are kept. */
std::vector<Primitive> motionPrimitives(int headings, int speeds, int durations, double maxDuration, bool allowWait,
                                        double vMax, const Eigen::Vector2d &startToGoal)
{
    std::vector<Primitive> primitives;
    const double pi = std::acos(-1.0);
    for (int j = 0; j < headings; ++j)
    {
        const double angle = 2.0 * pi * j / headings;
        const Eigen::Vector2d heading(std::cos(angle), std::sin(angle));
        const double fullSpeed = vMax / std::max(std::abs(heading.x()), std::abs(heading.y()));
        const bool progresses = startToGoal.dot(heading) > 1e-12;
        if (!progresses && !allowWait)
            continue;
        for (int k = speeds; k >= 1; --k)
            for (int q = 1; q <= durations; ++q)
                primitives.push_back(
                    {heading * (fullSpeed * k / speeds), maxDuration * q / durations, heading, progresses});
    }
    if (allowWait)
        for (int q = 1; q <= durations; ++q)
            primitives.push_back(
                {Eigen::Vector2d::Zero(), maxDuration * q / durations, Eigen::Vector2d::Zero(), false});
    return primitives;
}

/** The values of a string parameter and what each stands for. */
template <typename T, std::size_t N>
using Choices = std::array<std::pair<const char *, T>, N>;

const Choices<CostMode, 4> COST_MODES{{{"navi_gate", CostMode::NAVI_GATE},
                                       {"navi_distance", CostMode::NAVI_DISTANCE},
                                       {"navi_clearance", CostMode::NAVI_CLEARANCE},
                                       {"time", CostMode::TIME}}};
const Choices<PlacementScore, 2> PLACEMENT_SCORES{
    {{"paper", PlacementScore::PAPER}, {"progress", PlacementScore::PROGRESS}}};
/** goal_reach: whether GoalReached may aim at the goal disc. */
const Choices<bool, 2> GOAL_REACHES{{{"point", false}, {"disc", true}}};

/** The value text names among choices; throws stplan::world::Exception "ST-FE: PARAMETER must be A, B or C, not TEXT".
 */
template <typename T, std::size_t N>
T parseChoice(const char *parameter, const std::string &text, const Choices<T, N> &choices)
{
    std::string names;
    for (std::size_t i = 0; i < N; ++i)
    {
        if (text == choices[i].first)
            return choices[i].second;
        names += (i == 0 ? "" : (i + 1 == N ? " or " : ", ")) + std::string(choices[i].first);
    }
    throw world::Exception(std::string("ST-FE: ") + parameter + " must be " + names + ", not " + text);
}

/** The name of value among choices. */
template <typename T, std::size_t N>
std::string choiceName(T value, const Choices<T, N> &choices)
{
    for (const auto &[name, v] : choices)
        if (v == value)
            return name;
    return choices[0].first;
}

/** Back-tracks from node last to the start; the start keeps the robot's own state (startState), and a reached node
    gets the direct motion to the goal, arriving at goalArrival (s). */
std::shared_ptr<ompl::geometric::PathGeometric> backtrack(const ompl::base::SpaceInformationPtr &si,
                                                          const std::vector<Node> &nodes, int last, int reached,
                                                          double goalArrival, const ompl::base::State *startState,
                                                          const Eigen::Vector2d &goalPoint)
{
    std::vector<int> chain;
    for (int n = last; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent)
        chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si);
    ompl::base::State *state = si->allocState();
    for (const int n : chain)
    {
        const auto &node = nodes[static_cast<std::size_t>(n)];
        if (n == 0)
            si->copyState(state, startState);
        else
            state->as<StateTimeSpace::StateType>()->set(node.position, node.velocity, node.time);
        path->append(state);
    }
    if (reached >= 0 && goalArrival > nodes[static_cast<std::size_t>(reached)].time)
    {
        const auto &node = nodes[static_cast<std::size_t>(reached)];
        const Eigen::Vector2d velocity = (goalPoint - node.position) / (goalArrival - node.time);
        state->as<StateTimeSpace::StateType>()->set(goalPoint, velocity, goalArrival);
        path->append(state);
    }
    si->freeState(state);
    return path;
}
}  // namespace

/** The state of one planning call, kept for getPlannerData: the nodes and how the search ended. */
struct StateTimeAStar::Search
{
    std::vector<Node> nodes;
    /** States for getPlannerData, allocated on demand. */
    mutable std::vector<ompl::base::State *> states;
    int goalNode{-1};
    Eigen::Vector2d goal{0.0, 0.0};
    double goalArrival{0.0};
    ompl::base::SpaceInformationPtr si;

    ~Search()
    {
        for (auto *s : states)
            si->freeState(s);
    }
};

StateTimeAStar::StateTimeAStar(const ompl::base::SpaceInformationPtr &si)
    : ompl::base::Planner(si, "ST-FE"), sliceArchive_(std::make_unique<detail::SliceArchive>())
{
    if (!dynamic_cast<const StateTimeSpace *>(si->getStateSpace().get()))
        throw world::Exception("ST-FE: the state space must be a stplan::spaces::StateTimeSpace");
    specs_.approximateSolutions = true;
    specs_.directed = true;
    specs_.optimizingPaths = false;
    declareParam<double>("time_step", this, &StateTimeAStar::setTimeStep, &StateTimeAStar::getTimeStep,
                         "0.01:0.01:1.0");
    declareParam<double>("horizon", this, &StateTimeAStar::setHorizon, &StateTimeAStar::getHorizon, "0.5:0.5:30.0");
    declareParam<int>("headings", this, &StateTimeAStar::setHeadings, &StateTimeAStar::getHeadings, "4:4:360");
    declareParam<int>("durations", this, &StateTimeAStar::setDurations, &StateTimeAStar::getDurations, "1:1:100");
    declareParam<double>("max_duration", this, &StateTimeAStar::setMaxDuration, &StateTimeAStar::getMaxDuration,
                         "0.1:0.1:5.0");
    declareParam<std::string>("cost_mode", this, &StateTimeAStar::setCostMode, &StateTimeAStar::getCostMode,
                              "navi_gate,navi_distance,navi_clearance,time");
    declareParam<bool>("allow_wait", this, &StateTimeAStar::setAllowWait, &StateTimeAStar::getAllowWait, "0,1");
    declareParam<std::string>("placement_score", this, &StateTimeAStar::setPlacementScore,
                              &StateTimeAStar::getPlacementScore, "paper,progress");
    declareParam<double>("time_weight", this, &StateTimeAStar::setTimeWeight, &StateTimeAStar::getTimeWeight,
                         "0.:0.1:10.");
    declareParam<int>("speeds", this, &StateTimeAStar::setSpeeds, &StateTimeAStar::getSpeeds, "1:1:10");
    declareParam<std::string>("goal_reach", this, &StateTimeAStar::setGoalReach, &StateTimeAStar::getGoalReach,
                              "point,disc");
    declareParam<double>("heuristic_weight", this, &StateTimeAStar::setHeuristicWeight,
                         &StateTimeAStar::getHeuristicWeight, "1.:0.1:5.");
    declareParam<bool>("reuse_slices", this, &StateTimeAStar::setReuseSlices, &StateTimeAStar::getReuseSlices, "0,1");
}

StateTimeAStar::~StateTimeAStar() = default;

void StateTimeAStar::setReuseSlices(bool reuse)
{
    reuseSlices_ = reuse;
    if (!reuse)
        *sliceArchive_ = detail::SliceArchive();
}

void StateTimeAStar::setTimeStep(double timeStep)
{
    if (!(timeStep >= 0.01 && timeStep <= 1.0))
        throw world::Exception("ST-FE: time_step must be in [0.01, 1] s");
    if (!(horizon_ / timeStep <= MAX_SLICES))
        throw world::Exception("ST-FE: time_step must be at least horizon / 100000 s (100000 slices)");
    timeStep_ = timeStep;
}

void StateTimeAStar::setHorizon(double horizon)
{
    if (!(horizon > 0.0 && horizon <= MAX_HORIZON))
        throw world::Exception("ST-FE: horizon must be in (0, 3600] s");
    if (!(horizon / timeStep_ <= MAX_SLICES))
        throw world::Exception("ST-FE: horizon must be at most 100000 x time_step s (100000 slices)");
    horizon_ = horizon;
}

void StateTimeAStar::setHeadings(int headings)
{
    if (headings < 4 || headings > 360)
        throw world::Exception("ST-FE: headings must be in [4, 360]");
    headings_ = headings;
}

void StateTimeAStar::setDurations(int durations)
{
    if (durations < 1 || durations > 100)
        throw world::Exception("ST-FE: durations must be in [1, 100]");
    durations_ = durations;
}

void StateTimeAStar::setMaxDuration(double maxDuration)
{
    if (!(maxDuration > 0.0 && std::isfinite(maxDuration)))
        throw world::Exception("ST-FE: max_duration must be positive");
    maxDuration_ = maxDuration;
}

void StateTimeAStar::setCostMode(const std::string &mode)
{
    costMode_ = parseChoice("cost_mode", mode, COST_MODES);
}

std::string StateTimeAStar::getCostMode() const
{
    return choiceName(costMode_, COST_MODES);
}

void StateTimeAStar::setAllowWait(bool allow)
{
    allowWait_ = allow;
}

void StateTimeAStar::setPlacementScore(const std::string &score)
{
    placementScore_ = parseChoice("placement_score", score, PLACEMENT_SCORES);
}

std::string StateTimeAStar::getPlacementScore() const
{
    return choiceName(placementScore_, PLACEMENT_SCORES);
}

void StateTimeAStar::setTimeWeight(double weight)
{
    if (!(weight >= 0.0 && weight <= 100.0))
        throw world::Exception("ST-FE: time_weight must be in [0, 100] m/s");
    timeWeight_ = weight;
}

void StateTimeAStar::setHeuristicWeight(double weight)
{
    if (!(weight >= 1.0 && weight <= 5.0))
        throw world::Exception("ST-FE: heuristic_weight must be in [1, 5]");
    heuristicWeight_ = weight;
}

void StateTimeAStar::setSpeeds(int speeds)
{
    if (speeds < 1 || speeds > 10)
        throw world::Exception("ST-FE: speeds must be in [1, 10]");
    speeds_ = speeds;
}

void StateTimeAStar::setGoalReach(const std::string &reach)
{
    goalReachDisc_ = parseChoice("goal_reach", reach, GOAL_REACHES);
}

std::string StateTimeAStar::getGoalReach() const
{
    return choiceName(goalReachDisc_, GOAL_REACHES);
}

std::size_t StateTimeAStar::getNodeCount() const
{
    return search_ ? search_->nodes.size() : 0;
}

void StateTimeAStar::clear()
{
    Planner::clear();
    search_.reset();
}

void StateTimeAStar::setup()
{
    Planner::setup();
    PlanningQuery::requireChecker(*this);
}

ompl::base::PlannerStatus StateTimeAStar::solve(const ompl::base::PlannerTerminationCondition &ptc)
{
    // Every call is a fresh search from the first valid start, so the input states are read again.
    const PlanningQuery query =
        PlanningQuery::read(*this, pis_, {ompl::base::PlannerStatus::ABORT, /*fromFirstStart=*/true});
    if (query.status != ompl::base::PlannerStatus::UNKNOWN)
        return query.status;

    const double vMax = si_->getStateSpace()->as<StateTimeSpace>()->getVMax();
    const Eigen::Vector2d goal = query.goal->getGoalPosition();
    const auto *start = query.start->as<StateTimeSpace::StateType>();
    // The setters bound both; this guards the slice count against values set any other way before it is allocated.
    if (!(horizon_ > 0.0 && horizon_ <= MAX_HORIZON && horizon_ / timeStep_ <= MAX_SLICES))
    {
        OMPL_ERROR("%s: horizon %g s is out of (0, 3600] s or over %d slices of time_step %g s", getName().c_str(),
                   horizon_, MAX_SLICES, timeStep_);
        return ompl::base::PlannerStatus::ABORT;
    }
    const int sliceCount = static_cast<int>(std::ceil(horizon_ / timeStep_ - 1e-9)) + 1;
    search_ = std::make_unique<Search>();
    search_->si = si_;
    search_->goal = goal;

    // The progress rule of the motion primitives is along the query's start-goal line.
    TimedGraphAStar astar(
        si_, *query.checker->getEnvironment(),
        {vMax, timeStep_, sliceCount, costMode_, placementScore_, timeWeight_,
         goalReachDisc_ ? GOAL_REACH_FRACTION * query.goal->getThreshold() : 0.0, heuristicWeight_},
        *start, goal,
        motionPrimitives(headings_, speeds_, durations_, maxDuration_, allowWait_, vMax, goal - start->position()),
        &search_->nodes, reuseSlices_ ? sliceArchive_.get() : nullptr);
    const TimedGraphAStar::Outcome outcome = astar.run(ptc);
    builtSlices_ = astar.builtSliceCount();
    movedSlices_ = astar.movedSliceCount();
    if (reuseSlices_)
        astar.archiveSlices(sliceArchive_.get());
    search_->goalArrival = outcome.goalArrival;
    search_->goalNode = outcome.reached;
    const int last = outcome.last();
    const auto path =
        backtrack(si_, search_->nodes, last, outcome.reached, outcome.goalArrival, query.start, outcome.goalPoint);

    if (outcome.reached >= 0)
    {
        pdef_->addSolutionPath(path, false, 0.0, getName());
        return ompl::base::PlannerStatus::EXACT_SOLUTION;
    }
    const double difference = (goal - search_->nodes[static_cast<std::size_t>(last)].position).norm();
    pdef_->addSolutionPath(path, true, difference, getName());
    OMPL_DEBUG("%s: partial solution (%s) %.3f m from the goal, %zu nodes", getName().c_str(),
               outcome.timedOut ? "time out" : (outcome.horizonNode >= 0 ? "horizon" : "open list exhausted"),
               difference, search_->nodes.size());
    return ompl::base::PlannerStatus::APPROXIMATE_SOLUTION;
}

void StateTimeAStar::getPlannerData(ompl::base::PlannerData &data) const
{
    Planner::getPlannerData(data);
    if (!search_)
        return;
    auto &states = search_->states;
    const auto &nodes = search_->nodes;
    while (states.size() < nodes.size())
        states.push_back(si_->allocState());
    for (std::size_t i = 0; i < nodes.size(); ++i)
        states[i]->as<StateTimeSpace::StateType>()->set(nodes[i].position, nodes[i].velocity, nodes[i].time);
    detail::addSearchTree(data, states, search_->goalNode, [&](std::size_t i) { return nodes[i].parent; });
}
}  // namespace stplan::planners
