// The ray-query interface the integrators see. It knows triangles, spheres and
// rays, nothing of materials or lights. Primitive ids: triangles 0..T-1 in the
// order given, then spheres T..T+S-1.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

#include "core/ray.h"
#include "scene/scene.h"

namespace rt {

struct AccelStats {
    size_t nodes = 0;
    size_t leaves = 0;
    int depth = 0;
    double sahCost = 0.0;
    double buildSeconds = 0.0;
    size_t bytes = 0;
};

class Accel {
public:
    virtual ~Accel() = default;
    // Closest hit with t in (0, ray.tMax]; returns false and leaves hit untouched on a miss.
    virtual bool intersect(const Ray& ray, Hit& hit) const = 0;
    // Whether anything is hit with t in (0, ray.tMax); stops at the first hit found.
    virtual bool occluded(const Ray& ray) const = 0;
    virtual AccelStats stats() const = 0;
};

// Binned-SAH BVH over the scene's triangles and spheres.
std::unique_ptr<Accel> buildAccel(const Scene& scene);

}  // namespace rt
