// Texture lookups at a hit, for the path-tracing kernels with textures (integrator/kernel.h):
// the hit's texture coordinates, its footprint from the ray cone, the material with its
// maps applied, the alpha cut-out test, and a textured emitter's radiance at a point.
//
// Ray cones (Akenine-Moller et al., "Improved Shader and Texture Level of Detail Using
// Ray Cones", JCGT 2021): a camera ray's cone opens by the pixel's angle, 2 tan(fov/2) /
// height; its width after a path length s is that angle times s. Every bounce keeps the
// camera's angle (curvature and roughness are not followed: pbrt-v4 approximates the
// footprint of non-specular bounces from the camera the same way). The footprint in uv
// units is width / |cos| times sqrt(uv area / world area) of the triangle (their eq. 34).
#pragma once
#include "core/ray.h"
#include "scene/scene.h"
#include "scene/surface.h"

namespace rt {

// The pixel's cone angle of a pinhole camera of this field of view and image height.
float pixelSpreadAngle(const Camera& camera);

// Texture coordinates of the point with barycentrics (b1, b2) of the scene's own
// primitive prim (uv 0 for a triangle without, or a sphere).
Vec2 uvAt(const Scene& scene, uint32_t prim, float b1, float b2);
// ... of a hit, on the scene's own primitives or on an instance (its prototype's uvs).
Vec2 uvAt(const Scene& scene, const Hit& hit);

// The uv width of a cone of world width `coneWidth` meeting hit's primitive along unit dir.
float uvFootprint(const Scene& scene, const Hit& hit, const Vec3& dir, float coneWidth);

// Whether material m (with a map_d) is cut out at uv: alpha below kAlphaCutoff, read at
// the finest level so that every ray (camera, path, shadow) sees the same holes.
bool cutOutAt(const Scene& scene, const Material& m, Vec2 uv);

// base with its maps read at uv over a footprint uvWidth (kd, ks, ns, roughness, metallic)
// and emissionWidth (ke): every field but the name copied into out, which the caller keeps
// to avoid allocation. The BSDF is then made from out as from a material without maps.
void applyTextures(const Scene& scene, const Material& base, Vec2 uv, float uvWidth, float emissionWidth,
                   Material& out);

// The shading normal at hit (sp its surface point) with material m's normal map (norm)
// and then its bump map applied, read at uv over the footprint uvWidth; unit, in sp.ng's
// hemisphere. sp.ns where the triangle has no uvs or degenerate ones (or on a sphere).
// The tangent frame is the triangle's dp/du and dp/dv (world space: an instance's through
// its toWorld), Gram-Schmidt against sp.ns. A normal map is tangent-space, OpenGL's +Y
// (green toward +v), n = 2c - 1 along (tangent, bitangent, sp.ns). A bump map is a height
// times m.textures.bumpMultiplier, differenced over half the footprint or, at the finest
// level, a texel (pbrt-v4's BumpMap, without its dn/du term: triangles are flat).
Vec3 perturbedNormal(const Scene& scene, const Hit& hit, const SurfacePoint& sp, const Material& m, Vec2 uv,
                     float uvWidth);

// The factor by which a map_Ke scales emitting triangle prim's Ke at world point p on it
// (finest level, as every estimator that meets the emitter reads it); 1 without a map.
Spectrum emissionTextureAt(const Scene& scene, uint32_t prim, const Vec3& p);

}  // namespace rt
