// The scene cut into radiosity patches (elements of constant radiosity, Goral et al.
// 1984; Cohen & Wallace 1993). A triangle of longest edge e is split into n^2
// similar triangles, n = ceil(e / patchSize), by cutting every edge into n parts; a
// sphere into a latitude-longitude grid of cells whose edges are at most patchSize.
// Both grids are regular, so the patch under a ray hit follows from the hit's
// barycentrics (or direction from the centre) in O(1): the scene's own BVH finds it.
//
// Patches are one-sided: they reflect and emit on the front (the triangle's winding
// normal, the sphere's outside); light arriving at a back side is absorbed. Each patch
// reflects its material's diffuse part kd only (glossy, mirror and glass parts are
// dropped, with a warning) and emits radiosity Be = pi * ke from the front.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/ray.h"
#include "scene/scene.h"
#include "scene/surface.h"

namespace rt {

struct Patch {
    uint32_t prim = 0;      // scene primitive it is part of
    uint32_t material = 0;
    float area = 0.0f;
    Vec3 centre;            // triangle centroid, or sphere cell's mid-parameter point
    Vec3 normal;            // unit front normal at the centre
    Spectrum rho{0.0f};     // diffuse reflectance kd
    Spectrum emitted{0.0f}; // Be = pi * ke, from the front
};

// A point on a patch, ready to leave it (offsetRayOrigin).
struct PatchSample {
    Vec3 p, pError, n;
};

// The patch under a surface point, and the bilinear or barycentric weights of its
// corners at that point (triangles use three corners, sphere cells four).
struct PatchPoint {
    uint32_t patch = 0;
    std::array<float, 4> weight{};
};

class RadiosityMesh {
public:
    // patchSize > 0, in scene units. Throws InputError when the mesh would have more
    // than maxPatches patches.
    RadiosityMesh(const Scene& scene, float patchSize, size_t maxPatches);

    size_t size() const { return patches_.size(); }
    const Patch& operator[](size_t i) const { return patches_[i]; }
    float patchSize() const { return patchSize_; }
    // Lines for the user about approximations made (non-diffuse materials).
    const std::vector<std::string>& warnings() const { return warnings_; }

    // The patch containing sp (a hit of primitive hit.prim, any side).
    PatchPoint locate(const SurfacePoint& sp, const Hit& hit) const;
    // Point on patch i, uniform over its area for u uniform in [0,1)^2.
    PatchSample sample(uint32_t i, Vec2 u) const;
    // Point at patch i's centre (the hemicube's eye).
    PatchSample centrePoint(uint32_t i) const;

    // Nodal averaging (Cohen & Wallace 1993): per shared vertex, the area-weighted
    // mean of perPatch over the patches around it that lie on the same smooth surface
    // (same material, and same sphere or coplanar triangles). Returns one value per
    // patch corner, 4 per patch, for interpolation with PatchPoint::weight.
    std::vector<Spectrum> cornerAverages(const std::vector<Spectrum>& perPatch) const;

private:
    // How the patches of one scene primitive are laid out: firstPatch + cell index.
    struct Grid {
        uint32_t firstPatch = 0;
        uint32_t n = 1;     // triangle: parts per edge; sphere: latitude bands
        uint32_t nPhi = 0;  // sphere: longitude sectors (0 for triangles)
        float margin = 0.0f;  // triangle: floor of a point's error (as surfaceAt's)
    };

    bool isSphere(uint32_t prim) const { return prim >= scene_.triangles.size(); }
    int cornerCount(uint32_t patch) const { return isSphere(patches_[patch].prim) ? 4 : 3; }
    void meshTriangle(uint32_t prim);
    void meshSphere(uint32_t prim);
    void addPatch(uint32_t prim, const std::array<Vec3, 4>& corners, float area, const Vec3& centre,
                  const Vec3& normal);
    Vec3 triangleGridPoint(const Triangle& tri, uint32_t n, uint32_t i, uint32_t j) const;
    Vec3 sphereGridPoint(const Sphere& s, const Grid& g, uint32_t band, uint32_t sector) const;
    PatchSample spherePoint(uint32_t i, float cosTheta, float phi) const;
    void shareCorners();

    const Scene& scene_;
    float patchSize_;
    std::vector<Patch> patches_;
    std::vector<Grid> grids_;                        // per scene primitive
    std::vector<std::array<Vec3, 4>> corners_;       // per patch, for sampling and sharing
    std::vector<std::array<uint32_t, 4>> vertexOf_;  // per patch corner: shared vertex id
    size_t vertexCount_ = 0;
    std::vector<std::string> warnings_;
};

}  // namespace rt
