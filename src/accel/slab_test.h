// The robust ray/box slab test's one constant, shared by every node layout.
#pragma once

namespace rt {

// Widening the far distance by 1 + 2 gamma(3) makes the float slab test
// t = (plane - org) * invDir conservative: a box the exact ray touches is never
// missed (Ize, "Robust BVH Ray Traversal", JCGT 2013), which the watertight
// triangle test relies on. Near and far planes are picked by the sign of the
// inverse direction (Williams et al., "An Efficient and Robust Ray-Box Intersection
// Algorithm", JGT 2005), so a zero direction component, whose inverse is +-inf,
// needs no special case; a ray parallel to a slab that starts on one of its planes
// gives 0 * inf = NaN, which the comparisons ignore (the origin counts as inside).
constexpr float kFarWidening = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);

// Boxes are tested, and deferred ones skipped, against cullDistance(tMax) rather
// than the closest hit's tMax itself: a box is culled only when it starts beyond
// that hit by more than rounding explains. Two triangles hit at a shared vertex or
// edge lying on a box plane give t values equal but for a few ulps, and the box's
// rounded entry distance may lie between them; culling at tMax exactly would make
// the closer of the two depend on the order the boxes are visited in, so layouts
// and kernels (single ray, packet) would disagree. 2^-16 is far above the triangle
// test's rounding on such hits and costs no measurable extra work.
constexpr float kCullSlack = 1.0f + 0x1p-16f;
inline float cullDistance(float tMax) { return tMax * kCullSlack; }

}  // namespace rt
