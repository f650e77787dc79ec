// stplan_path_check: an independent check of every registered planner's output.
//
// For N random queries on a scenario (a snapshot at a random time, the obstacles observed then and predicted at
// constant velocity, a random start clear of them, at rest or moving, and a random goal, as the closed loop and
// `stplan bench` set a query up), every planner from PlannerRegistry::withDefaults() (or --planner) is created
// through the registry, solved under a small stated budget, and every segment of every solution it leaves in the
// problem definition is checked by IndependentSegmentCheck, which shares no code with the exact motion validator.
// For the OMPL planners (a ValidatedPlanner around OMPL's own), the raw inner planner is also run on the same query
// and its output checked the same way, so that the table shows both what the guard lets through and what it cuts.

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "IndependentSegmentCheck.h"
#include "stplan/ompl_ext/StateTimeGoalRegion.h"
#include "stplan/ompl_ext/StateTimeMotionValidator.h"
#include "stplan/ompl_ext/StateTimeSetup.h"
#include "stplan/ompl_ext/ValidatedPlanner.h"
#include "stplan/planners/PlannerRegistry.h"
#include "stplan/planners/wrappers/OptimizingPlanner.h"
#include "stplan/scenarios/ScenarioCatalog.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/ConstantVelocityPredictor.h"
#include "stplan/world/Exception.h"

namespace stplan::benchmarks
{
namespace
{
namespace ob = ompl::base;
namespace og = ompl::geometric;
using spaces::StateTimeSpace;
using Check = IndependentSegmentCheck;

const char *USAGE =
    "usage: stplan_path_check [--scenario NAME|PATH] [--planner P1,P2,...] [--queries N] [--seed S]\n"
    "                         [--time-limit S] [--sampling-time-limit S] [--horizon S] [--query-seed X]\n"
    "                         [--first I] [--no-raw] [--print N] [--csv FILE] [--rejections FILE]\n"
    "                         [--progress N] [--data DIR] [--verbose]\n"
    "Checks every segment every planner returns on N random queries with a check written apart from the exact\n"
    "motion validator (time forward, speed per axis, workspace, moving discs exact and sampled at 1 ms, static\n"
    "polygons). Defaults: --scenario sim, every registered planner, --queries 100000, --seed 1, --time-limit 0.1\n"
    "(planners built on ST-FE, Straight, WG, VO, DC), --sampling-time-limit 0.005 (OMPL's planners and their\n"
    "+TESDF variants), --horizon 5, --print 5.\n";

/** The command line of the tool. */
struct ToolOptions
{
    std::string scenario{"sim"};
    std::vector<std::string> planners;
    long long queries{100000};
    long long first{0};
    std::uint64_t seed{1};
    std::optional<std::uint64_t> querySeed;
    double timeLimit{0.1};
    double samplingTimeLimit{0.005};
    double horizon{5.0};
    double goalTolerance{0.3};
    bool raw{true};
    int print{5};
    long long progress{1000};
    std::string csv;
    std::string rejections;
    std::string data{STPLAN_DATA_DIR};
    bool verbose{false};
    bool help{false};
};

std::vector<std::string> splitList(const std::string &text)
{
    std::vector<std::string> items;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ','))
        if (!item.empty())
            items.push_back(item);
    return items;
}

/** A whole number in [low, high], or InputError naming the option. */
long long parseWhole(const std::string &option, const std::string &text, long long low, long long high)
{
    std::size_t used = 0;
    long long value = 0;
    try
    {
        value = std::stoll(text, &used);
    }
    catch (const std::exception &)
    {
        used = 0;
    }
    if (used != text.size() || text.empty() || value < low || value > high)
        throw world::InputError(option + ": must be a whole number in [" + std::to_string(low) + ", " +
                                std::to_string(high) + "], got '" + text + "'");
    return value;
}

std::uint64_t parseSeed(const std::string &option, const std::string &text)
{
    std::size_t used = 0;
    unsigned long long value = 0;
    try
    {
        value = std::stoull(text, &used, 0);
    }
    catch (const std::exception &)
    {
        used = 0;
    }
    if (used != text.size() || text.empty() || text[0] == '-')
        throw world::InputError(option + ": must be an unsigned 64-bit number, got '" + text + "'");
    return value;
}

