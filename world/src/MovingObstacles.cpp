#include "stplan/world/MovingObstacles.h"

#include <algorithm>
#include <limits>

#include "stplan/world/RelativeMotion.h"

namespace stplan::world
{
namespace
{
/** The robot's velocity on the straight motion from (p0, t0) to (p1, t1) (zero for an instant). */
Eigen::Vector2d robotVelocityOf(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1)
{
    const double duration = t1 - t0;
    return duration > 0.0 ? Eigen::Vector2d((p1 - p0) / duration) : Eigen::Vector2d::Zero();
}

/** Calls visit(motion, robotPositionAtMotionBegin) for every piece of the track overlapping the robot's straight
    motion from p0 at t0 at robotVelocity until t1. */
template <class Visitor>
void forEachPieceOf(const ObstacleTrack &track, const Eigen::Vector2d &p0, double t0, double t1,
                    const Eigen::Vector2d &robotVelocity, Visitor &&visit)
{
    track.forEachMotion(t0, t1,
                        [&](const LinearMotion &motion)
                        { visit(motion, Eigen::Vector2d(p0 + robotVelocity * (motion.timeBegin - t0))); });
}

/** Calls visit(track, motion, robotPositionAtMotionBegin, robotVelocity) for every obstacle piece overlapping the
    robot's straight motion from (p0, t0) to (p1, t1). */
template <class Visitor>
void forEachOverlap(const std::vector<ObstacleTrack> &tracks, const Eigen::Vector2d &p0, double t0,
                    const Eigen::Vector2d &p1, double t1, Visitor &&visit)
{
    const Eigen::Vector2d robotVelocity = robotVelocityOf(p0, t0, p1, t1);
    for (const auto &track : tracks)
        forEachPieceOf(track, p0, t0, t1, robotVelocity,
                       [&](const LinearMotion &motion, const Eigen::Vector2d &robot)
                       { visit(track, motion, robot, robotVelocity); });
}
}  // namespace

double MovingObstacles::clearance(const Eigen::Vector2d &p, double t) const
{
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d o;
    for (const auto &track : tracks_)
        if (track.positionAt(t, &o))
            best = std::min(best, (p - o).norm() - track.radius());
    return best;
}

bool MovingObstacles::isClear(const Eigen::Vector2d &p, double t) const
{
    Eigen::Vector2d o;
    for (const auto &track : tracks_)
        if (track.positionAt(t, &o) && (p - o).squaredNorm() < track.radius() * track.radius())
            return false;
    return true;
}

double MovingObstacles::minimumClearance(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1,
                                         double t1) const
{
    double best = std::numeric_limits<double>::infinity();
    forEachOverlap(tracks_, p0, t0, p1, t1,
                   [&](const ObstacleTrack &track, const LinearMotion &motion, const Eigen::Vector2d &robot,
                       const Eigen::Vector2d &robotVelocity)
                   {
                       const double d = relative_motion::minimumDistance(
                           robot - motion.position, robotVelocity - motion.velocity, motion.timeEnd - motion.timeBegin);
                       best = std::min(best, d - track.radius());
                   });
    return best;
}

namespace
{
/** Whether the robot's straight motion from robot (at the piece's begin) at robotVelocity stays at least the
    track's radius from one piece of its motion: isMotionClear's test of a piece. */
bool pieceIsClear(const ObstacleTrack &track, const LinearMotion &motion, const Eigen::Vector2d &robot,
                  const Eigen::Vector2d &robotVelocity)
{
    const Eigen::Vector2d offset = robot - motion.position;
    const Eigen::Vector2d rate = robotVelocity - motion.velocity;
    const double duration = motion.timeEnd - motion.timeBegin;
    // Broad phase: apart along one axis by clearly more than the radius over the whole piece.
    if (relative_motion::axisSeparation(offset, rate, duration) > track.radius() + 1e-9)
        return true;
    return relative_motion::minimumDistance(offset, rate, duration) - track.radius() >= 0.0;
}
}  // namespace

bool MovingObstacles::isMotionClear(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1) const
{
    std::size_t hint = 0;
    return isMotionClear(p0, t0, p1, t1, &hint);
}

namespace
{
/** Whether the motion from p0 at t0 at robotVelocity until t1 keeps clear of every piece of the track. */
bool trackIsClear(const ObstacleTrack &track, const Eigen::Vector2d &p0, double t0, double t1,
                  const Eigen::Vector2d &robotVelocity)
{
    bool clear = true;
    forEachPieceOf(track, p0, t0, t1, robotVelocity,
                   [&](const LinearMotion &motion, const Eigen::Vector2d &robot)
                   { clear = clear && pieceIsClear(track, motion, robot, robotVelocity); });
    return clear;
}
}  // namespace

bool MovingObstacles::isMotionClear(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1, double t1,
                                    std::size_t *hint) const
{
    const Eigen::Vector2d robotVelocity = robotVelocityOf(p0, t0, p1, t1);
    const std::size_t first = *hint < tracks_.size() ? *hint : 0;
    // Every track once, from the hinted one on and round: the answer does not depend on the order.
    for (std::size_t k = 0; k < tracks_.size(); ++k)
    {
        const std::size_t i = (first + k) % tracks_.size();
        if (!trackIsClear(tracks_[i], p0, t0, t1, robotVelocity))
        {
            *hint = i;
            return false;
        }
    }
    return true;
}

bool MovingObstacles::isMotionClearOf(std::size_t i, const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1,
                                      double t1) const
{
    return trackIsClear(tracks_[i], p0, t0, t1, robotVelocityOf(p0, t0, p1, t1));
}

MovingObstacles MovingObstacles::near(const Eigen::Vector2d &lower, const Eigen::Vector2d &upper, double t0,
                                      double t1) const
{
    MovingObstacles kept;
    for (const auto &track : tracks_)
    {
        bool meets = false;
        track.forEachMotion(t0, t1,
                            [&](const LinearMotion &motion)
                            {
                                const Eigen::Vector2d end =
                                    motion.position + motion.velocity * (motion.timeEnd - motion.timeBegin);
                                const Eigen::Vector2d reach = Eigen::Vector2d::Constant(track.radius());
                                meets = meets || ((motion.position.cwiseMin(end) - reach).array() <= upper.array() &&
                                                  (motion.position.cwiseMax(end) + reach).array() >= lower.array())
                                                     .all();
                            });
        if (meets)
            kept.add(track);
    }
    return kept;
}

double MovingObstacles::firstContactTime(const Eigen::Vector2d &p0, double t0, const Eigen::Vector2d &p1,
                                         double t1) const
{
    double first = std::numeric_limits<double>::infinity();
    forEachOverlap(tracks_, p0, t0, p1, t1,
                   [&](const ObstacleTrack &track, const LinearMotion &motion, const Eigen::Vector2d &robot,
                       const Eigen::Vector2d &robotVelocity)
                   {
                       if (motion.timeBegin >= first)
                           return;
                       const double tau =
                           relative_motion::firstTimeWithin(robot - motion.position, robotVelocity - motion.velocity,
                                                            motion.timeEnd - motion.timeBegin, track.radius());
                       first = std::min(first, motion.timeBegin + tau);
                   });
    return first;
}
}  // namespace stplan::world
