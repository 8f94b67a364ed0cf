#include "light/light_set.h"

#include <algorithm>
#include <array>
#include <map>

#include "core/spawn.h"
#include "core/warp.h"
#include "light/spherical_triangle.h"
#include "scene/surface.h"

namespace rt {

namespace {

// Radius of a sphere around the scene's geometry (for the power of lights at infinity).
float sceneRadius(const Scene& scene) {
    Vec3 lo(kInfinity), hi(-kInfinity);
    for (const Vec3& p : scene.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    for (const Sphere& s : scene.spheres) {
        lo = glm::min(lo, s.center - Vec3(s.radius));
        hi = glm::max(hi, s.center + Vec3(s.radius));
    }
    if (!(lo.x <= hi.x)) return 1.0f;
    return 0.5f * glm::length(hi - lo);
}

// The bits of an emitting primitive's geometry: a triangle's corners from its smallest
// one on, in winding order (the same triangle listed from another corner gives the same
// key; the reversed winding, which emits to the other side, does not), or a sphere's
// centre and radius.
using GeometryKey = std::array<uint32_t, 10>;

GeometryKey geometryKey(const Scene& scene, uint32_t prim) {
    GeometryKey key{};
    if (prim < scene.triangles.size()) {
        std::array<std::array<uint32_t, 3>, 3> corners;
        for (int i = 0; i < 3; ++i) {
            const Vec3& p = scene.positions[scene.triangles[prim].v[i]];
            corners[i] = {floatToBits(p.x), floatToBits(p.y), floatToBits(p.z)};
        }
        const int first = int(std::min_element(corners.begin(), corners.end()) - corners.begin());
        for (int i = 0; i < 9; ++i) key[i] = corners[(first + i / 3) % 3][i % 3];
    } else {
        const Sphere& s = scene.spheres[prim - scene.triangles.size()];
        key = {floatToBits(s.center.x), floatToBits(s.center.y), floatToBits(s.center.z), floatToBits(s.radius), 0, 0, 0, 0, 0, 1};
    }
    return key;
}

// Triangle `prim` of the scene in double: exact copies of the float corners.
std::array<DVec3, 3> cornersOf(const Scene& scene, uint32_t prim) {
    const Triangle& t = scene.triangles[prim];
    return {DVec3(scene.positions[t.v[0]]), DVec3(scene.positions[t.v[1]]), DVec3(scene.positions[t.v[2]])};
}

DVec3 normalOf(const std::array<DVec3, 3>& p) { return glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0])); }

int dominantAxis(const DVec3& n) {
    const DVec3 a = glm::abs(n);
    return a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
}

// The 2D coordinates of p with axis `drop` left out.
struct Flat {
    double x, y;
};
Flat flatten(const DVec3& p, int drop) { return {p[(drop + 1) % 3], p[(drop + 2) % 3]}; }

double edgeFunction(const Flat& a, const Flat& b, const Flat& q) { return (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x); }

// Whether q, projected along the triangle's dominant normal axis, lies in it (edges included).
bool containsProjected(const std::array<DVec3, 3>& p, const DVec3& q) {
    const int drop = dominantAxis(normalOf(p));
    const Flat a = flatten(p[0], drop), b = flatten(p[1], drop), c = flatten(p[2], drop), f = flatten(q, drop);
    const double e0 = edgeFunction(b, c, f), e1 = edgeFunction(c, a, f), e2 = edgeFunction(a, b, f);
    return (e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0) || (e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0);
}

// Whether two triangles' interiors overlap in the 2D projection dropping axis `drop`
// (separating axis test over their six edges; triangles that only touch, as neighbours
// sharing an edge do exactly, are separated).
bool overlapProjected(const std::array<DVec3, 3>& p, const std::array<DVec3, 3>& q, int drop) {
    Flat a[3], b[3];
    for (int i = 0; i < 3; ++i) {
        a[i] = flatten(p[i], drop);
        b[i] = flatten(q[i], drop);
    }
    for (const Flat* t : {a, b})
        for (int e = 0; e < 3; ++e) {
            const Flat& u = t[e];
            const Flat& v = t[(e + 1) % 3];
            const double mx = -(v.y - u.y), my = v.x - u.x;
            double loA = kInfinity, hiA = -kInfinity, loB = kInfinity, hiB = -kInfinity;
            for (int i = 0; i < 3; ++i) {
                const double da = mx * a[i].x + my * a[i].y, db = mx * b[i].x + my * b[i].y;
                loA = std::min(loA, da);
                hiA = std::max(hiA, da);
                loB = std::min(loB, db);
                hiB = std::max(hiB, db);
            }
            if (hiA <= loB || hiB <= loA) return false;
        }
    return true;
}

