#include "stplan/planners/reactive/DynamicChannelPlanner.h"

#include <ompl/base/PlannerData.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "frontend/TimedTriangleGraph.h"
#include "reactive/PolicyRollout.h"
#include "reactive/VelocitySelection.h"
#include "stplan/spaces/StateTimeSpace.h"
#include "stplan/world/Exception.h"

namespace stplan::planners
{
using spaces::StateTimeSpace;

namespace
{
constexpr double INF = std::numeric_limits<double>::infinity();
/** Step of the scan for the opening time of a gate with a workspace vertex (no closed form), s. */
constexpr double OPENING_SCAN_STEP = 0.05;

/** The parameter interval [s0, s1] of the segment a + s (b - a), s in [0, 1], inside the convex workspace. */
bool insideInterval(const world::WorkspaceBoundary &boundary, const Eigen::Vector2d &a, const Eigen::Vector2d &b,
                    double *s0, double *s1)
{
    const Eigen::Vector2d d = b - a;
    double lo = 0.0;
    double hi = 1.0;
    if (boundary.shape() == world::WorkspaceBoundary::Shape::CIRCLE)
    {
        const Eigen::Vector2d f = a - boundary.center();
        const double qa = d.squaredNorm();
        const double qb = 2.0 * f.dot(d);
        const double qc = f.squaredNorm() - boundary.radius() * boundary.radius();
        if (qa <= 0.0)
        {
            *s0 = 0.0;
            *s1 = 1.0;
            return qc <= 0.0;
        }
        const double disc = qb * qb - 4.0 * qa * qc;
        if (disc <= 0.0)
            return false;
        const double root = std::sqrt(disc);
        lo = std::max(lo, (-qb - root) / (2.0 * qa));
        hi = std::min(hi, (-qb + root) / (2.0 * qa));
    }
    else
    {
        // Liang-Barsky against the rectangle.
        const Eigen::Vector2d lower = boundary.lowerCorner();
        const Eigen::Vector2d upper = boundary.upperCorner();
        for (int axis = 0; axis < 2; ++axis)
        {
            if (std::abs(d[axis]) < 1e-15)
            {
                if (a[axis] < lower[axis] || a[axis] > upper[axis])
                    return false;
                continue;
            }
            double t1 = (lower[axis] - a[axis]) / d[axis];
            double t2 = (upper[axis] - a[axis]) / d[axis];
            if (t1 > t2)
                std::swap(t1, t2);
            lo = std::max(lo, t1);
            hi = std::min(hi, t2);
        }
    }
    if (!(hi > lo))
        return false;
    *s0 = lo;
    *s1 = hi;
    return true;
}

/** One end of a gate: a predicted obstacle (moving at its velocity at t0) or a fixed workspace vertex. */
struct GateEnd
{
    Eigen::Vector2d position;
    Eigen::Vector2d velocity;
    double radius;
    bool obstacle;

    Eigen::Vector2d at(double tau) const { return position + velocity * tau; }
};

/** The dual-graph search and its gate model, for one planning call. */
class ChannelSearch
{
public:
    ChannelSearch(const world::DynamicEnvironment &environment, double t0, double margin, double maxWait, double vMax,
                  double horizon)
        : environment_(environment),
          graph_(environment.obstacles(), environment.boundary(), t0, 0.1, 1),
          slice_(graph_.slice(0)),
          t0_(t0),
          margin_(margin),
          maxWait_(maxWait),
          speed_(vMax),
          horizon_(horizon)
    {
    }

