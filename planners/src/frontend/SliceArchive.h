#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "frontend/TriangleSlice.h"

namespace stplan::planners::detail
{
/** \brief The slices one TimedTriangleGraph built, kept after its planning call (TimedTriangleGraph::archiveInto)
    so that the next call's graph can move its slices from them (TimedTriangleGraph::useArchive): consecutive calls
    slice nearly the same times of nearly the same prediction. */
struct SliceArchive
{
    /** The boundary vertices of the graph: slices are reused only with the same ones. */
    std::vector<Eigen::Vector2d> boundaryVertices;
    /** The track id of each obstacle label of that call's prediction. */
    std::vector<int> ids;
    /** The built slices and their times, s. */
    std::vector<double> times;
    std::vector<std::unique_ptr<TriangleSlice>> slices;
};
}  // namespace stplan::planners::detail
