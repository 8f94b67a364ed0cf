#include "integrator/radiosity_mesh.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <tuple>

#include "core/spawn.h"
#include "core/warp.h"
#include "scene/input_error.h"

namespace rt {

namespace {

constexpr double kTwoPi = 6.283185307179586;

// Patches of a triangle grid with n parts per edge: rows j = 0..n-1 along v2, each
// with n - j "up" cells (corners (i,j), (i+1,j), (i,j+1)) interleaved with n - j - 1
// "down" cells (corners (i+1,j+1), (i,j+1), (i+1,j)); row j starts at j (2n - j).
uint32_t triangleCell(uint32_t n, uint32_t i, uint32_t j, bool down) {
    return j * (2 * n - j) + 2 * i + (down ? 1 : 0);
}

float longestEdge(const Scene& scene, const Triangle& t) {
    const Vec3& a = scene.positions[t.v[0]];
    const Vec3& b = scene.positions[t.v[1]];
    const Vec3& c = scene.positions[t.v[2]];
    return std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
}

// Grid sizes for one primitive, in double so that a tiny patch size cannot overflow.
struct GridSize {
    double n, nPhi;
    double cells() const { return nPhi > 0.0 ? n * nPhi : n * n; }
};

GridSize gridSize(const Scene& scene, uint32_t prim, float patchSize) {
    if (prim < scene.triangles.size())
        return {std::max(1.0, std::ceil(double(longestEdge(scene, scene.triangles[prim])) / patchSize)), 0.0};
    const double r = scene.spheres[prim - scene.triangles.size()].radius;
    return {std::max(2.0, std::ceil(kPi * r / patchSize)), std::max(3.0, std::ceil(kTwoPi * r / patchSize))};
}

std::string quotedList(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "'" : ", '") + n + "'";
    return s;
}

// Exact bit pattern of a point (with -0 folded into +0), for finding shared corners.
std::array<uint32_t, 3> positionKey(const Vec3& p) {
    std::array<uint32_t, 3> key;
    for (int a = 0; a < 3; ++a) {
        const float v = p[a] + 0.0f;
        std::memcpy(&key[a], &v, sizeof(float));
    }
    return key;
}

}  // namespace

RadiosityMesh::RadiosityMesh(const Scene& scene, float patchSize, size_t maxPatches)
    : scene_(scene), patchSize_(patchSize) {
    // Patches live on the scene's own primitives; meshing instances would copy them all.
    if (!scene.instances.empty())
        throw InputError("radiosity: the scene has instances, which radiosity does not mesh; use `mesh` lines "
                         "instead of `instance` (or a path-tracing integrator)");
    const uint32_t prims = static_cast<uint32_t>(scene.primitiveCount());
    double total = 0.0;
    for (uint32_t prim = 0; prim < prims; ++prim) total += gridSize(scene, prim, patchSize).cells();
    if (total > double(maxPatches)) {
        char line[200];
        std::snprintf(line, sizeof line, "radiosity: patch size %g gives %.0f patches, more than the limit of %zu; "
                      "use a larger patch size", double(patchSize), total, maxPatches);
        throw InputError(line);
    }

    patches_.reserve(static_cast<size_t>(total));
    corners_.reserve(static_cast<size_t>(total));
    grids_.resize(prims);
    for (uint32_t prim = 0; prim < prims; ++prim) {
        if (isSphere(prim)) meshSphere(prim);
        else meshTriangle(prim);
    }
    shareCorners();

    // One warning naming the materials cut down to their diffuse part.
    std::vector<bool> used(scene.materials.size(), false);
    for (const Patch& p : patches_) used[p.material] = true;
    std::vector<std::string> nonDiffuse;
    for (size_t m = 0; m < used.size(); ++m) {
        const Material& mat = scene.materials[m];
        if (used[m] && (!isBlack(mat.ks) || !isBlack(mat.km))) nonDiffuse.push_back(mat.name);
    }
    if (!nonDiffuse.empty())
        warnings_.push_back("radiosity: material(s) " + quotedList(nonDiffuse) +
                            " have glossy, mirror or glass parts: treated as their diffuse part kd only");
}