    /** The channel from start to goal as gate crossings (times relative to t0); *complete when it ends in the
        goal's face. */
    std::vector<DynamicChannelPlanner::ChannelWaypoint> search(const Eigen::Vector2d &start,
                                                               const Eigen::Vector2d &goal, bool *complete)
    {
        *complete = false;
        goal_ = goal;
        const int startFace = slice_.locate(start);
        const int goalFace = slice_.locate(goal, startFace);
        if (startFace < 0)
            return {};
        if (startFace == goalFace)
        {
            *complete = true;
            return {};
        }
        struct Node
        {
            int face;
            double tau;
            Eigen::Vector2d position;
            int parent;
            double wait;
        };
        std::vector<Node> nodes{{startFace, 0.0, start, -1, 0.0}};
        using Entry = std::pair<double, int>;  // (f = arrival + time to go, node)
        std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
        open.emplace((goal - start).norm() / speed_, 0);
        std::vector<char> closed(static_cast<std::size_t>(slice_.faceCount()), 0);
        int best = 0;
        int reached = -1;
        while (!open.empty())
        {
            const int n = open.top().second;
            open.pop();
            const Node node = nodes[static_cast<std::size_t>(n)];
            if (closed[static_cast<std::size_t>(node.face)])
                continue;
            closed[static_cast<std::size_t>(node.face)] = 1;
            if ((goal - node.position).norm() < (goal - nodes[static_cast<std::size_t>(best)].position).norm())
                best = n;
            if (node.face == goalFace)
            {
                reached = n;
                break;
            }
            if (node.tau > horizon_)
                continue;
            for (int i = 0; i < 3; ++i)
            {
                const int next = slice_.neighbors(node.face)[i];
                if (next < 0 || closed[static_cast<std::size_t>(next)])
                    continue;
                double tau = 0.0;
                Eigen::Vector2d crossing;
                double wait = 0.0;
                if (!cross(node.face, i, node.tau, node.position, &tau, &crossing, &wait))
                    continue;
                nodes.push_back({next, tau, crossing, n, wait});
                open.emplace(tau + (goal - crossing).norm() / speed_, static_cast<int>(nodes.size()) - 1);
            }
        }
        *complete = reached >= 0;
        std::vector<DynamicChannelPlanner::ChannelWaypoint> channel;
        for (int n = reached >= 0 ? reached : best; n > 0; n = nodes[static_cast<std::size_t>(n)].parent)
        {
            const Node &node = nodes[static_cast<std::size_t>(n)];
            channel.push_back({node.position, t0_ + node.tau, node.wait});
        }
        std::reverse(channel.begin(), channel.end());
        return channel;
    }

private:
    GateEnd end(int face, int vertex) const
    {
        const int label = slice_.vertices(face)[vertex];
        GateEnd e{slice_.vertexPosition(face, vertex), Eigen::Vector2d::Zero(), 0.0, false};
        if (label >= 0)
        {
            const auto &track = environment_.obstacles().tracks()[static_cast<std::size_t>(label)];
            e.obstacle = true;
            e.radius = track.radius();
            bool first = true;
            track.forEachMotion(t0_, t0_ + 0.1,
                                [&](const world::LinearMotion &motion)
                                {
                                    if (first)
                                        e.velocity = motion.velocity;
                                    first = false;
                                });
        }
        return e;
    }

    /** Where the robot crosses the gate between a and b at tau, coming from `from` and heading for the goal: the
        point of the gate's free part (away from both ends by their safe distance plus the margin, and inside the
        workspace) with the shortest way from -> point -> goal. False if the gate leaves no room then. */
    bool crossingAt(const GateEnd &a, const GateEnd &b, double tau, const Eigen::Vector2d &from,
                    Eigen::Vector2d *point) const
    {
        const Eigen::Vector2d pa = a.at(tau);
        const Eigen::Vector2d pb = b.at(tau);
        const double length = (pb - pa).norm();
        double s0 = 0.0;
        double s1 = 0.0;
        if (length < 1e-9 || !insideInterval(environment_.boundary(), pa, pb, &s0, &s1))
            return false;
        // Keep the margin from the workspace's border too, where the gate leaves it.
        double lo = std::max({s0 > 0.0 ? s0 + margin_ / length : 0.0, (a.radius + margin_) / length});
        double hi = std::min({s1 < 1.0 ? s1 - margin_ / length : 1.0, 1.0 - (b.radius + margin_) / length});
        if (!(hi > lo))
            return false;
        // |from - c(s)| + |c(s) - goal| is convex along the gate: ternary search.
        const auto way = [&](double s)
        {
            const Eigen::Vector2d c = pa + s * (pb - pa);
            return (c - from).norm() + (goal_ - c).norm();
        };
        for (int k = 0; k < 30 && hi - lo > 1e-4 / length; ++k)
        {
            const double m1 = lo + (hi - lo) / 3.0;
            const double m2 = hi - (hi - lo) / 3.0;
            if (way(m1) <= way(m2))
                hi = m2;
            else
                lo = m1;
        }
        *point = pa + 0.5 * (lo + hi) * (pb - pa);
        return true;
    }