// Whether emitting triangles p and q lie in one plane (within the rounding of float
// corners: 16 u of their coordinates and size) and emit to the same side(s).
bool coplanarSameSide(const std::array<DVec3, 3>& p, const std::array<DVec3, 3>& q, bool pTwoSided, bool qTwoSided) {
    if (pTwoSided != qTwoSided) return false;
    const DVec3 np = normalOf(p), nq = normalOf(q);
    if (!pTwoSided && glm::dot(np, nq) <= 0.0) return false;
    double scale = 0.0;
    for (int i = 0; i < 3; ++i)
        scale = std::max({scale, std::fabs(p[i].x), std::fabs(p[i].y), std::fabs(p[i].z), std::fabs(q[i].x),
                          std::fabs(q[i].y), std::fabs(q[i].z),
                          glm::length(p[(i + 1) % 3] - p[i]), glm::length(q[(i + 1) % 3] - q[i])});
    const double tolerance = 16.0 * 0x1p-24 * scale;
    for (int i = 0; i < 3; ++i)
        if (std::fabs(glm::dot(np, q[i] - p[0])) > tolerance || std::fabs(glm::dot(nq, p[i] - q[0])) > tolerance)
            return false;
    return true;
}

}  // namespace

const char* lightSelectionName(LightSelection selection) {
    switch (selection) {
    case LightSelection::Power: return "power";
    case LightSelection::Uniform: return "uniform";
    case LightSelection::All: return "all";
    case LightSelection::Tree: return "tree";
    case LightSelection::Auto: return "auto";
    }
    return "?";
}

double areaLightPower(const Material& m, float area) {
    return kPi * double(average(m.ke)) * area * (m.twoSidedEmission ? 2.0 : 1.0);
}