void RadiosityMesh::addPatch(uint32_t prim, const std::array<Vec3, 4>& corners, float area, const Vec3& centre,
                             const Vec3& normal) {
    const uint32_t material =
        isSphere(prim) ? scene_.spheres[prim - scene_.triangles.size()].material : scene_.triangles[prim].material;
    const Material& m = scene_.materials[material];
    Patch p;
    p.prim = prim;
    p.material = material;
    p.area = area;
    p.centre = centre;
    p.normal = normal;
    p.rho = m.kd;
    p.emitted = kPi * m.ke;
    patches_.push_back(p);
    corners_.push_back(corners);
}

// Grid points on a shared edge are computed from the edge's two scene vertices in a
// fixed order, so the triangles on either side get bit-identical points.
Vec3 RadiosityMesh::triangleGridPoint(const Triangle& tri, uint32_t n, uint32_t i, uint32_t j) const {
    const uint32_t k[3] = {n - i - j, i, j};  // barycentrics times n
    for (int e = 0; e < 3; ++e) {
        if (k[e] != 0) continue;
        int a = (e + 1) % 3, b = (e + 2) % 3;
        if (tri.v[a] > tri.v[b]) std::swap(a, b);
        const Vec3& pa = scene_.positions[tri.v[a]];
        const Vec3& pb = scene_.positions[tri.v[b]];
        if (k[b] == 0) return pa;
        if (k[b] == n) return pb;
        return pa + (float(k[b]) / float(n)) * (pb - pa);
    }
    const Vec3& p0 = scene_.positions[tri.v[0]];
    return p0 + (float(i) / float(n)) * (scene_.positions[tri.v[1]] - p0) +
           (float(j) / float(n)) * (scene_.positions[tri.v[2]] - p0);
}

void RadiosityMesh::meshTriangle(uint32_t prim) {
    const Triangle& tri = scene_.triangles[prim];
    const uint32_t n = static_cast<uint32_t>(gridSize(scene_, prim, patchSize_).n);
    // The error floor surfaceAt gives every point of a triangle (scene/surface.cpp): the
    // watertight test's t errs at the scale of the triangle, so on a plane such as z = 0,
    // where a point's own error along the normal is 0, rays leaving at grazing angles
    // would find the plane again (form factors from a unit square at z = 0 came out 5% low).
    grids_[prim] = {static_cast<uint32_t>(patches_.size()), n, 0, errorGamma(2) * longestEdge(scene_, tri)};
    const Vec3& p0 = scene_.positions[tri.v[0]];
    const Vec3 cross = glm::cross(scene_.positions[tri.v[1]] - p0, scene_.positions[tri.v[2]] - p0);
    const Vec3 normal = glm::normalize(cross);
    const float area = 0.5f * glm::length(cross) / float(n * n);
    auto add = [&](std::array<uint32_t, 2> a, std::array<uint32_t, 2> b, std::array<uint32_t, 2> c) {
        const std::array<Vec3, 4> corners = {triangleGridPoint(tri, n, a[0], a[1]),
                                             triangleGridPoint(tri, n, b[0], b[1]),
                                             triangleGridPoint(tri, n, c[0], c[1]), Vec3(0.0f)};
        addPatch(prim, corners, area, (corners[0] + corners[1] + corners[2]) / 3.0f, normal);
    };
    for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i + j < n; ++i) {
            add({i, j}, {i + 1, j}, {i, j + 1});
            if (i + j + 1 < n) add({i + 1, j + 1}, {i, j + 1}, {i + 1, j});
        }
}

// Poles are placed exactly, and longitude wraps, so neighbouring cells share corners.
Vec3 RadiosityMesh::sphereGridPoint(const Sphere& s, const Grid& g, uint32_t band, uint32_t sector) const {
    if (band == 0) return s.center + Vec3(0.0f, 0.0f, s.radius);
    if (band == g.n) return s.center - Vec3(0.0f, 0.0f, s.radius);
    const double theta = kPi * double(band) / g.n;
    const double phi = kTwoPi * double(sector % g.nPhi) / g.nPhi;
    const DVec3 d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    return Vec3(DVec3(s.center) + double(s.radius) * d);
}

