#include "scene/recenter.h"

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
    for (const Instance& instance : scene.instances) {
        // The corners of the prototype's box, placed: a box around the placed mesh.
        Vec3 plo, phi;
        if (!geometryBounds(*scene.prototypes[instance.prototype], plo, phi)) continue;
        for (int corner = 0; corner < 8; ++corner) {
            const Vec3 p = instance.toWorld.point(
                Vec3(corner & 1 ? phi.x : plo.x, corner & 2 ? phi.y : plo.y, corner & 4 ? phi.z : plo.z));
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