/** A number in (0, high], or InputError naming the option. */
double parsePositive(const std::string &option, const std::string &text, double high)
{
    std::size_t used = 0;
    double value = 0.0;
    try
    {
        value = std::stod(text, &used);
    }
    catch (const std::exception &)
    {
        used = 0;
    }
    if (used != text.size() || !std::isfinite(value) || value <= 0.0 || value > high)
        throw world::InputError(option + ": must be a number in (0, " + std::to_string(high) + "], got '" + text + "'");
    return value;
}

ToolOptions parseOptions(const std::vector<std::string> &arguments)
{
    ToolOptions options;
    for (std::size_t i = 0; i < arguments.size(); ++i)
    {
        const std::string &key = arguments[i];
        if (key == "--no-raw")
        {
            options.raw = false;
            continue;
        }
        if (key == "--help")
        {
            options.help = true;
            continue;
        }
        if (key == "--verbose")
        {
            options.verbose = true;
            continue;
        }
        if (i + 1 >= arguments.size())
            throw world::InputError(key + ": needs a value (or is unknown)\n" + USAGE);
        const std::string &value = arguments[++i];
        if (key == "--scenario")
            options.scenario = value;
        else if (key == "--planner")
            options.planners = splitList(value);
        else if (key == "--queries")
            options.queries = parseWhole(key, value, 1, 1000000000);
        else if (key == "--first")
            options.first = parseWhole(key, value, 0, 1000000000000);
        else if (key == "--seed")
            options.seed = parseSeed(key, value);
        else if (key == "--query-seed")
            options.querySeed = parseSeed(key, value);
        else if (key == "--time-limit")
            options.timeLimit = parsePositive(key, value, 3600.0);
        else if (key == "--sampling-time-limit")
            options.samplingTimeLimit = parsePositive(key, value, 3600.0);
        else if (key == "--horizon")
            options.horizon = parsePositive(key, value, 3600.0);
        else if (key == "--print")
            options.print = static_cast<int>(parseWhole(key, value, 0, 1000000));
        else if (key == "--progress")
            options.progress = parseWhole(key, value, 1, 1000000000);
        else if (key == "--csv")
            options.csv = value;
        else if (key == "--rejections")
            options.rejections = value;
        else if (key == "--data")
            options.data = value;
        else
            throw world::InputError(key + ": unknown option\n" + USAGE);
    }
    return options;
}