void RadiosityMesh::meshSphere(uint32_t prim) {
    const Sphere& s = scene_.spheres[prim - scene_.triangles.size()];
    const GridSize size = gridSize(scene_, prim, patchSize_);
    const Grid g{static_cast<uint32_t>(patches_.size()), static_cast<uint32_t>(size.n),
                 static_cast<uint32_t>(size.nPhi)};
    grids_[prim] = g;
    const double dPhi = kTwoPi / g.nPhi;
    for (uint32_t band = 0; band < g.n; ++band)
        for (uint32_t sector = 0; sector < g.nPhi; ++sector) {
            const double theta0 = kPi * band / g.n, theta1 = kPi * (band + 1) / g.n;
            const float area = float(double(s.radius) * s.radius * dPhi * (std::cos(theta0) - std::cos(theta1)));
            const std::array<Vec3, 4> corners = {
                sphereGridPoint(s, g, band, sector), sphereGridPoint(s, g, band, sector + 1),
                sphereGridPoint(s, g, band + 1, sector + 1), sphereGridPoint(s, g, band + 1, sector)};
            const double thetaMid = 0.5 * (theta0 + theta1), phiMid = dPhi * (sector + 0.5);
            const Vec3 n(DVec3(std::sin(thetaMid) * std::cos(phiMid), std::sin(thetaMid) * std::sin(phiMid),
                               std::cos(thetaMid)));
            addPatch(prim, corners, area, s.center + s.radius * n, n);
        }
}

PatchSample RadiosityMesh::spherePoint(uint32_t i, float cosTheta, float phi) const {
    const Sphere& s = scene_.spheres[patches_[i].prim - scene_.triangles.size()];
    const float sinTheta = std::sqrt(std::fmax(0.0f, 1.0f - cosTheta * cosTheta));
    PatchSample ps;
    ps.n = Vec3(sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta);
    ps.p = s.center + s.radius * ps.n;
    ps.pError = errorGamma(5) * (glm::abs(ps.p - s.center) + glm::abs(s.center));
    return ps;
}

PatchSample RadiosityMesh::sample(uint32_t i, Vec2 u) const {
    const Patch& patch = patches_[i];
    const Grid& g = grids_[patch.prim];
    if (isSphere(patch.prim)) {
        // Uniform in cos(theta) and phi is uniform in area (Archimedes).
        const uint32_t cell = i - g.firstPatch, band = cell / g.nPhi, sector = cell % g.nPhi;
        const float cos0 = std::cos(kPi * float(band) / float(g.n));
        const float cos1 = std::cos(kPi * float(band + 1) / float(g.n));
        const float phi = float(kTwoPi) * (float(sector) + u.y) / float(g.nPhi);
        return spherePoint(i, cos0 + u.x * (cos1 - cos0), phi);
    }
    const std::array<Vec3, 4>& c = corners_[i];
    const Vec2 b = sampleUniformTriangle(u);
    const float b0 = 1.0f - b.x - b.y;
    PatchSample ps;
    ps.p = b0 * c[0] + b.x * c[1] + b.y * c[2];
    ps.pError = errorGamma(7) * (glm::abs(b0 * c[0]) + glm::abs(b.x * c[1]) + glm::abs(b.y * c[2])) + g.margin;
    ps.n = patch.normal;
    return ps;
}

PatchSample RadiosityMesh::centrePoint(uint32_t i) const {
    const Patch& patch = patches_[i];
    if (isSphere(patch.prim)) return spherePoint(i, patch.normal.z, std::atan2(patch.normal.y, patch.normal.x));
    const std::array<Vec3, 4>& c = corners_[i];
    PatchSample ps;
    ps.p = patch.centre;
    ps.pError = errorGamma(7) * (glm::abs(c[0]) + glm::abs(c[1]) + glm::abs(c[2])) + grids_[patch.prim].margin;
    ps.n = patch.normal;
    return ps;
}

