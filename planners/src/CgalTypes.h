#pragma once

// The one place where stplan names CGAL types. Private to planners/src: CGAL's Triangulation_2 is GPL-3.0-or-later
// (or commercial), and its headers are heavy, so no public header includes this file.

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

namespace stplan::planners::detail
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;
/** A vertex knows which obstacle it is (its index in the prediction), or a negative number for a boundary vertex. */
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
/** A face knows its id in its slice (-1 for infinite faces). */
using FaceBase = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;
using DataStructure = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, DataStructure>;
}  // namespace stplan::planners::detail