std::uint64_t splitMix64(std::uint64_t &state)
{
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/** The seed of query `index` of a run seeded with `seed`: every query can be rerun alone with --query-seed. */
std::uint64_t querySeedOf(std::uint64_t seed, long long index)
{
    std::uint64_t state = seed ^ (0xd1b54a32d192ed03ULL * static_cast<std::uint64_t>(index + 1));
    return splitMix64(state);
}

double uniform01(std::mt19937_64 &engine)
{
    return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

/** One planning query: the situation, and the obstacles the planner is told about. */
struct Query
{
    std::uint64_t seed{0};
    double time{0.0};
    Eigen::Vector2d start{0.0, 0.0};
    Eigen::Vector2d velocity{0.0, 0.0};
    Eigen::Vector2d goal{0.0, 0.0};
    world::MovingObstacles predicted;
    world::StaticObstacles polygons;
};

/** The least clearance of p to the static polygons, m (+inf without any). */
double polygonClearanceAt(const Check &check, const Eigen::Vector2d &p)
{
    double least = std::numeric_limits<double>::infinity();
    for (const auto &polygon : check.polygons())
        least = std::min(least, Check::polygonSignedDistance(polygon, p) - polygon.margin);
    return least;
}

/** The least clearance of p at time t to the discs present then and to the polygons, m. */
double clearanceAt(const Check &check, const Eigen::Vector2d &p, double t)
{
    double least = polygonClearanceAt(check, p);
    Eigen::Vector2d obstacle;
    for (const auto &disc : check.discs())
        if (Check::discPosition(disc, t, &obstacle))
            least = std::min(least, (p - obstacle).norm() - disc.radius);
    return least;
}

/** A uniformly random point of the workspace (rejection from its bounding box for a circle). */
Eigen::Vector2d randomPoint(std::mt19937_64 &engine, const world::WorkspaceBoundary &boundary)
{
    const Eigen::Vector2d lower = boundary.lowerCorner();
    const Eigen::Vector2d upper = boundary.upperCorner();
    for (;;)
    {
        const Eigen::Vector2d p(lower.x() + uniform01(engine) * (upper.x() - lower.x()),
                                lower.y() + uniform01(engine) * (upper.y() - lower.y()));
        if (boundary.shape() == world::WorkspaceBoundary::Shape::RECTANGLE ||
            (p - boundary.center()).norm() <= boundary.radius())
            return p;
    }
}

/** Draws the query with this seed: a world (the scenario's, or the trial world the seed draws in the simulation),
    a time in the trial window, the constant-velocity prediction observed then (0.1 s observation period, as the
    closed loop), a start clear of it and of the polygons, a start velocity (at rest half of the time, else uniform
    in [-vMax, vMax]^2) and a goal in the workspace off the polygons, farther than the goal tolerance. Empty when no
    clear start was found in 1000 draws. */
std::optional<Query> drawQuery(const scenarios::Scenario &scenario, std::uint64_t seed, double goalTolerance)
{
    std::mt19937_64 engine(seed);
    std::optional<world::World> drawnWorld;
    if (scenario.trialWorld)
        drawnWorld = scenario.trialWorld(seed);
    const world::World &world = drawnWorld ? *drawnWorld : scenario.world;
    Query query;
    query.seed = seed;
    const double end = std::max(scenario.trialTimeBegin, scenario.trialTimeEnd);
    query.time = scenario.trialTimeBegin + uniform01(engine) * (end - scenario.trialTimeBegin);
    query.predicted = world::ConstantVelocityPredictor().predict(world.observe(query.time, 0.1));
    query.polygons = world.staticObstacles();
    const Check check(world.boundary(), scenario.limits.vMax, query.predicted, query.polygons, Check::Options());
    bool found = false;
    for (int attempt = 0; attempt < 1000 && !found; ++attempt)
    {
        query.start = randomPoint(engine, world.boundary());
        found = clearanceAt(check, query.start, query.time) >= 0.0;
    }
    if (!found)
        return std::nullopt;
    if (uniform01(engine) >= 0.5)
        query.velocity = Eigen::Vector2d((2.0 * uniform01(engine) - 1.0) * scenario.limits.vMax,
                                         (2.0 * uniform01(engine) - 1.0) * scenario.limits.vMax);
    for (int attempt = 0; attempt < 1000; ++attempt)
    {
        query.goal = randomPoint(engine, world.boundary());
        if ((query.goal - query.start).norm() > goalTolerance && polygonClearanceAt(check, query.goal) >= 0.0)
            return query;
    }
    return std::nullopt;
}

/** The counts for one planner in one mode (wrapped as registered, or the raw OMPL planner inside the guard). */
struct Tally
{
    long long queries{0};
    long long exact{0};
    long long approximate{0};
    long long none{0};
    long long errors{0};
    long long paths{0};
    long long segments{0};
    long long rejected{0};
    long long reasons[Check::REASON_COUNT]{};
    /** Segments within the distance tolerance below the radius (touching), not rejected. */
    long long touching{0};
    /** Segments whose exact clearance (discs and polygons) is below 1 mm: how often the check's verdict was tight. */
    long long close{0};
    /** The least exact clearance over all checked segments, m. */
    double leastClearance{std::numeric_limits<double>::infinity()};
    /** Segments the exact motion validator (si->checkMotion) rejects, for comparison. */
    long long validatorRejects{0};
    long long notAtStart{0};
    long long exactOffGoal{0};
    /** Segments the guard (ValidatedPlanner) reported cutting. */
    long long guardCut{0};
    double planSeconds{0.0};
    double checkSeconds{0.0};
    int printed{0};
};

/** One planner under test. */
struct PlannerUnderTest
{
    std::string name;
    ob::PlannerPtr planner;
    /** The raw OMPL planner inside a ValidatedPlanner (null for the others, and with --no-raw). */
    ob::PlannerPtr raw;
    const ext::ValidatedPlanner *guard{nullptr};
    double timeLimit{0.0};
    Tally wrapped;
    Tally rawTally;
};

/** Whether the planner is an OMPL sampling planner (a ValidatedPlanner) or an X+TESDF around one. */
bool isSampling(const ob::PlannerPtr &planner)
{
    if (dynamic_cast<const ext::ValidatedPlanner *>(planner.get()) != nullptr)
        return true;
    const auto *optimizing = dynamic_cast<const planners::OptimizingPlanner *>(planner.get());
    return optimizing != nullptr &&
           dynamic_cast<const ext::ValidatedPlanner *>(optimizing->getInnerPlanner().get()) != nullptr;
}

std::vector<PlannerUnderTest> makePlanners(const planners::PlannerRegistry &registry, const ToolOptions &options,
                                           const ob::SpaceInformationPtr &si)
{
    const std::vector<std::string> names = options.planners.empty() ? registry.names() : options.planners;
    std::vector<PlannerUnderTest> result;
    for (const auto &name : names)
    {
        PlannerUnderTest entry;
        entry.name = name;
        entry.planner = registry.create(name, si);
        entry.guard = dynamic_cast<const ext::ValidatedPlanner *>(entry.planner.get());
        if (entry.guard != nullptr && options.raw)
            entry.raw = entry.guard->getInnerPlanner();
        entry.timeLimit = isSampling(entry.planner) ? options.samplingTimeLimit : options.timeLimit;
        result.push_back(std::move(entry));
    }
    return result;
}

std::string number(double value)
{
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    return buffer;
}

std::string describeDisc(const Check &check, int id)
{
    for (const auto &disc : check.discs())
        if (disc.id == id)
        {
            std::ostringstream text;
            text << "obstacle " << id << " radius " << number(disc.radius) << ", " << disc.times.size()
                 << " samples, first (" << number(disc.times.front()) << ": " << number(disc.positions.front().x())
                 << ", " << number(disc.positions.front().y()) << ")";
            if (disc.hasTail)
                text << ", tail velocity (" << number(disc.tail.x()) << ", " << number(disc.tail.y()) << ")";
            return text.str();
        }
    return "no obstacle";
}

/** Everything known about one rejected segment, for the printout and the rejections CSV. */
struct Rejection
{
    std::string planner;
    std::string mode;
    std::uint64_t querySeed{0};
    std::size_t solution{0};
    std::size_t segment{0};
    std::string reasons;
    Check::Segment motion;
    Check::Verdict verdict;
    bool validatorAccepts{false};
    double validatorClearance{0.0};
    std::string obstacle;
};

std::string reasonList(const Check::Verdict &verdict)
{
    std::string list;
    for (int r = 0; r < Check::REASON_COUNT; ++r)
        if (verdict.rejected[r])
            list += (list.empty() ? "" : "+") + std::string(Check::reasonName(static_cast<Check::Reason>(r)));
    return list;
}

void printRejection(std::ostream &out, const Rejection &r)
{
    const auto &m = r.motion;
    const auto &v = r.verdict;
    out << "REJECTED " << r.planner << " (" << r.mode << ") query-seed " << r.querySeed << " solution " << r.solution
        << " segment " << r.segment << ": " << r.reasons << "\n  (" << number(m.p0.x()) << ", " << number(m.p0.y())
        << ", t " << number(m.t0) << ") -> (" << number(m.p1.x()) << ", " << number(m.p1.y()) << ", t " << number(m.t1)
        << "), dt " << number(m.t1 - m.t0) << ", speed/vMax " << number(v.speedRatio) << ", outside workspace by "
        << number(v.workspaceExcess) << " m\n  disc clearance exact " << number(v.discExact.value) << " m at t "
        << number(v.discExact.time) << " (obstacle " << v.discExact.where << "), dense " << number(v.discDense.value)
        << " m at t " << number(v.discDense.time) << " (obstacle " << v.discDense.where << "); polygon clearance exact "
        << number(v.polygonExact.value) << ", dense " << number(v.polygonDense.value) << "\n  " << r.obstacle
        << "\n  exact motion validator: " << (r.validatorAccepts ? "accepts" : "rejects") << ", its minimum clearance "
        << number(r.validatorClearance) << " m\n";
}

/** What one check pass needs besides the solutions: the check, the query, the space and its validator. */
struct CheckContext
{
    const Check &check;
    const Query &query;
    const ob::SpaceInformationPtr &si;
    const ext::StateTimeMotionValidator &validator;
    double goalTolerance;
    int print;
    std::vector<Rejection> *rejections;
};

Check::Segment segmentOf(const og::PathGeometric &path, std::size_t i)
{
    const auto *a = path.getState(i)->as<StateTimeSpace::StateType>();
    const auto *b = path.getState(i + 1)->as<StateTimeSpace::StateType>();
    return {a->position(), a->time(), b->position(), b->time()};
}

void checkPath(const CheckContext &context, const std::string &planner, const std::string &mode, std::size_t index,
               const ob::PlannerSolution &solution, Tally *tally)
{
    const auto *path = dynamic_cast<const og::PathGeometric *>(solution.path_.get());
    if (path == nullptr || path->getStateCount() == 0)
        return;
    ++tally->paths;
    const auto *first = path->getState(0)->as<StateTimeSpace::StateType>();
    if ((first->position() - context.query.start).norm() > 1e-9 || std::abs(first->time() - context.query.time) > 1e-9)
        ++tally->notAtStart;
    const auto *last = path->getState(path->getStateCount() - 1)->as<StateTimeSpace::StateType>();
    if (!solution.approximate_ && (last->position() - context.query.goal).norm() > context.goalTolerance + 1e-9)
        ++tally->exactOffGoal;
    for (std::size_t i = 0; i + 1 < path->getStateCount(); ++i)
    {
        ++tally->segments;
        const Check::Segment segment = segmentOf(*path, i);
        const Check::Verdict verdict = context.check.check(segment);
        const bool validatorAccepts = context.validator.checkMotion(path->getState(i), path->getState(i + 1));
        if (!validatorAccepts)
            ++tally->validatorRejects;
        if (!verdict.rejected[Check::DISC_EXACT] && verdict.discExact.value < 0.0)
            ++tally->touching;
        const double clearance = std::min(verdict.discExact.value, verdict.polygonExact.value);
        tally->leastClearance = std::min(tally->leastClearance, clearance);
        if (clearance < 1e-3)
            ++tally->close;
        if (!verdict.any())
            continue;
        ++tally->rejected;
        for (int r = 0; r < Check::REASON_COUNT; ++r)
            tally->reasons[r] += verdict.rejected[r] ? 1 : 0;
        Rejection rejection{planner,
                            mode,
                            context.query.seed,
                            index,
                            i,
                            reasonList(verdict),
                            segment,
                            verdict,
                            validatorAccepts,
                            context.validator.minimumClearance(path->getState(i), path->getState(i + 1)),
                            describeDisc(context.check, verdict.discExact.where)};
        if (tally->printed < context.print)
        {
            ++tally->printed;
            printRejection(std::cout, rejection);
        }
        if (context.rejections->size() < 100000)
            context.rejections->push_back(std::move(rejection));
    }
}

/** Solves the query with planner (under a fresh budget) and checks every solution it leaves in the problem
    definition. */
void solveAndCheck(const CheckContext &context, const ob::ProblemDefinitionPtr &pdef, const ob::PlannerPtr &planner,
                   const std::string &name, const std::string &mode, double timeLimit, Tally *tally)
{
    using Clock = std::chrono::steady_clock;
    ++tally->queries;
    pdef->clearSolutionPaths();
    planner->clear();
    planner->setProblemDefinition(pdef);
    const auto begin = Clock::now();
    ob::PlannerStatus status = ob::PlannerStatus::CRASH;
    try
    {
        status = planner->solve(ob::timedPlannerTerminationCondition(timeLimit));
    }
    catch (const std::exception &e)
    {
        // OMPL 1.5.2's LazyPRM throws "Could not find solution path"; the guard turns that into no solution.
        if (++tally->errors <= context.print)
            std::cout << "ERROR " << name << " (" << mode << ") query-seed " << context.query.seed << ": " << e.what()
                      << "\n";
    }
    const auto planned = Clock::now();
    tally->planSeconds += std::chrono::duration<double>(planned - begin).count();
    if (status == ob::PlannerStatus::EXACT_SOLUTION)
        ++tally->exact;
    else if (status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
        ++tally->approximate;
    else
        ++tally->none;
    const std::vector<ob::PlannerSolution> solutions = pdef->getSolutions();
    for (std::size_t k = 0; k < solutions.size(); ++k)
        checkPath(context, name, mode, k, solutions[k], tally);
    tally->checkSeconds += std::chrono::duration<double>(Clock::now() - planned).count();
}

void runQuery(const Query &query, ext::StateTimeSetup &setup, const ToolOptions &options,
              std::vector<PlannerUnderTest> *planners, std::vector<Rejection> *rejections)
{
    setup.setObstacles(query.predicted);
    setup.getEnvironment()->setStaticObstacles(query.polygons);
    setup.setQuery(query.start, query.velocity, query.time, query.goal);
    const auto &si = setup.getSpaceInformation();
    const Check check(setup.getEnvironment()->boundary(), setup.getLimits().vMax, query.predicted, query.polygons,
                      Check::Options());
    const auto validator = std::dynamic_pointer_cast<ext::StateTimeMotionValidator>(si->getMotionValidator());
    const CheckContext context{check, query, si, *validator, options.goalTolerance, options.print, rejections};
    const auto pdef = setup.getProblemDefinition();
    for (auto &entry : *planners)
    {
        solveAndCheck(context, pdef, entry.planner, entry.name, "wrapped", entry.timeLimit, &entry.wrapped);
        if (entry.guard != nullptr)
            entry.wrapped.guardCut += static_cast<long long>(entry.guard->getTruncatedSegments());
        if (entry.raw)
            solveAndCheck(context, pdef, entry.raw, entry.name, "raw", entry.timeLimit, &entry.rawTally);
    }
}

const char *CSV_HEADER =
    "planner,mode,scenario,seed,first_query,time_limit,queries,exact,approximate,no_path,errors,paths,segments,"
    "rejected,rejected_time,rejected_speed,rejected_workspace,rejected_disc_exact,rejected_disc_dense,"
    "rejected_polygon_exact,rejected_polygon_dense,touching,close,least_clearance,validator_rejects,not_at_start,exact_"
    "off_goal,guard_cut,"
    "plan_seconds,check_seconds";

void writeTallyRow(std::ostream &out, const PlannerUnderTest &entry, const std::string &mode, const Tally &t,
                   const ToolOptions &options)
{
    out << entry.name << ',' << mode << ',' << options.scenario << ',' << options.seed << ',' << options.first << ','
        << entry.timeLimit << ',' << t.queries << ',' << t.exact << ',' << t.approximate << ',' << t.none << ','
        << t.errors << ',' << t.paths << ',' << t.segments << ',' << t.rejected;
    for (const long long count : t.reasons)
        out << ',' << count;
    out << ',' << t.touching << ',' << t.close << ',' << number(t.leastClearance) << ',' << t.validatorRejects << ','
        << t.notAtStart << ',' << t.exactOffGoal << ',' << t.guardCut << ',' << t.planSeconds << ',' << t.checkSeconds
        << '\n';
}

void printTable(std::ostream &out, const std::vector<PlannerUnderTest> &planners)
{
    char line[400];
    std::snprintf(line, sizeof line,
                  "%-22s %-7s %7s %7s %7s %6s %9s %8s %5s %5s %5s %6s %6s %6s %6s %7s %7s %7s %10s %9s\n", "planner",
                  "mode", "queries", "exact", "approx", "errors", "segments", "REJECTED", "time", "speed", "space",
                  "d_exct", "d_dens", "p_exct", "p_dens", "valid_r", "cut", "close", "least_m", "seconds");
    out << line;
    const auto row = [&](const PlannerUnderTest &entry, const char *mode, const Tally &t)
    {
        std::snprintf(line, sizeof line,
                      "%-22s %-7s %7lld %7lld %7lld %6lld %9lld %8lld %5lld %5lld %5lld %6lld %6lld %6lld %6lld %7lld "
                      "%7lld %7lld %10.3g %9.1f\n",
                      entry.name.c_str(), mode, t.queries, t.exact, t.approximate, t.errors, t.segments, t.rejected,
                      t.reasons[Check::TIME], t.reasons[Check::SPEED], t.reasons[Check::WORKSPACE],
                      t.reasons[Check::DISC_EXACT], t.reasons[Check::DISC_DENSE], t.reasons[Check::POLYGON_EXACT],
                      t.reasons[Check::POLYGON_DENSE], t.validatorRejects, t.guardCut, t.close, t.leastClearance,
                      t.planSeconds + t.checkSeconds);
        out << line;
    };
    for (const auto &entry : planners)
    {
        row(entry, "wrapped", entry.wrapped);
        if (entry.raw)
            row(entry, "raw", entry.rawTally);
    }
}

void writeRejections(const std::string &path, const std::vector<Rejection> &rejections, const std::string &scenario)
{
    std::ofstream out(path);
    out << "planner,mode,scenario,query_seed,solution,segment,reasons,x0,y0,t0,x1,y1,t1,speed_ratio,"
           "workspace_excess,disc_exact,disc_exact_obstacle,disc_exact_time,disc_dense,disc_dense_obstacle,"
           "disc_dense_time,polygon_exact,polygon_dense,validator_accepts,validator_clearance\n";
    for (const auto &r : rejections)
    {
        const auto &m = r.motion;
        const auto &v = r.verdict;
        out << r.planner << ',' << r.mode << ',' << scenario << ',' << r.querySeed << ',' << r.solution << ','
            << r.segment << ',' << r.reasons << ',' << number(m.p0.x()) << ',' << number(m.p0.y()) << ','
            << number(m.t0) << ',' << number(m.p1.x()) << ',' << number(m.p1.y()) << ',' << number(m.t1) << ','
            << number(v.speedRatio) << ',' << number(v.workspaceExcess) << ',' << number(v.discExact.value) << ','
            << v.discExact.where << ',' << number(v.discExact.time) << ',' << number(v.discDense.value) << ','
            << v.discDense.where << ',' << number(v.discDense.time) << ',' << number(v.polygonExact.value) << ','
            << number(v.polygonDense.value) << ',' << (r.validatorAccepts ? 1 : 0) << ','
            << number(r.validatorClearance) << '\n';
    }
    if (!out.flush())
        throw world::InputError("--rejections " + path + ": could not write");
}

void writeSummary(const std::string &path, const std::vector<PlannerUnderTest> &planners, const ToolOptions &options)
{
    std::ofstream out(path);
    out << CSV_HEADER << '\n';
    for (const auto &entry : planners)
    {
        writeTallyRow(out, entry, "wrapped", entry.wrapped, options);
        if (entry.raw)
            writeTallyRow(out, entry, "raw", entry.rawTally, options);
    }
    if (!out.flush())
        throw world::InputError("--csv " + path + ": could not write");
}

int run(const ToolOptions &options)
{
    if (options.help)
    {
        std::cout << USAGE;
        return 0;
    }
    ompl::RNG::setSeed(options.seed);
    ompl::msg::setLogLevel(options.verbose ? ompl::msg::LOG_WARN : ompl::msg::LOG_NONE);
    const scenarios::Scenario scenario = scenarios::ScenarioCatalog(options.data).load(options.scenario);
    const auto registry = planners::PlannerRegistry::withDefaults();
    ext::StateTimeSetup::Options setupOptions;
    setupOptions.goalTolerance = options.goalTolerance;
    setupOptions.horizon = options.horizon;
    ext::StateTimeSetup setup(scenario.world.boundary(), scenario.limits, setupOptions);
    std::vector<PlannerUnderTest> planners = makePlanners(registry, options, setup.getSpaceInformation());
    const long long count = options.querySeed ? 1 : options.queries;
    std::cout << "stplan_path_check: scenario " << scenario.name << ", " << planners.size() << " planners, " << count
              << " queries from seed " << options.seed << " (first " << options.first << "), budget "
              << options.timeLimit << " s per query (" << options.samplingTimeLimit
              << " s for OMPL planners and their +TESDF), horizon " << options.horizon
              << " s; tolerances: speed 1e-9 relative + 1e-12 m, distance 1e-9 m, dense step 1 ms\n";
    std::vector<Rejection> rejections;
    long long skipped = 0;
    const auto begin = std::chrono::steady_clock::now();
    for (long long q = 0; q < count; ++q)
    {
        const std::uint64_t seed =
            options.querySeed ? *options.querySeed : querySeedOf(options.seed, options.first + q);
        const std::optional<Query> query = drawQuery(scenario, seed, options.goalTolerance);
        if (query)
            runQuery(*query, setup, options, &planners, &rejections);
        else
            ++skipped;
        if ((q + 1) % options.progress == 0)
            std::cerr << "stplan_path_check: " << q + 1 << "/" << count << " queries, "
                      << std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count() << " s, "
                      << rejections.size() << " rejected segments" << std::endl;
    }
    std::cout << "queries skipped (no clear start found): " << skipped << "\n";
    printTable(std::cout, planners);
    if (!options.csv.empty())
        writeSummary(options.csv, planners, options);
    if (!options.rejections.empty())
        writeRejections(options.rejections, rejections, scenario.name);
    return 0;
}
}  // namespace
}  // namespace stplan::benchmarks

int main(int argc, char **argv)
{
    try
    {
        return stplan::benchmarks::run(
            stplan::benchmarks::parseOptions(std::vector<std::string>(argv + 1, argv + argc)));
    }
    catch (const stplan::world::InputError &e)
    {
        std::cerr << "stplan_path_check: " << e.what() << "\n";
        return 2;
    }
    catch (const std::exception &e)
    {
        std::cerr << "stplan_path_check: internal error: " << e.what() << "\n";
        return 1;
    }
}
