#include "scene/recenter.h"

#include <algorithm>
#include <vector>

namespace rt {

bool geometryBounds(const Scene& scene, Vec3& lo, Vec3& hi) {
    lo = Vec3(kInfinity);
    hi = Vec3(-kInfinity);
    for (const Triangle& tri : scene.triangles)
        for (const uint32_t v : tri.v) {
            lo = glm::min(lo, scene.positions[v]);
            hi = glm::max(hi, scene.positions[v]);
        }
    for (const Sphere& s : scene.spheres) {
        lo = glm::min(lo, s.center - Vec3(s.radius));
        hi = glm::max(hi, s.center + Vec3(s.radius));
    }
    // Instances: their triangles' vertices placed, so the box is the flattened scene's.
    std::vector<std::vector<uint32_t>> used(scene.prototypes.size());
    for (const Instance& instance : scene.instances) {
        const Scene& proto = *scene.prototypes[instance.prototype];
        std::vector<uint32_t>& vertices = used[instance.prototype];
        if (vertices.empty()) {
            for (const Triangle& tri : proto.triangles) vertices.insert(vertices.end(), tri.v.begin(), tri.v.end());
            std::sort(vertices.begin(), vertices.end());
            vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
        }
        for (const uint32_t v : vertices) {
            const Vec3 p = instance.toWorld.point(proto.positions[v]);
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
    }
    return lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z;
}

Vec3 renderOrigin(const Scene& scene) {
    Vec3 lo, hi;
    if (!geometryBounds(scene, lo, hi)) return Vec3(0.0f);
    const Vec3 origin = glm::clamp(scene.camera.eye, lo, hi);
    if (!isFinite(origin)) return Vec3(0.0f);
    // Coordinates no larger than the box's own size gain nothing from a move (and each
    // would round once): scenes already around the origin stay as they are.
    return maxComponent(glm::abs(origin)) > maxComponent(hi - lo) ? origin : Vec3(0.0f);
}

Vec3 moveToRenderOrigin(Scene& scene) {
    const Vec3 origin = renderOrigin(scene);
    if (origin == Vec3(0.0f)) return origin;
    for (Vec3& p : scene.positions) p -= origin;
    for (Sphere& s : scene.spheres) s.center -= origin;
    for (PointLight& l : scene.pointLights) l.position -= origin;
    for (Instance& instance : scene.instances) {  // the prototypes stay in their own space
        Affine toWorld = instance.toWorld;
        toWorld.translation -= origin;
        instance = makeInstance(instance.prototype, toWorld, instance.material);
    }
    scene.camera.eye -= origin;
    return origin;
}

}  // namespace rt