LightSet::LightSet(const Scene& scene, LightSelection selection, TriangleSampling triangles,
                   EnvironmentSampling environment)
    : scene_(scene), selection_(selection), triangleSampling_(triangles), environmentSampling_(environment) {
    std::vector<double> power;
    // An exact duplicate of an emitter already listed (the same corners in the same
    // winding, or the same sphere) is not a second light: rays see one surface there,
    // emitting once, but two lights would count that emission twice under light
    // sampling, since a shadow ray stops short of its target and never meets the
    // coincident copy (bench/stability: a furnace with duplicated faces was 23% too
    // bright under pt-mis, right under pt-bsdf). A hit on either copy gets the same
    // density: selectionProbability recomputes it from the primitive's own power, which
    // the copies share.
    std::map<GeometryKey, uint32_t> emitters;  // -> its light
    const uint32_t primCount = static_cast<uint32_t>(scene.primitiveCount());
    for (uint32_t prim = 0; prim < primCount; ++prim) {
        const uint32_t mat = prim < scene.triangles.size()
                                 ? scene.triangles[prim].material
                                 : scene.spheres[prim - scene.triangles.size()].material;
        const float area = primitiveArea(scene, prim);
        const double phi = areaLightPower(scene.materials[mat], area);
        if (!(phi > 0.0)) continue;
        const auto [it, added] = emitters.emplace(geometryKey(scene, prim), uint32_t(lights_.size()));
        if (added) {
            Light light{Kind::Area, prim};
            light.area = area;
            if (prim < scene.triangles.size()) {
                light.triangle = triangleGeometry(prim);
                const Vec3* p = light.triangle.p;
                light.normal = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
            }
            lights_.push_back(light);
            power.push_back(phi);
        } else {
            duplicateOf_[prim] = it->second;
        }
    }
    areaLights_ = lights_.size();
    for (uint32_t i = 0; i < scene.pointLights.size(); ++i) {
        const double phi = 4.0 * kPi * average(scene.pointLights[i].intensity);
        if (phi > 0.0) {
            lights_.push_back({Kind::Point, i});
            power.push_back(phi);
        }
    }
    treeLights_ = lights_.size();
    const float r = sceneRadius(scene);
    for (uint32_t i = 0; i < scene.directionalLights.size(); ++i) {
        const double phi = kPi * double(r) * r * average(scene.directionalLights[i].irradiance);
        if (phi > 0.0) {
            lights_.push_back({Kind::Directional, i});
            power.push_back(phi);
        }
    }
    if (!scene.environment.empty()) {
        EnvironmentLight light(scene.environment, environment);
        if (light.meanRadiance() > 0.0) {
            environment_ = std::move(light);
            hasEnvironment_ = true;
            lights_.push_back({Kind::Background, 0});
            power.push_back(4.0 * kPi * kPi * double(r) * r * environment_.meanRadiance());
        }
    } else if (average(scene.background) > 0.0f) {
        lights_.push_back({Kind::Background, 0});
        power.push_back(4.0 * kPi * kPi * double(r) * r * average(scene.background));
    }
    findCoplanarOverlaps();
    for (double phi : power) totalPower_ += phi;
    if (selection_ == LightSelection::Auto)
        selection_ = treeLights_ >= kLightTreeMinLights ? LightSelection::Tree : LightSelection::Power;
    if (lights_.size() > 1 && selection_ == LightSelection::Power) select_ = Distribution1D(power);
    if (selection_ == LightSelection::Tree) buildTree(power);
    for (size_t i = 0; i < lights_.size(); ++i)
        if (lights_[i].kind == Kind::Background) {
            backgroundPick_ = pickProbability(i);
            backgroundPdf_ = backgroundPick_ * uniformSpherePdfW();
        }
}

void LightSet::findCoplanarOverlaps() {
    // Every emitting triangle, exact duplicates too (not lights, but rays hit them).
    struct Box {
        uint32_t prim;
        Vec3 lo, hi;
    };
    std::vector<Box> boxes;
    Vec3 cLo(kInfinity), cHi(-kInfinity);
    for (uint32_t prim = 0; prim < scene_.triangles.size(); ++prim) {
        if (!scene_.materials[scene_.triangles[prim].material].emits() || !(primitiveArea(scene_, prim) > 0.0f)) continue;
        Box b{prim, Vec3(kInfinity), Vec3(-kInfinity)};
        for (const uint32_t v : scene_.triangles[prim].v) {
            b.lo = glm::min(b.lo, scene_.positions[v]);
            b.hi = glm::max(b.hi, scene_.positions[v]);
        }
        // Padded by the coplanarity tolerance (and more): boxes of one plane can be flat.
        const Vec3 pad = 0x1p-18f * (glm::max(glm::abs(b.lo), glm::abs(b.hi)) + (b.hi - b.lo));
        b.lo -= pad;
        b.hi += pad;
        cLo = glm::min(cLo, b.lo);
        cHi = glm::max(cHi, b.hi);
        boxes.push_back(b);
    }
    if (boxes.size() < 2) return;
    // Sweep along the widest axis: only boxes that overlap along it are compared (pairs
    // grow as n^2 only if all emitters stack along every axis).
    const Vec3 extent = cHi - cLo;
    const int axis = extent.x > extent.y ? (extent.x > extent.z ? 0 : 2) : (extent.y > extent.z ? 1 : 2);
    std::sort(boxes.begin(), boxes.end(), [axis](const Box& a, const Box& b) { return a.lo[axis] < b.lo[axis]; });
    for (size_t i = 0; i < boxes.size(); ++i)
        for (size_t j = i + 1; j < boxes.size() && boxes[j].lo[axis] <= boxes[i].hi[axis]; ++j) {
            const Box &a = boxes[i], &b = boxes[j];
            if (glm::any(glm::lessThan(a.hi, b.lo)) || glm::any(glm::lessThan(b.hi, a.lo))) continue;
            const std::array<DVec3, 3> p = cornersOf(scene_, a.prim), q = cornersOf(scene_, b.prim);
            const Material &mp = scene_.materials[scene_.triangles[a.prim].material],
                           &mq = scene_.materials[scene_.triangles[b.prim].material];
            if (!coplanarSameSide(p, q, mp.twoSidedEmission, mq.twoSidedEmission) ||
                !overlapProjected(p, q, dominantAxis(normalOf(p))))
                continue;
            coveredBy_[std::max(a.prim, b.prim)].push_back(std::min(a.prim, b.prim));
        }
    for (auto& entry : coveredBy_) std::sort(entry.second.begin(), entry.second.end());
}