PatchPoint RadiosityMesh::locate(const SurfacePoint& sp, const Hit& hit) const {
    const Grid& g = grids_[hit.prim];
    PatchPoint pp;
    if (isSphere(hit.prim)) {
        const float theta = std::acos(std::clamp(sp.ng.z, -1.0f, 1.0f));
        float phi = std::atan2(sp.ng.y, sp.ng.x);
        if (phi < 0.0f) phi += float(kTwoPi);
        const float t = theta * float(g.n) / kPi, s = phi * float(g.nPhi) / float(kTwoPi);
        const uint32_t band = std::min(static_cast<uint32_t>(t), g.n - 1);
        const uint32_t sector = std::min(static_cast<uint32_t>(s), g.nPhi - 1);
        const float ft = t - float(band), fs = s - float(sector);
        pp.patch = g.firstPatch + band * g.nPhi + sector;
        pp.weight = {(1.0f - fs) * (1.0f - ft), fs * (1.0f - ft), fs * ft, (1.0f - fs) * ft};
        return pp;
    }
    const float a = std::fmax(0.0f, hit.u) * float(g.n), b = std::fmax(0.0f, hit.v) * float(g.n);
    const uint32_t j = std::min(static_cast<uint32_t>(b), g.n - 1);
    const uint32_t i = std::min(static_cast<uint32_t>(a), g.n - 1 - j);
    const float fa = a - float(i), fb = b - float(j);
    const bool down = fa + fb > 1.0f && i + j + 1 < g.n;
    pp.patch = g.firstPatch + triangleCell(g.n, i, j, down);
    if (down) pp.weight = {fa + fb - 1.0f, 1.0f - fa, 1.0f - fb, 0.0f};
    else pp.weight = {1.0f - fa - fb, fa, fb, 0.0f};
    return pp;
}

// Corners at bit-identical positions are found by sorting; at each position, the
// corners split into vertices by surface (same material, and same sphere or coplanar).
void RadiosityMesh::shareCorners() {
    struct Corner {
        std::array<uint32_t, 3> key;
        uint32_t patch, k;
    };
    std::vector<Corner> all;
    all.reserve(4 * patches_.size());
    for (uint32_t p = 0; p < patches_.size(); ++p) {
        const int count = cornerCount(p);
        for (int k = 0; k < count; ++k) all.push_back({positionKey(corners_[p][k]), p, uint32_t(k)});
    }
    std::sort(all.begin(), all.end(), [](const Corner& x, const Corner& y) {
        return std::tie(x.key, x.patch, x.k) < std::tie(y.key, y.patch, y.k);
    });
    auto sameSurface = [&](uint32_t a, uint32_t b) {
        const Patch& pa = patches_[a];
        const Patch& pb = patches_[b];
        if (pa.material != pb.material || isSphere(pa.prim) != isSphere(pb.prim)) return false;
        return isSphere(pa.prim) ? pa.prim == pb.prim : glm::dot(pa.normal, pb.normal) > 0.9999f;
    };
    vertexOf_.assign(patches_.size(), {0, 0, 0, 0});
    std::vector<std::pair<uint32_t, uint32_t>> vertices;  // at this position: (a patch on it, vertex id)
    for (size_t begin = 0, end; begin < all.size(); begin = end) {
        for (end = begin; end < all.size() && all[end].key == all[begin].key; ++end) {}
        vertices.clear();
        for (size_t c = begin; c < end; ++c) {
            const Corner& corner = all[c];
            auto v = std::find_if(vertices.begin(), vertices.end(),
                                  [&](const auto& pv) { return sameSurface(pv.first, corner.patch); });
            if (v == vertices.end()) {
                vertices.push_back({corner.patch, static_cast<uint32_t>(vertexCount_++)});
                v = vertices.end() - 1;
            }
            vertexOf_[corner.patch][corner.k] = v->second;
        }
    }
}

std::vector<Spectrum> RadiosityMesh::cornerAverages(const std::vector<Spectrum>& perPatch) const {
    std::vector<DVec3> sum(vertexCount_, DVec3(0.0));
    std::vector<double> weight(vertexCount_, 0.0);
    for (uint32_t p = 0; p < patches_.size(); ++p) {
        const std::array<uint32_t, 4>& v = vertexOf_[p];
        const int count = cornerCount(p);
        for (int k = 0; k < count; ++k) {
            // A pole cell has two corners on one vertex: count the patch there once.
            if (std::find(v.begin(), v.begin() + k, v[k]) != v.begin() + k) continue;
            sum[v[k]] += double(patches_[p].area) * DVec3(perPatch[p]);
            weight[v[k]] += patches_[p].area;
        }
    }
    std::vector<Spectrum> out(4 * patches_.size(), Spectrum(0.0f));
    for (uint32_t p = 0; p < patches_.size(); ++p) {
        const int count = cornerCount(p);
        for (int k = 0; k < count; ++k) {
            const uint32_t v = vertexOf_[p][k];
            if (weight[v] > 0.0) out[4 * p + k] = Spectrum(sum[v] / weight[v]);
        }
    }
    return out;
}

}  // namespace rt
