// Triangulation of one polygon face (OBJ n-gons, scene-file quads): ear clipping in
// the polygon's best-fit plane, so concave faces come out right where a fan would not.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/math.h"

namespace rt {

// Faces with more vertices must be convex: ear clipping costs O(n * reflex vertices),
// which at a million vertices would run for hours.
constexpr size_t kMaxEarClipVertices = 10000;

// Appends polygon.size() - 2 triangles, as indices into polygon, to out. They keep the
// polygon's winding (the side its Newell normal points to is their front). Collinear
// and repeated vertices are fine: they yield zero-area triangles, which the caller's
// Scene::addTriangle drops and counts. A polygon with no plane at all (every vertex
// on one line) yields only such triangles. Self-intersecting polygons still yield
// n - 2 triangles, not all of them sensible.
// Returns false, appending nothing, when the polygon has over kMaxEarClipVertices
// vertices and is not convex, or is so tangled that clipping exceeds its work limit.
bool triangulatePolygon(const std::vector<Vec3>& polygon, std::vector<std::array<uint32_t, 3>>& out);

}  // namespace rt
