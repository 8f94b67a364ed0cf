#include "scene/surface.h"

#include "core/spawn.h"

namespace rt {

namespace {

SurfacePoint triangleSurface(const Scene& scene, const Hit& hit) {
    const Triangle& tri = scene.triangles[hit.prim];
    const Vec3& p0 = scene.positions[tri.v[0]];
    const Vec3& p1 = scene.positions[tri.v[1]];
    const Vec3& p2 = scene.positions[tri.v[2]];
    const float b0 = 1.0f - hit.u - hit.v;
    SurfacePoint sp;
    // Barycentric interpolation keeps the point on the triangle's plane far better
    // than org + t dir (pbrt-v3 sec. 3.9.4).
    sp.p = b0 * p0 + hit.u * p1 + hit.v * p2;
    // The interpolation's rounding (pbrt-v3 sec. 3.9.4), and a floor of 2 ulps of the
    // triangle's longest edge. On a plane whose coordinate along its normal is small next
    // to the triangle (a ground plane at z = 0, where the first term is exactly 0 along
    // z) the first term alone would leave the origin on the plane, not on the side the
    // ray leaves to; and the triangle test's vertices relative to the origin are rounded
    // to about an ulp of the edge. With the floor, rays spawned at grazing to middle
    // angles never find the plane again, and a huge plane at z = 0 under a sky is right
    // (bench/stability; before it, 9% to 31% of such rays re-hit it and the plane came
    // out 4% dark). Rays leaving slivers need the test's own bound on t as well
    // (accel/triangle_test.h, tIsCertain): no offset this tight covers their t's error.
    // The floor is far below the first term wherever the triangle is small next to its
    // distance from the origin.
    // One square root: sqrt is monotonic and correctly rounded, so this is the longest
    // of the three lengths exactly.
    const Vec3 e0 = p1 - p0, e1 = p2 - p1, e2 = p0 - p2;
    const float longestEdge = std::sqrt(maxOf(glm::dot(e0, e0), maxOf(glm::dot(e1, e1), glm::dot(e2, e2))));
    sp.pError = errorGamma(7) * (glm::abs(b0 * p0) + glm::abs(hit.u * p1) + glm::abs(hit.v * p2)) +
                Vec3(errorGamma(2) * longestEdge);
    // From a local, not copied back out of sp: that 8-byte load straddled the two stores
    // just made of ng and waited for them (a failed store-to-load forwarding, 11% of
    // this function's time on cornell).
    const Vec3 ng = glm::normalize(glm::cross(p1 - p0, p2 - p0));
    sp.ng = ng;
    sp.ns = ng;
    const NormalIndices& ni = scene.normalIndices(hit.prim);
    if (ni[0] != kNoNormal) {
        const Vec3 n = b0 * unpackNormal(scene.normals[ni[0]]) + hit.u * unpackNormal(scene.normals[ni[1]]) +
                       hit.v * unpackNormal(scene.normals[ni[2]]);
        const float len = glm::length(n);
        if (len > 0.0f && std::isfinite(len)) {
            sp.ns = n / len;
            if (glm::dot(sp.ns, sp.ng) < 0.0f) sp.ns = -sp.ns;
        }
    }
    sp.material = tri.material;
    sp.prim = hit.prim;
    return sp;
}

SurfacePoint sphereSurface(const Scene& scene, const Ray& ray, const Hit& hit) {
    const Sphere& s = scene.spheres[hit.prim - scene.triangles.size()];
    SurfacePoint sp;
    // Reproject onto the sphere: the error of org + t dir along the ray is large,
    // the error of the reprojected point is a few ulps (pbrt-v3 sec. 3.9.4).
    const DVec3 d = DVec3(ray.org) + double(hit.t) * DVec3(ray.dir) - DVec3(s.center);
    const DVec3 dn = d / glm::length(d);
    sp.ng = Vec3(dn);
    sp.p = Vec3(DVec3(s.center) + double(s.radius) * dn);
    sp.pError = errorGamma(5) * (glm::abs(sp.p - s.center) + glm::abs(s.center));
    sp.ns = sp.ng;
    sp.material = s.material;
    sp.prim = hit.prim;
    return sp;
}

// A hit on an instance: the prototype's surface point, moved to world space. The
// point's error bound (pbrt-v3 sec. 3.9.3, a transformed point with error) covers the
// object-space bound carried through the transform and the transform's own rounding,
// and also the rounding of moving a world point back into object space, as every ray
// leaving the point is moved: a ray spawned past the world bound then starts past the
// object-space one too, and never finds the surface it leaves. Normals go by the
// inverse transpose; a mirroring transform flips the geometric normal by winding, and
// loadObj turns a mirrored mesh's triangles round so front sides stay front, so the
// plain inverse transpose is the flattened mesh's normal.
SurfacePoint instanceSurface(const Scene& scene, const Hit& hit) {
    const Instance& instance = scene.instances[hit.instanceIndex()];
    const Scene& proto = *scene.prototypes[instance.prototype];
    const SurfacePoint local = triangleSurface(proto, hit);
    const Affine& m = instance.toWorld;
    const glm::mat3 absM = m.absLinear();
    SurfacePoint sp = local;
    sp.p = m.point(local.p);
    const Vec3 toWorldError = (1.0f + errorGamma(3)) * (absM * local.pError) +
                              errorGamma(3) * (absM * glm::abs(local.p) + glm::abs(m.translation));
    const Vec3 toObjectError =
        errorGamma(3) * (instance.toObject.absLinear() * glm::abs(sp.p) + glm::abs(instance.toObject.translation));
    sp.pError = (1.0f + errorGamma(4)) * (toWorldError + absM * toObjectError);
    const glm::mat3 normalMatrix = glm::transpose(instance.toObject.linear);
    sp.ng = glm::normalize(normalMatrix * local.ng);
    sp.ns = sp.ng;
    if (local.ns != local.ng) {
        const Vec3 n = normalMatrix * local.ns;
        const float len = glm::length(n);
        if (len > 0.0f && std::isfinite(len)) {
            sp.ns = n / len;
            if (glm::dot(sp.ns, sp.ng) < 0.0f) sp.ns = -sp.ns;
        }
    }
    sp.material = instance.materialOf(proto.triangles[hit.prim]);
    sp.prim = kNoPrimitive;  // never a light: emitting instances are flattened
    return sp;
}

}  // namespace

SurfacePoint surfaceAt(const Scene& scene, const Ray& ray, const Hit& hit) {
    if (hit.onInstance()) return instanceSurface(scene, hit);
    if (hit.prim < scene.triangles.size()) return triangleSurface(scene, hit);
    return sphereSurface(scene, ray, hit);
}

float primitiveArea(const Scene& scene, uint32_t prim) {
    if (prim < scene.triangles.size()) {
        const Triangle& tri = scene.triangles[prim];
        const Vec3& p0 = scene.positions[tri.v[0]];
        return 0.5f * glm::length(glm::cross(scene.positions[tri.v[1]] - p0, scene.positions[tri.v[2]] - p0));
    }
    const float r = scene.spheres[prim - scene.triangles.size()].radius;
    return 4.0f * kPi * r * r;
}

}  // namespace rt
