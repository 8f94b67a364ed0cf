// Rendering coordinates near the origin. Float positions are coarse far from the origin
// (an ulp is 0.0078 at 1e5), and every error bound that keeps rays off the surfaces they
// leave grows with the coordinates: a scene modelled at 1e5 from its origin leaks light
// through walls a few ulps thick. Radiance does not depend on where the origin is, so
// the renderer moves it: the whole scene (primitives, lights, camera) is translated,
// once, before the accel is built. Directions, areas and distances do not change.
#pragma once
#include "scene/scene.h"

namespace rt {

// The bounding box of the triangles, spheres and instances (their triangles' vertices
// placed: the flattened scene's box); false when there is no geometry.
bool geometryBounds(const Scene& scene, Vec3& lo, Vec3& hi);

// The point the scene is moved to the origin from: the camera's eye clamped to the
// bounding box of the geometry (triangles and spheres): the camera itself when it is
// inside the box (camera-relative coordinates), else the box's nearest point, so that
// a distant camera never makes the geometry's coordinates larger than the box.
// (0, 0, 0) where that point is no farther from the origin than the box is large (the
// scene is already around the origin: built-in scenes are) or there is no geometry.
Vec3 renderOrigin(const Scene& scene);

// Translates every position (vertices, sphere centres, instance translations, point
// lights, the camera's eye)
// by -renderOrigin(scene) and returns that origin: a position reported in rendering
// coordinates is that plus the returned origin in the scene's own. Each coordinate is
// rounded once (exactly when it lies within a factor 2 of the origin's, as near the
// camera of a far-away scene: Sterbenz). A tiny triangle the rounding leaves without
// area stays: zero-area triangles are never hit and never lights (bench/stability's
// degenerate furnace renders them).
Vec3 moveToRenderOrigin(Scene& scene);

}  // namespace rt