    /** The earliest tau' >= tau at which the gate leaves room (+inf if not within max_wait). */
    double openingTime(const GateEnd &a, const GateEnd &b, double tau, const Eigen::Vector2d &from) const
    {
        Eigen::Vector2d point;
        if (a.obstacle && b.obstacle && environment_.boundary().contains(a.at(tau)) &&
            environment_.boundary().contains(b.at(tau)))
        {
            // Both ends inside the workspace: the closed form (the width test is the same as crossingAt's).
            const auto schedule = DynamicChannelPlanner::GateSchedule::compute(
                b.position - a.position, b.velocity - a.velocity, a.radius + b.radius + 2.0 * margin_);
            const double open = schedule.nextOpen(tau);
            if (open - tau <= maxWait_ && crossingAt(a, b, open + 1e-9, from, &point))
                return open + 1e-9;
        }
        for (double t = tau; t <= tau + maxWait_ + 1e-12; t += OPENING_SCAN_STEP)
            if (crossingAt(a, b, t, from, &point))
                return t;
        return INF;
    }

    /** Crossing the gate opposite vertex i of face from position at tau: when, where, after how long a wait. */
    bool cross(int face, int i, double tau, const Eigen::Vector2d &position, double *crossTau,
               Eigen::Vector2d *crossing, double *wait) const
    {
        const GateEnd a = end(face, (i + 1) % 3);
        const GateEnd b = end(face, (i + 2) % 3);
        // Arrival at vMax at the gate's crossing point (one fixed-point step on where the gate will be).
        Eigen::Vector2d point = 0.5 * (a.at(tau) + b.at(tau));
        crossingAt(a, b, tau, position, &point);
        double arrival = tau + (point - position).norm() / speed_;
        crossingAt(a, b, arrival, position, &point);
        arrival = tau + (point - position).norm() / speed_;
        if (crossingAt(a, b, arrival, position, crossing))
        {
            *crossTau = arrival;
            *wait = 0.0;
            return true;
        }
        const double open = openingTime(a, b, arrival, position);
        if (!std::isfinite(open) || !crossingAt(a, b, open, position, crossing))
            return false;
        *crossTau = std::max(open, tau + (*crossing - position).norm() / speed_);
        if (!crossingAt(a, b, *crossTau, position, crossing))
            return false;
        *wait = *crossTau - arrival;
        return true;
    }

    const world::DynamicEnvironment &environment_;
    detail::TimedTriangleGraph graph_;
    const detail::TriangleSlice &slice_;
    double t0_;
    double margin_;
    double maxWait_;
    double speed_;
    double horizon_;
    Eigen::Vector2d goal_{0.0, 0.0};
};

/** Step 4, the channel follower: every control period, head for the next crossing point (slowed down to get there
    no earlier than its crossing time), then for the goal, with the velocity-obstacle selection of VO. It holds the
    index of the next crossing, so one follower serves one roll-out. */
class ChannelFollower
{
public:
    ChannelFollower(const world::DynamicEnvironment &environment,
                    std::vector<DynamicChannelPlanner::ChannelWaypoint> channel, const Eigen::Vector2d &target,
                    double margin, const detail::VelocitySelection::Options &options)
        : environment_(environment), channel_(std::move(channel)), target_(target), margin_(margin), options_(options)
    {
    }

    Eigen::Vector2d operator()(const Eigen::Vector2d &p, double t, double duration)
    {
        passReachedCrossings(p);
        const Eigen::Vector2d preferred = preferredVelocity(p, t, duration);
        return detail::VelocitySelection::selectAvoiding(environment_, preferred, p, t, duration, margin_, options_);
    }

private:
    /** A crossing within this distance (m) counts as reached. */
    static constexpr double PASS_TOLERANCE = 0.2;

    /** Moves on past the crossings reached, or already passed on the way to the next one. */
    void passReachedCrossings(const Eigen::Vector2d &p)
    {
        while (next_ < channel_.size())
        {
            const Eigen::Vector2d &c = channel_[next_].position;
            const Eigen::Vector2d after = next_ + 1 < channel_.size() ? channel_[next_ + 1].position : target_;
            if ((p - c).norm() > PASS_TOLERANCE && (p - c).dot(after - c) <= 0.0)
                break;
            ++next_;
        }
    }

    Eigen::Vector2d preferredVelocity(const Eigen::Vector2d &p, double t, double duration) const
    {
        const double vMax = options_.vMax;
        if (next_ >= channel_.size())
            return detail::PolicyRollout::fastestToward(p, target_, vMax, duration);
        const Eigen::Vector2d &c = channel_[next_].position;
        const double fastest = (c - p).cwiseAbs().maxCoeff() / vMax;
        const double remaining = channel_[next_].time - t;
        // Not earlier than the gate opens: slow down (or wait) to cross on time.
        return remaining > fastest && remaining > 1e-9 ? Eigen::Vector2d((c - p) / remaining)
                                                       : detail::PolicyRollout::fastestToward(p, c, vMax, duration);
    }