void LightSet::buildTree(const std::vector<double>& power) {
    std::vector<LightBounds> bounds(treeLights_);
    double treePower = 0.0;
    for (size_t i = 0; i < treeLights_; ++i) {
        LightBounds& b = bounds[i];
        b.power = float(power[i]);
        treePower += power[i];
        const Light& light = lights_[i];
        if (light.kind == Kind::Point) {
            b.lo = b.hi = scene_.pointLights[light.index].position;
            b.cone = LightCone::around(Vec3(0, 0, 1), kPi);
        } else if (light.index < scene_.triangles.size()) {
            const Triangle& tri = scene_.triangles[light.index];
            const Vec3 &p0 = scene_.positions[tri.v[0]], &p1 = scene_.positions[tri.v[1]], &p2 = scene_.positions[tri.v[2]];
            b.lo = glm::min(p0, glm::min(p1, p2));
            b.hi = glm::max(p0, glm::max(p1, p2));
            // The emitting front, as sampleArea and emittedRadiance take it.
            b.cone = LightCone::around(light.normal, 0.0f);
            b.twoSided = scene_.materials[tri.material].twoSidedEmission;
            b.area = light.area;
        } else {
            const Sphere& s = scene_.spheres[light.index - scene_.triangles.size()];
            b.lo = s.center - Vec3(s.radius);
            b.hi = s.center + Vec3(s.radius);
            b.cone = LightCone::around(Vec3(0, 0, 1), kPi);  // its outside faces every way
        }
    }
    // Flat patches of lights up to a tenth of the scene's radius are chosen among by power.
    tree_ = LightTree(bounds, 0.1f * sceneRadius(scene_));
    // The lights at infinity are no point of the tree: the tree as one item, then each
    // of them, by power (the balance of the power selection between the two groups).
    if (lights_.size() > treeLights_) {
        std::vector<double> outer{treePower};
        outer.insert(outer.end(), power.begin() + treeLights_, power.end());
        select_ = Distribution1D(outer);
    }
}

uint32_t LightSet::lightOf(uint32_t prim) const {
    const auto end = lights_.begin() + areaLights_;
    const auto it = std::lower_bound(lights_.begin(), end, prim, [](const Light& l, uint32_t p) { return l.index < p; });
    if (it != end && it->index == prim) return uint32_t(it - lights_.begin());
    const auto dup = duplicateOf_.find(prim);
    return dup != duplicateOf_.end() ? dup->second : 0;
}

uint32_t LightSet::ownerAt(uint32_t prim, const Vec3& q) const {
    if (coveredBy_.empty()) return prim;
    const auto it = coveredBy_.find(prim);
    if (it == coveredBy_.end()) return prim;
    for (const uint32_t lower : it->second)  // ascending: the first that contains q is the lowest
        if (containsProjected(cornersOf(scene_, lower), DVec3(q))) return lower;
    return prim;
}

float LightSet::pickProbability(size_t i) const {
    if (lights_.size() == 1 || selection_ == LightSelection::All) return 1.0f;
    if (selection_ == LightSelection::Uniform) return 1.0f / float(lights_.size());
    if (selection_ == LightSelection::Tree)  // a light at infinity (a finite one's depends on the point)
        return select_.size() ? select_.pmf(i < treeLights_ ? 0 : 1 + i - treeLights_) : 1.0f;
    return select_.pmf(i);
}

