#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "stplan/world/MovingObstacles.h"
#include "stplan/scenarios/EthUcyReader.h"

namespace stplan::scenarios::detail
{
/** \brief A boundary circle, m. */
struct Circle
{
    Eigen::Vector2d center;
    double radius;
};

/** \brief The boundary circle of a pedestrian dataset by the rule the shipped sequences' circles were chosen by
    (docs/SEQUENCES.md).

    The centre is that of the box of the 2nd-98th percentiles of the annotated positions, rounded to 1 cm; the radius
    is the largest multiple R of 0.1 m, at most half the box's width, for which the start (centre - (R, 0)) and the
    goal (centre + (R, 0)) are walkable and mostly free: at least 10 distinct pedestrians have a sample within 0.5 m
    of the point, and a sample lies within safeDistance of it in at most 20 % of the frames (frames are the samples'
    times x sampleRate, rounded, and the share is of the frames from the first to the last).

    Cost: O(S log S) in the number S of resampled samples, whatever the coordinates: each sample covers at most 14
    candidate radii per side, the radii a sample covers are found by testing those candidates, and the counts of
    distinct pedestrians and frames per radius are piecewise constant, swept over the covered intervals' ends. */
class BoundaryCircleRule
{
public:
    /** \brief The rule's thresholds; safeDistance (m) is the busy distance and sampleRate (Hz) the tracks'. */
    BoundaryCircleRule(double safeDistance, double sampleRate);

    /** \brief The circle for a dataset read from path (annotations as parsed, tracks as resampled from them); *why
        gets the figures behind the choice. Throws stplan::world::InputError("PATH: no boundary circle by the sequences'
        rule: ...") when no radius passes. */
    Circle choose(const std::vector<EthUcyReader::Annotation> &annotations, const world::MovingObstacles &tracks,
                  const std::string &path, std::string *why) const;

private:
    double safeDistance_;
    double sampleRate_;
};
}  // namespace stplan::scenarios::detail