    const world::DynamicEnvironment &environment_;
    std::vector<DynamicChannelPlanner::ChannelWaypoint> channel_;
    Eigen::Vector2d target_;
    double margin_;
    detail::VelocitySelection::Options options_;
    std::size_t next_{0};
};
}  // namespace

DynamicChannelPlanner::GateSchedule DynamicChannelPlanner::GateSchedule::compute(const Eigen::Vector2d &dp,
                                                                                 const Eigen::Vector2d &dv,
                                                                                 double minWidth)
{
    const double a = dv.squaredNorm();
    const double b = dp.dot(dv);  // half the linear coefficient
    const double c = dp.squaredNorm() - minWidth * minWidth;
    if (a <= 1e-18)
        return c < 0.0 ? GateSchedule{-INF, INF} : GateSchedule{INF, -INF};
    const double disc = b * b - a * c;
    if (disc <= 0.0)
        return GateSchedule{INF, -INF};
    // The roots of a tau^2 + 2 b tau + c, in the cancellation-free form.
    const double q = -(b + std::copysign(std::sqrt(disc), b));
    double r1 = q / a;
    double r2 = q != 0.0 ? c / q : -r1;
    if (r1 > r2)
        std::swap(r1, r2);
    return GateSchedule{r1, r2};
}

bool DynamicChannelPlanner::GateSchedule::isOpen(double tau) const
{
    return !(tau > closedFrom && tau < closedUntil);
}

double DynamicChannelPlanner::GateSchedule::nextOpen(double tau) const
{
    return isOpen(tau) ? tau : closedUntil;
}

DynamicChannelPlanner::DynamicChannelPlanner(const ompl::base::SpaceInformationPtr &si) : PolicyPlanner(si, "DC")
{
    declareParam<double>("gate_margin", this, &DynamicChannelPlanner::setGateMargin,
                         &DynamicChannelPlanner::getGateMargin, "0.0:0.01:1.0");
    declareParam<double>("max_wait", this, &DynamicChannelPlanner::setMaxWait, &DynamicChannelPlanner::getMaxWait,
                         "0.0:0.1:10.0");
    declareParam<double>("local_horizon", this, &DynamicChannelPlanner::setLocalHorizon,
                         &DynamicChannelPlanner::getLocalHorizon, "0.1:0.1:10.0");
}

void DynamicChannelPlanner::setGateMargin(double margin)
{
    if (!(margin >= 0.0 && margin <= 1.0))
        throw world::Exception("DC: gate_margin must be in [0, 1] m");
    gateMargin_ = margin;
}

void DynamicChannelPlanner::setMaxWait(double wait)
{
    if (!(wait >= 0.0 && wait <= 10.0))
        throw world::Exception("DC: max_wait must be in [0, 10] s");
    maxWait_ = wait;
}

void DynamicChannelPlanner::setLocalHorizon(double horizon)
{
    if (!(horizon >= 0.1 && horizon <= 10.0))
        throw world::Exception("DC: local_horizon must be in [0.1, 10] s");
    localHorizon_ = horizon;
}

void DynamicChannelPlanner::clear()
{
    PolicyPlanner::clear();
    lastChannel_.clear();
    lastChannelComplete_ = false;
}

PolicyPlanner::Policy DynamicChannelPlanner::makePolicy(const PlanningQuery &query)
{
    const world::DynamicEnvironment &environment = *query.checker->getEnvironment();
    const auto *space = si_->getStateSpace()->as<StateTimeSpace>();
    const double vMax = space->getVMax();
    const auto *start = query.start->as<StateTimeSpace::StateType>();
    const double t0 = start->time();
    const double endTime = space->getTimeMax();
    const Eigen::Vector2d target = query.goal->getGoalPosition();

    // 1-3: the channel.
    ChannelSearch search(environment, t0, gateMargin_, maxWait_, vMax, std::max(0.0, endTime - t0));
    lastChannel_ = search.search(start->position(), target, &lastChannelComplete_);

    // 4: follow it.
    detail::VelocitySelection::Options options;
    options.vMax = vMax;
    options.timeHorizon = localHorizon_;
    return ChannelFollower(environment, lastChannel_, target, gateMargin_, options);
}

void DynamicChannelPlanner::getPlannerData(ompl::base::PlannerData &data) const
{
    PolicyPlanner::getPlannerData(data);
    if (!getLastRollout())
        return;
    data.properties["channel_gates INTEGER"] = std::to_string(lastChannel_.size());
    data.properties["channel_complete BOOLEAN"] = lastChannelComplete_ ? "1" : "0";
}
}  // namespace stplan::planners