float LightSet::selectionProbability(uint32_t prim, const Vec3& from) const {
    if (lights_.size() == 1 || selection_ == LightSelection::All) return 1.0f;
    if (selection_ == LightSelection::Uniform) return 1.0f / float(lights_.size());
    if (selection_ == LightSelection::Tree) {
        const float tree = tree_.pmf(from, lightOf(prim));
        return select_.size() ? select_.pmf(0) * tree : tree;
    }
    const uint32_t mat = prim < scene_.triangles.size()
                             ? scene_.triangles[prim].material
                             : scene_.spheres[prim - scene_.triangles.size()].material;
    // Recomputed from the primitive itself (as the constructor did), so no
    // primitive-to-light table is needed.
    return static_cast<float>(areaLightPower(scene_.materials[mat], primitiveArea(scene_, prim)) / totalPower_);
}

bool LightSet::sampleTree(const Vec3& p, float uSelect, Vec2 u, LightSample& out) const {
    float pOuter = 1.0f;
    if (select_.size()) {
        const size_t k = select_.sample(uSelect);
        pOuter = select_.pmf(k);
        if (k > 0) {
            if (!sampleLight(treeLights_ + k - 1, p, u, out)) return false;
            out.pdf *= pOuter;
            return true;
        }
        uSelect = std::min(uSelect / pOuter, 0x1.fffffep-1f);  // the tree's share of [0, 1), stretched
    }
    uint32_t light;
    float pTree;
    if (!tree_.sample(p, uSelect, light, pTree) || !sampleLight(light, p, u, out)) return false;
    out.pdf *= select_.size() ? pOuter * pTree : pTree;
    return true;
}

bool LightSet::sample(const Vec3& p, float uSelect, Vec2 u, LightSample& out) const {
    if (lights_.empty()) return false;
    if (selection_ == LightSelection::Tree) return sampleTree(p, uSelect, u, out);
    size_t pick = 0;
    if (lights_.size() > 1) {
        pick = selection_ == LightSelection::Power
                   ? select_.sample(uSelect)
                   : std::min(size_t(uSelect * float(lights_.size())), lights_.size() - 1);
    }
    if (!sampleLight(pick, p, u, out)) return false;
    out.pdf *= pickProbability(pick);
    return true;
}

bool LightSet::sampleLight(size_t i, const Vec3& p, Vec2 u, LightSample& out) const {
    const Light& light = lights_[i];
    switch (light.kind) {
    case Kind::Area:
        return sampleArea(light, p, u, out);
    case Kind::Point: {
        const PointLight& pl = scene_.pointLights[light.index];
        const Vec3 d = pl.position - p;
        const float dist2 = glm::dot(d, d);
        if (!(dist2 > 0.0f)) return false;
        out.wi = d / std::sqrt(dist2);
        out.target = pl.position;
        out.finite = true;
        out.emitted = pl.intensity / dist2;
        out.pdf = 1.0f;
        out.delta = true;
        return true;
    }
    case Kind::Directional: {
        const DirectionalLight& dl = scene_.directionalLights[light.index];
        out.wi = -dl.direction;
        out.finite = false;
        out.emitted = dl.irradiance;
        out.pdf = 1.0f;
        out.delta = true;
        return true;
    }
    case Kind::Background:
        if (hasEnvironment_) {
            out.finite = false;
            out.delta = false;
            return environment_.sample(u, out.wi, out.emitted, out.pdf);
        }
        out.wi = sampleUniformSphere(u);
        out.finite = false;
        out.emitted = scene_.background;
        out.pdf = uniformSpherePdfW();
        out.delta = false;
        return true;
    }
    return false;
}

