// What the integrators need to know about a ray's hit point.
#pragma once
#include "core/ray.h"
#include "scene/scene.h"

namespace rt {

struct SurfacePoint {
    Vec3 p;
    Vec3 pError;        // absolute floating-point error bound of p, per axis
    Vec3 ng;            // unit geometric normal: triangle winding, or sphere outward
    Vec3 ns;            // unit shading normal, in ng's hemisphere (ng when flat)
    uint32_t material = 0;
    uint32_t prim = 0;  // kNoPrimitive on an instance (scene/instance.h): never a light
};

// The surface point of a valid hit of ray.
SurfacePoint surfaceAt(const Scene& scene, const Ray& ray, const Hit& hit);

// Area of primitive prim (triangles first, then spheres).
float primitiveArea(const Scene& scene, uint32_t prim);

// The material of a valid hit, surfaceAt(...).material without the rest of the point.
inline uint32_t materialAt(const Scene& scene, const Hit& hit) {
    if (hit.onInstance()) {
        const Instance& instance = scene.instances[hit.instanceIndex()];
        return instance.materialOf(scene.prototypes[instance.prototype]->triangles[hit.prim]);
    }
    return hit.prim < scene.triangles.size() ? scene.triangles[hit.prim].material
                                             : scene.spheres[hit.prim - scene.triangles.size()].material;
}

// Radiance emitted by material m toward w (unit, pointing away from the surface)
// at a point with geometric normal ng: front side only unless two-sided.
inline Spectrum emittedRadiance(const Material& m, const Vec3& ng, const Vec3& w) {
    if (m.twoSidedEmission || glm::dot(ng, w) > 0.0f) return m.ke;
    return Spectrum(0.0f);
}

}  // namespace rt
