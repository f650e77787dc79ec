#include "reactive/VelocitySelection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "stplan/world/RelativeMotion.h"

namespace stplan::planners::detail
{
namespace
{
/** Candidates on a boundary are pushed this far (m/s) outwards so that rounding keeps them outside. */
constexpr double NUDGE = 1e-6;
constexpr double PI = 3.14159265358979323846;

Eigen::Vector2d rotate(const Eigen::Vector2d &v, double angle)
{
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

Eigen::Vector2d perpendicular(const Eigen::Vector2d &v)
{
    return {-v.y(), v.x()};
}

double cross(const Eigen::Vector2d &a, const Eigen::Vector2d &b)
{
    return a.x() * b.y() - a.y() * b.x();
}

/** A leg of a truncated velocity-obstacle cone, in absolute velocity: apex + s direction, s >= start. */
struct Leg
{
    Eigen::Vector2d apex;
    Eigen::Vector2d direction;
    /** Outward unit normal (away from the cone's inside). */
    Eigen::Vector2d normal;
    double start;
};

/** The two legs of obstacle o's cone (none when the robot is inside the disc). */
std::vector<Leg> legsOf(const VelocityObstacle &o, double horizon)
{
    const double d = o.relativePosition.norm();
    if (!(d > o.radius))
        return {};
    const Eigen::Vector2d axis = o.relativePosition / d;
    const double alpha = std::asin(o.radius / d);
    const double start = std::sqrt(d * d - o.radius * o.radius) / horizon;
    std::vector<Leg> legs;
    for (const double sign : {1.0, -1.0})
    {
        const Eigen::Vector2d direction = rotate(axis, sign * alpha);
        legs.push_back({o.velocity, direction, sign * perpendicular(direction), start});
    }
    return legs;
}

Eigen::Vector2d clampToBox(const Eigen::Vector2d &v, double vMax)
{
    return v.cwiseMax(-vMax).cwiseMin(vMax);
}

/** The leg's candidates: the preferred velocity's projection onto it, and its crossings with the speed box. */
void addLegCandidates(const Leg &leg, const Eigen::Vector2d &preferred, double vMax,
                      std::vector<Eigen::Vector2d> *candidates)
{
    const double s = std::max(leg.direction.dot(preferred - leg.apex), leg.start);
    const Eigen::Vector2d point = leg.apex + s * leg.direction + NUDGE * leg.normal;
    candidates->push_back(point);
    candidates->push_back(clampToBox(point, vMax));
    for (int axis = 0; axis < 2; ++axis)
        for (const double side : {-vMax, vMax})
        {
            if (std::abs(leg.direction[axis]) < 1e-12)
                continue;
            const double r = (side - leg.apex[axis]) / leg.direction[axis];
            if (r < leg.start)
                continue;
            candidates->push_back(clampToBox(leg.apex + r * leg.direction + NUDGE * leg.normal, vMax));
        }
}

/** The preferred velocity's projection onto the cut-off circle of obstacle o's truncated cone. */
void addCutOffCandidates(const VelocityObstacle &o, const Eigen::Vector2d &preferred, double tau, double vMax,
                         std::vector<Eigen::Vector2d> *candidates)
{
    const Eigen::Vector2d center = o.velocity + o.relativePosition / tau;
    Eigen::Vector2d away = preferred - center;
    if (away.norm() < 1e-12)
        away = -o.relativePosition;
    const Eigen::Vector2d point = center + away.normalized() * (o.radius / tau + NUDGE);
    candidates->push_back(point);
    candidates->push_back(clampToBox(point, vMax));
}

/** Where the legs of two of the nearest obstacles cross; nearest holds (distance to the disc, legs) per obstacle. */
void addLegCrossings(std::vector<std::pair<double, std::vector<Leg>>> nearest, int pairwiseObstacles,
                     std::vector<Eigen::Vector2d> *candidates)
{
    std::sort(nearest.begin(), nearest.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
    if (static_cast<int>(nearest.size()) > pairwiseObstacles)
        nearest.resize(static_cast<std::size_t>(pairwiseObstacles));
    for (std::size_t i = 0; i < nearest.size(); ++i)
        for (std::size_t j = i + 1; j < nearest.size(); ++j)
            for (const Leg &a : nearest[i].second)
                for (const Leg &b : nearest[j].second)
                {
                    const double det = cross(a.direction, b.direction);
                    if (std::abs(det) < 1e-12)
                        continue;
                    const Eigen::Vector2d delta = b.apex - a.apex;
                    const double s = cross(delta, b.direction) / det;
                    const double r = cross(delta, a.direction) / det;
                    if (s < a.start || r < b.start)
                        continue;
                    candidates->push_back(a.apex + s * a.direction + NUDGE * (a.normal + b.normal));
                }
}

/** A polar grid over the speed box, for what the exact candidates miss (the cut-off circles' crossings). */
void addPolarGrid(const VelocitySelection::Options &options, std::vector<Eigen::Vector2d> *candidates)
{
    const double reach = options.vMax * std::sqrt(2.0);
    for (int h = 0; h < options.gridHeadings; ++h)
    {
        const double angle = 2.0 * PI * h / options.gridHeadings;
        for (int k = 1; k <= options.gridSpeeds; ++k)
            candidates->push_back(clampToBox(
                reach * k / options.gridSpeeds * Eigen::Vector2d(std::cos(angle), std::sin(angle)), options.vMax));
    }
}

/** Every candidate velocity: the preferred one (clamped to the box), zero, the projections of the preferred
    velocity onto every boundary piece, the legs' crossings with the box and with each other, and the polar grid. */
std::vector<Eigen::Vector2d> candidateVelocities(const std::vector<VelocityObstacle> &obstacles,
                                                 const Eigen::Vector2d &preferred,
                                                 const VelocitySelection::Options &options)
{
    const double tau = options.timeHorizon;
    std::vector<Eigen::Vector2d> candidates;
    candidates.push_back(clampToBox(preferred, options.vMax));
    candidates.push_back(Eigen::Vector2d::Zero());
    std::vector<std::pair<double, std::vector<Leg>>> nearest;
    for (const auto &o : obstacles)
    {
        const std::vector<Leg> legs = legsOf(o, tau);
        for (const Leg &leg : legs)
            addLegCandidates(leg, preferred, options.vMax, &candidates);
        addCutOffCandidates(o, preferred, tau, options.vMax, &candidates);
        if (!legs.empty())
            nearest.emplace_back(o.relativePosition.norm() - o.radius, legs);
    }
    addLegCrossings(std::move(nearest), options.pairwiseObstacles, &candidates);
    addPolarGrid(options, &candidates);
    return candidates;
}

/** Candidates as (distance to the preferred velocity, velocity), nearest first. */
using RankedVelocities = std::vector<std::pair<double, Eigen::Vector2d>>;

/** The candidates that respect the box and keep the next control period inside the workspace and clear of the
    static polygons, nearest to the preferred velocity first. */
RankedVelocities rankWithinLimits(const std::vector<Eigen::Vector2d> &candidates, const Eigen::Vector2d &preferred,
                                  const world::WorkspaceBoundary &boundary,
                                  const world::StaticObstacles &staticObstacles, const Eigen::Vector2d &p,
                                  const VelocitySelection::Options &options)
{
    RankedVelocities ranked;
    ranked.reserve(candidates.size());
    for (const auto &v : candidates)
    {
        if (!v.allFinite() || v.cwiseAbs().maxCoeff() > options.vMax * (1.0 + 1e-12))
            continue;
        const Eigen::Vector2d stepEnd = p + v * options.stepDuration;
        if (!boundary.contains(stepEnd))
            continue;
        if (!staticObstacles.empty() && std::isfinite(staticObstacles.firstContactFraction(p, stepEnd)))
            continue;
        ranked.emplace_back((v - preferred).norm(), v);
    }
    std::sort(ranked.begin(), ranked.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
    return ranked;
}

/** Whether v is outside every velocity obstacle, the static polygons' included, over the horizon tau (s). */
bool isFree(const Eigen::Vector2d &v, const std::vector<VelocityObstacle> &obstacles,
            const world::StaticObstacles &staticObstacles, const Eigen::Vector2d &p, double tau)
{
    bool free = staticObstacles.empty() || !std::isfinite(staticObstacles.firstContactFraction(p, p + v * tau));
    for (std::size_t i = 0; free && i < obstacles.size(); ++i)
        free = !VelocitySelection::inside(obstacles[i], v, tau);
    return free;
}

/** When nothing is admissible: the least penalised candidate, trading time to collision against the preference. */
Eigen::Vector2d leastPenalised(const RankedVelocities &ranked, const std::vector<VelocityObstacle> &obstacles,
                               const VelocitySelection::Options &options)
{
    const double tau = options.timeHorizon;
    Eigen::Vector2d best = Eigen::Vector2d::Zero();
    double bestPenalty = std::numeric_limits<double>::infinity();
    for (const auto &[distance, v] : ranked)
    {
        double collision = std::numeric_limits<double>::infinity();
        for (const auto &o : obstacles)
            collision = std::min(
                collision, world::relative_motion::firstTimeWithin(-o.relativePosition, v - o.velocity, tau, o.radius));
        const double penalty = 1.0 / std::max(collision, 1e-6) + distance / options.vMax;
        if (penalty < bestPenalty)
        {
            bestPenalty = penalty;
            best = v;
        }
    }
    return best;
}
}  // namespace

std::vector<VelocityObstacle> VelocitySelection::collect(const world::MovingObstacles &obstacles,
                                                         const Eigen::Vector2d &p, double t, double margin,
                                                         double window, const Options &options)
{
    std::vector<VelocityObstacle> result;
    const double reach = options.vMax * std::sqrt(2.0);
    for (const auto &track : obstacles.tracks())
    {
        Eigen::Vector2d position;
        if (!track.positionAt(t, &position))
            continue;
        Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
        bool first = true;
        track.forEachMotion(t, t + window,
                            [&](const world::LinearMotion &motion)
                            {
                                if (first)
                                    velocity = motion.velocity;
                                first = false;
                            });
        VelocityObstacle o;
        o.relativePosition = position - p;
        o.velocity = velocity;
        const double d = o.relativePosition.norm();
        if (!(d > 1e-9))
            continue;  // on top of the robot: nothing in velocity space avoids it
        // Inflate by the margin, but never so much that the robot would already be inside.
        o.radius = std::min(track.radius() + margin, std::max(track.radius(), d * (1.0 - 1e-6)));
        if (o.radius >= d)
            o.radius = d * (1.0 - 1e-6);
        // The closest approach within the horizon cannot beat (reach + |w|) tau.
        if (d - o.radius > (reach + velocity.norm()) * options.timeHorizon)
            continue;
        result.push_back(o);
    }
    return result;
}

bool VelocitySelection::inside(const VelocityObstacle &obstacle, const Eigen::Vector2d &v, double horizon)
{
    return world::relative_motion::minimumDistance(-obstacle.relativePosition, v - obstacle.velocity, horizon) <
           obstacle.radius;
}

Eigen::Vector2d VelocitySelection::select(const std::vector<VelocityObstacle> &obstacles,
                                          const Eigen::Vector2d &preferred, const world::WorkspaceBoundary &boundary,
                                          const world::StaticObstacles &staticObstacles, const Eigen::Vector2d &p,
                                          const Options &options, bool *admissible)
{
    const std::vector<Eigen::Vector2d> candidates = candidateVelocities(obstacles, preferred, options);
    const RankedVelocities ranked = rankWithinLimits(candidates, preferred, boundary, staticObstacles, p, options);
    for (const auto &[distance, v] : ranked)
        if (isFree(v, obstacles, staticObstacles, p, options.timeHorizon))
        {
            *admissible = true;
            return v;
        }
    *admissible = false;
    return leastPenalised(ranked, obstacles, options);
}

Eigen::Vector2d VelocitySelection::selectAvoiding(const world::DynamicEnvironment &environment,
                                                  const Eigen::Vector2d &preferred, const Eigen::Vector2d &p, double t,
                                                  double duration, double margin, const Options &options)
{
    Options step = options;
    step.stepDuration = duration;
    const auto obstacles = collect(environment.obstacles(), p, t, margin, duration, step);
    bool admissible = false;
    return select(obstacles, preferred, environment.boundary(), environment.staticObstacles(), p, step, &admissible);
}
}  // namespace stplan::planners::detail