bool LightSet::sampleArea(const Light& light, const Vec3& p, Vec2 u, LightSample& out) const {
    Vec3 q, qError, n;
    uint32_t mat;
    float solidAnglePdf = 0.0f;  // > 0: sampled uniformly in solid angle, this density
    if (light.index < scene_.triangles.size()) {
        const Vec3 &p0 = light.triangle.p[0], &p1 = light.triangle.p[1], &p2 = light.triangle.p[2];
        n = light.normal;
        mat = scene_.triangles[light.index].material;
        // A one-sided emitter seen from behind gives nothing: skip the sampling.
        if (!scene_.materials[mat].twoSidedEmission && !(glm::dot(n, p - p0) > 0.0f)) return false;
        // Uniform in solid angle where that is stable (light/spherical_triangle.h), else
        // uniform in area; pdfArea makes the same choice from the same point.
        const float omega = sphericalSolidAngle(light.triangle, p);
        Vec3 b;
        if (omega > 0.0f) {
            if (!sampleSphericalTriangle(p, p0, p1, p2, omega, u, b)) return false;
            solidAnglePdf = 1.0f / omega;
        } else {
            const Vec2 b12 = sampleUniformTriangle(u);
            b = Vec3(1.0f - b12.x - b12.y, b12.x, b12.y);
        }
        q = b.x * p0 + b.y * p1 + b.z * p2;
        qError = errorGamma(6) * (glm::abs(b.x * p0) + glm::abs(b.y * p1) + glm::abs(b.z * p2));
        if (ownerAt(light.index, q) != light.index) return false;  // counted by the owner's samples
    } else {
        const Sphere& s = scene_.spheres[light.index - scene_.triangles.size()];
        n = sampleUniformSphere(u);
        q = s.center + s.radius * n;
        qError = errorGamma(5) * (glm::abs(q - s.center) + glm::abs(s.center));
        mat = s.material;
    }
    const Material& m = scene_.materials[mat];
    const Vec3 d = q - p;
    const float dist2 = glm::dot(d, d);
    if (!(dist2 > 0.0f)) return false;
    const float dist = std::sqrt(dist2);
    out.wi = d / dist;
    out.emitted = emittedRadiance(m, n, -out.wi);
    const float cosLight = std::fabs(glm::dot(n, out.wi));
    if (isBlack(out.emitted) || !(cosLight > 0.0f)) return false;
    out.target = offsetRayOrigin(q, qError, n, -out.wi);
    out.finite = true;
    out.pdf = solidAnglePdf > 0.0f ? solidAnglePdf : dist2 / (cosLight * light.area);
    out.delta = false;
    out.prim = light.index;
    return true;
}

LightSet::TriangleGeometry LightSet::triangleGeometry(uint32_t prim) const {
    const Triangle& tri = scene_.triangles[prim];
    const Vec3 &p0 = scene_.positions[tri.v[0]], &p1 = scene_.positions[tri.v[1]], &p2 = scene_.positions[tri.v[2]];
    return {{p0, p1, p2}, triangleCentroid(p0, p1, p2), doubledAreaNormal(p0, p1, p2)};
}

float LightSet::sphericalSolidAngle(uint32_t prim, const Vec3& p) const {
    if (triangleSampling_ == TriangleSampling::Area || prim >= scene_.triangles.size()) return 0.0f;
    return sphericalSolidAngle(triangleGeometry(prim), p);
}

float LightSet::sphericalSolidAngle(const TriangleGeometry& triangle, const Vec3& p) const {
    if (triangleSampling_ == TriangleSampling::Area) return 0.0f;
    if (triangleSampling_ == TriangleSampling::Adaptive &&
        !nearEnoughForSphericalSampling(p, triangle.centroid, triangle.doubledAreaNormal, kAdaptiveMinSolidAngle))
        return 0.0f;
    const float omega = triangleSolidAngle(p, triangle.p[0], triangle.p[1], triangle.p[2]);
    return useSphericalSampling(omega) ? omega : 0.0f;
}

float LightSet::pdfArea(uint32_t hitPrim, const Vec3& from, const Vec3& pLight, const Vec3& nLight) const {
    const uint32_t prim = ownerAt(hitPrim, pLight);
    // The choice sampleArea makes from the same point: by solid angle, density 1 / omega.
    const float omega = sphericalSolidAngle(prim, from);
    if (omega > 0.0f) return selectionProbability(prim, from) / omega;
    const Vec3 d = pLight - from;
    const float dist2 = glm::dot(d, d);
    const float cosLight = std::fabs(glm::dot(nLight, d)) / std::sqrt(dist2);
    if (!(cosLight > 0.0f)) return 0.0f;
    return selectionProbability(prim, from) * dist2 / (cosLight * primitiveArea(scene_, prim));
}

}  // namespace rt
