// The stability cases of issue 6: stiff and extreme scenes, each with an expected answer
// that does not come from the code under test: analytic, an independent reference tracer
// in double precision, or an exact twin rendered in the same run with the same seed
// (same random numbers, so the paired difference is nearly noise-free). Shared by
// bench/stability.cpp (the full table, `make stability`) and tests/stability_test.cpp
// (the cheapest versions as regression tests); they differ only in image size and spp.
//
// Every comparison is per region of the image and per channel: the mean of the per-pixel
// difference measured - expected, with its standard error from the spread of that
// difference over the region's pixels (pixels are independent estimates). A region
// passes when |mean| <= 5 standard errors + slack * |expected| (5 sigma: a false alarm
// about once in 2 million checks); slack covers only deterministic rounding, and is
// stated per case.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "core/rng.h"
#include "core/sampler.h"
#include "core/warp.h"
#include "integrator/integrator.h"
#include "integrator/path.h"
#include "light/light_set.h"
#include "platform/timer.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "scene/builtin.h"
#include "scene/furnace.h"
#include "scene/recenter.h"

namespace rt::stability {

// ---- Rendering and comparing ---------------------------------------------------------

struct Image {
    int width = 0, height = 0;
    std::vector<double> rgb;  // 3 per pixel, row 0 = top
    RenderStats stats;
    double seconds = 0.0;
};

struct RenderSpec {
    std::string integrator = "pt-mis";
    IntegratorSettings settings;
    int spp = 16;
    uint64_t seed = 1;
};

// As `render` does: in coordinates near the camera (scene/recenter.h), which no image
// depends on; the scene's own stays the caller's (references are computed in it).
inline Image renderImage(const Scene& given, const RenderSpec& spec) {
    const platform::Timer timer;
    Scene scene = given;
    moveToRenderOrigin(scene);
    const std::unique_ptr<Accel> accel = buildAccel(scene);
    const LightSet lights(scene);
    const SceneView view{scene, *accel, lights};
    const std::unique_ptr<Integrator> integrator = makeIntegrator(spec.integrator, view, spec.settings);
    RenderSettings settings;
    settings.spp = spec.spp;
    settings.seed = spec.seed;
    settings.tileSize = 8;
    Film film(scene.camera.width, scene.camera.height);
    Image image;
    image.stats = render(view, *integrator, settings, film, nullptr);
    image.width = film.width();
    image.height = film.height();
    const std::vector<float> rgb = film.resolve();
    image.rgb.assign(rgb.begin(), rgb.end());
    image.seconds = timer.seconds();
    return image;
}

inline std::vector<double> constantImage(int width, int height, const Spectrum& value) {
    std::vector<double> rgb(size_t(width) * height * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = value[int(i % 3)];
    return rgb;
}

// The renderer's own camera rays and pixel jitter (renderer.cpp: Sampler(kind, seed,
// pixel, sample), jitter then lens; the default sampler kind), so that a per-sample reference sees exactly the rays the
// image was made of. If the renderer's sampling ever changes, the reference is still an
// unbiased estimate of each pixel, only noisier: the comparison stays valid.
inline std::vector<double> perSampleReference(const Scene& scene, int spp, uint64_t seed,
                                              const std::function<DVec3(const Ray&)>& radiance) {
    const CameraRays camera(scene.camera);
    const SamplerKind kind = RenderSettings{}.sampler;
    const int w = scene.camera.width, h = scene.camera.height;
    std::vector<double> rgb(size_t(w) * h * 3, 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const uint64_t pixel = uint64_t(y) * w + x;
            DVec3 sum(0.0);
            for (int s = 0; s < spp; ++s) {
                Sampler sampler(kind, seed, pixel, uint64_t(s));
                const Vec2 jitter = sampler.next2D();
                const Vec2 lens = sampler.next2D();
                sum += radiance(camera.generate(float(x) + jitter.x, float(y) + jitter.y, lens));
            }
            for (int c = 0; c < 3; ++c) rgb[3 * (size_t(y) * w + x) + c] = sum[c] / spp;
        }
    return rgb;
}

struct CompareSpec {
    int grid = 2;                 // grid x grid regions (fewer if a region would have < 4 x 4 pixels)
    double slack = 0.0;           // relative, for deterministic rounding only
    double expectedError = 0.0;   // standard error of the expected value itself (a Monte Carlo reference)
    std::function<bool(int gx, int gy)> skipRegion;     // regions left out (e.g. around a light)
    std::function<bool(int x, int y)> skipPixel;        // pixels left out (e.g. on a horizon)
};

struct Comparison {
    double expected = 0.0, measured = 0.0;  // means over every compared pixel and channel
    double standardError = 0.0;             // of measured - expected, same pixels
    double worst = 0.0;                     // max over regions and channels of |difference| / allowed
    std::string worstWhere;
    bool pass() const { return worst <= 1.0; }
    double relativeError() const { return expected != 0.0 ? (measured - expected) / std::fabs(expected) : measured; }
};

inline Comparison compareImages(const Image& measured, const std::vector<double>& expected, const CompareSpec& given) {
    const int w = measured.width, h = measured.height;
    // At least 4 x 4 pixels per region: the spread of fewer is too unsure an estimate of
    // the standard error (Student's t with 15 degrees of freedom exceeds 5 with
    // probability 1.6e-4; with 3, 1.5e-2).
    CompareSpec spec = given;
    spec.grid = std::max(1, std::min(spec.grid, std::min(w, h) / 4));
    Comparison out;
    auto compared = [&](int x, int y) {
        return !(spec.skipPixel && spec.skipPixel(x, y)) &&
               !(spec.skipRegion && spec.skipRegion(x * spec.grid / w, y * spec.grid / h));
    };
    // Per region and channel.
    for (int gy = 0; gy < spec.grid; ++gy)
        for (int gx = 0; gx < spec.grid; ++gx) {
            if (spec.skipRegion && spec.skipRegion(gx, gy)) continue;
            const int x0 = gx * w / spec.grid, x1 = (gx + 1) * w / spec.grid;
            const int y0 = gy * h / spec.grid, y1 = (gy + 1) * h / spec.grid;
            for (int c = 0; c < 3; ++c) {
                double sum = 0.0, sum2 = 0.0, sumExpected = 0.0;
                long n = 0;
                for (int y = y0; y < y1; ++y)
                    for (int x = x0; x < x1; ++x) {
                        if (!compared(x, y)) continue;
                        const size_t i = 3 * (size_t(y) * w + x) + c;
                        const double d = measured.rgb[i] - expected[i];
                        sum += d;
                        sum2 += d * d;
                        sumExpected += expected[i];
                        ++n;
                    }
                if (n < 2) continue;
                const double mean = sum / n, meanExpected = sumExpected / n;
                const double se = std::sqrt(std::max(0.0, (sum2 - sum * mean) / (n - 1)) / n);
                const double sigma = std::sqrt(se * se + spec.expectedError * spec.expectedError);
                const double allowed = 5.0 * sigma + spec.slack * std::fabs(meanExpected) + 1e-12;
                const double ratio = std::fabs(mean) / allowed;
                if (ratio >= out.worst || out.worstWhere.empty()) {
                    out.worst = ratio;
                    char where[160];
                    std::snprintf(where, sizeof where, "region (%d,%d) ch %d: %.6g vs %.6g, diff %.3g +- %.2g", gx, gy,
                                  c, meanExpected + mean, meanExpected, mean, sigma);
                    out.worstWhere = where;
                }
            }
        }
    // Over every compared pixel: the channels' mean per pixel (the channels of one pixel
    // are not independent samples).
    double sum = 0.0, sum2 = 0.0, sumExpected = 0.0, sumMeasured = 0.0;
    long n = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (!compared(x, y)) continue;
            const size_t i = 3 * (size_t(y) * w + x);
            const double m = (measured.rgb[i] + measured.rgb[i + 1] + measured.rgb[i + 2]) / 3.0;
            const double e = (expected[i] + expected[i + 1] + expected[i + 2]) / 3.0;
            sum += m - e;
            sum2 += (m - e) * (m - e);
            sumExpected += e;
            sumMeasured += m;
            ++n;
        }
    if (n > 1) {
        out.expected = sumExpected / n;
        out.measured = sumMeasured / n;
        const double se = std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1)) / n);
        out.standardError = std::sqrt(se * se + spec.expectedError * spec.expectedError);
    }
    return out;
}

// One line of the table.
struct Row {
    std::string name;
    std::string reference;  // how the expected value is known
    Comparison cmp;
    uint64_t dropped = 0, saturated = 0, capped = 0;
    long cappedExpected = 0;  // -1: not predicted (only reported)
    bool saturationExpected = false;  // the case lies outside the film's range on purpose
    double seconds = 0.0;
    std::string note;
    bool extraPass = true;    // a case's own further condition (e.g. an energy bound)

    bool pass() const {
        // Beyond the film's range the renderer cannot give the answer; it must say so.
        if (saturationExpected) return saturated > 0 && dropped == 0;
        return cmp.pass() && extraPass && dropped == 0 && saturated == 0 &&
               (cappedExpected < 0 || long(capped) == cappedExpected);
    }
};

inline Row makeRow(const std::string& name, const std::string& reference, const Image& image,
                   const std::vector<double>& expected, const CompareSpec& spec, long cappedExpected = 0) {
    Row row;
    row.name = name;
    row.reference = reference;
    row.cmp = compareImages(image, expected, spec);
    row.dropped = image.stats.dropped;
    row.saturated = image.stats.saturated;
    row.capped = image.stats.lengthCapped;
    row.cappedExpected = cappedExpected;
    row.seconds = image.seconds;
    return row;
}

// ---- Furnaces --------------------------------------------------------------------------

inline Camera centreCamera(int size) {
    Camera c;
    c.eye = Vec3(0.0f);
    c.forward = Vec3(0.0f, 0.0f, 1.0f);
    c.up = Vec3(0.0f, 1.0f, 0.0f);
    c.vfovDegrees = 90.0f;
    c.width = c.height = size;
    return c;
}

inline Material furnaceMaterial(float kd, float ks, float ns, float Le) {
    Material m;
    m.name = "furnace";
    m.kd = Spectrum(kd);
    m.ks = Spectrum(ks);
    m.ns = ns;
    m.ke = Spectrum(Le);
    m.twoSidedEmission = true;
    return m;
}

// Camera at the centre of a closed sphere of radius 1 whose inside reflects (kd + Phong
// ks) and emits Le on both sides. Every camera ray meets the sphere at normal incidence.
inline Scene furnaceSphere(float kd, float ks, float ns, float Le, int size) {
    Scene s = rt::furnaceSphere(furnaceMaterial(kd, ks, ns, Le), size);
    s.name = "furnace sphere";
    return s;
}

// Adds a planar quad (corners in order) with its front toward `inside`.
inline void addQuadFacing(Scene& s, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, uint32_t material,
                          const Vec3& inside) {
    const uint32_t v = uint32_t(s.positions.size());
    s.positions.insert(s.positions.end(), {a, b, c, d});
    const bool flip = glm::dot(glm::cross(b - a, c - a), inside - a) < 0.0f;
    Triangle t0, t1;
    t0.v = flip ? std::array<uint32_t, 3>{v, v + 2, v + 1} : std::array<uint32_t, 3>{v, v + 1, v + 2};
    t1.v = flip ? std::array<uint32_t, 3>{v, v + 3, v + 2} : std::array<uint32_t, 3>{v, v + 2, v + 3};
    t0.material = t1.material = material;
    s.addTriangle(t0);
    s.addTriangle(t1);
}

// A point of face `axis`/`side` of the cube [-1,1]^3 at in-plane coordinates (u, v).
inline Vec3 facePoint(int axis, float side, float u, float v) {
    Vec3 p;
    p[axis] = side;
    p[(axis + 1) % 3] = u;
    p[(axis + 2) % 3] = v;
    return p;
}

// How each face of a box furnace is cut into triangles.
enum class FaceMesh {
    Plain,       // two triangles
    Strips,      // 1024 strips, two triangles each (aspect 1:1000 slivers)
    Fan,         // a fan of 1024 triangles from one corner (needles up to 1:1400)
    Coplanar,    // two triangles, and again with the other diagonal (coplanar overlapping faces)
    Degenerate,  // two triangles, their exact duplicates, and zero-area triangles added unchecked
};

// Camera at the centre of a closed cube [-1,1]^3 (each face extended a little past the
// cube's edges, so faces of any meshing close the box without cracks). Inside: diffuse
// kd, emission Le on both sides: L = Le / (1 - kd) everywhere.
inline Scene furnaceBox(float kd, float Le, int size, FaceMesh mesh = FaceMesh::Plain) {
    Scene s;
    s.name = "furnace box";
    s.addMaterial(furnaceMaterial(kd, 0.0f, 1.0f, Le));
    s.camera = centreCamera(size);
    s.camera.forward = Vec3(0.3f, 0.2f, 1.0f);  // corners and edges in view
    s.cameraSet = true;
    const float e = 1.0f;          // the plain box meets at its edges exactly
    const float m = 1.0f + 1.0f / 64.0f;  // meshed faces reach past them
    const int kCuts = 1024;
    for (int axis = 0; axis < 3; ++axis)
        for (float side : {-1.0f, 1.0f}) {
            switch (mesh) {
            case FaceMesh::Plain:
            case FaceMesh::Degenerate:
                addQuadFacing(s, facePoint(axis, side, -e, -e), facePoint(axis, side, e, -e),
                              facePoint(axis, side, e, e), facePoint(axis, side, -e, e), 0, Vec3(0.0f));
                break;
            case FaceMesh::Coplanar:
                addQuadFacing(s, facePoint(axis, side, -m, -m), facePoint(axis, side, m, -m),
                              facePoint(axis, side, m, m), facePoint(axis, side, -m, m), 0, Vec3(0.0f));
                addQuadFacing(s, facePoint(axis, side, m, -m), facePoint(axis, side, m, m),
                              facePoint(axis, side, -m, m), facePoint(axis, side, -m, -m), 0, Vec3(0.0f));
                break;
            case FaceMesh::Strips:
                for (int i = 0; i < kCuts; ++i) {
                    const float u0 = -m + 2.0f * m * i / kCuts, u1 = -m + 2.0f * m * (i + 1) / kCuts;
                    addQuadFacing(s, facePoint(axis, side, u0, -m), facePoint(axis, side, u1, -m),
                                  facePoint(axis, side, u1, m), facePoint(axis, side, u0, m), 0, Vec3(0.0f));
                }
                break;
            case FaceMesh::Fan: {
                // From corner (-m, -m) to points along the two far edges.
                const Vec3 corner = facePoint(axis, side, -m, -m);
                std::vector<Vec3> rim;
                for (int i = 0; i <= kCuts / 2; ++i) rim.push_back(facePoint(axis, side, m, -m + 4.0f * m * i / kCuts));
                for (int i = 1; i <= kCuts / 2; ++i) rim.push_back(facePoint(axis, side, m - 4.0f * m * i / kCuts, m));
                for (size_t i = 0; i + 1 < rim.size(); ++i) {
                    const uint32_t v = uint32_t(s.positions.size());
                    s.positions.insert(s.positions.end(), {corner, rim[i], rim[i + 1]});
                    Triangle t;
                    t.v = {v, v + 1, v + 2};
                    if (glm::dot(glm::cross(rim[i] - corner, rim[i + 1] - corner), -corner) < 0.0f) t.v = {v, v + 2, v + 1};
                    s.addTriangle(t);
                }
                break;
            }
            }
        }
    if (mesh == FaceMesh::Degenerate) {
        const size_t plain = s.triangles.size();
        for (size_t i = 0; i < plain; ++i) s.triangles.push_back(s.triangles[i]);  // exact duplicates
        // Zero-area triangles on the walls, pushed past addTriangle's check: a repeated
        // vertex, three collinear points on an edge, and a needle one ulp off a line.
        for (int axis = 0; axis < 3; ++axis) {
            const uint32_t v = uint32_t(s.positions.size());
            const Vec3 a = facePoint(axis, 1.0f, -0.5f, 0.25f), b = facePoint(axis, 1.0f, 0.5f, 0.25f);
            Vec3 mid = 0.5f * (a + b);
            s.positions.insert(s.positions.end(), {a, b, mid, facePoint(axis, 1.0f, -1.0f, -1.0f),
                                                   facePoint(axis, 1.0f, 0.0f, 0.0f), facePoint(axis, 1.0f, 1.0f, 1.0f)});
            mid[(axis + 2) % 3] = std::nextafter(mid[(axis + 2) % 3], 1.0f);
            s.positions.push_back(mid);
            for (const std::array<uint32_t, 3>& t : {std::array<uint32_t, 3>{v, v, v + 1}, {v, v + 2, v + 1},
                                                      {v + 3, v + 4, v + 5}, {v, v + 6, v + 1}}) {
                Triangle tri;
                tri.v = t;
                s.triangles.push_back(tri);
            }
        }
    }
    return s;
}

// ---- The Phong furnace: a reference chain in double ------------------------------------

struct Estimate {
    double mean = 0.0, standardError = 0.0;
};

// In the sphere furnace the path's state is one angle: a chord of the sphere meets it at
// the same angle at both ends, so the incidence at the next vertex is the angle the sampled
// direction makes with the normal here. This walks that chain in double with the BSDF
// model of scene.h / bsdf.h (one-sample MIS over the lobes, the below-surface samples and
// the 1e-3 Phong cut absorbed, diffuse and Phong off for |cos wo| <= 1e-6), no geometry,
// no roulette (a chain stops once its throughput is below 1e-9: bias < 1e-9 Le / (1 - rho)).
// L = Le (1 + w1 + w1 w2 + ...), starting at normal incidence (the camera at the centre).
inline Estimate phongFurnaceReference(double kd, double ks, double n, double Le, long chains, uint64_t seed) {
    Rng rng(seed, 0, 0);
    const double pd = kd / (kd + ks), twoPi = 2.0 * 3.14159265358979323846, invPi = 1.0 / 3.14159265358979323846;
    double sum = 0.0, sum2 = 0.0;
    for (long chain = 0; chain < chains; ++chain) {
        double L = Le, beta = 1.0, cosT = 1.0;
        while (beta > 1e-9 && cosT > 1e-6) {
            const double sinT = std::sqrt(std::max(0.0, 1.0 - cosT * cosT));
            const DVec3 R(-sinT, 0.0, cosT);  // wo = (sinT, 0, cosT) mirrored about z
            const double uLobe = rng.next1D(), u1 = rng.next1D(), u2 = rng.next1D();
            const double phi = twoPi * u2;
            DVec3 wi;
            const bool diffuse = uLobe < pd;
            if (diffuse) {
                const double r = std::sqrt(u1);
                wi = DVec3(r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1.0 - u1)));
            } else {
                const double logU = std::log1p(-u1) / (n + 1.0);
                const double cosA = std::exp(logU), sinA = std::sqrt(std::max(0.0, -std::expm1(logU) * (1.0 + cosA)));
                // A frame around R (in the xz plane): t1 = (cosT, 0, sinT), t2 = y.
                const DVec3 t1(cosT, 0.0, sinT), t2(0.0, 1.0, 0.0);
                wi = sinA * std::cos(phi) * t1 + sinA * std::sin(phi) * t2 + cosA * R;
            }
            const double cosI = wi.z;
            if (cosI <= 1e-6) break;  // below the surface: absorbed
            const double cosR = glm::dot(R, wi);
            const double phongPdf = cosR > 1e-3 ? (n + 1.0) / twoPi * std::pow(cosR, n) : 0.0;
            if (!diffuse && !(phongPdf > 0.0)) break;  // outside the lobe's support: absorbed
            const double f = kd * invPi + (cosR > 1e-3 ? ks * (n + 2.0) / twoPi * std::pow(cosR, n) : 0.0);
            const double pdf = pd * cosI * invPi + (1.0 - pd) * phongPdf;
            beta *= f * cosI / pdf;
            L += beta * Le;
            cosT = cosI;
        }
        sum += L;
        sum2 += L * L;
    }
    Estimate e;
    e.mean = sum / chains;
    e.standardError = std::sqrt(std::max(0.0, sum2 / chains - e.mean * e.mean) / chains);
    return e;
}

// ---- The mirror box: a reference tracer in double ---------------------------------------

// Closed cube [-1,1]^3 of mirrors (reflectance km), every face a 3 x 3 grid on the cuts
// {-1, -a, a, 1} (so all edges are shared: no T-junctions), the ceiling's centre cell
// (|x|, |y| <= a at z = 1) an emitter facing down. Camera inside.
inline Scene mirrorBox(float km, float a, float Le, int size) {
    Scene s;
    s.name = "mirror box";
    Material mirror;
    mirror.name = "mirror";
    mirror.km = Spectrum(km);
    Material light;
    light.name = "light";
    light.ke = Spectrum(Le);
    const uint32_t mirrorId = s.addMaterial(mirror), lightId = s.addMaterial(light);
    const float cuts[4] = {-1.0f, -a, a, 1.0f};
    for (int axis = 0; axis < 3; ++axis)
        for (float side : {-1.0f, 1.0f})
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    const bool isLight = axis == 2 && side > 0.0f && i == 1 && j == 1;
                    addQuadFacing(s, facePoint(axis, side, cuts[i], cuts[j]), facePoint(axis, side, cuts[i + 1], cuts[j]),
                                  facePoint(axis, side, cuts[i + 1], cuts[j + 1]), facePoint(axis, side, cuts[i], cuts[j + 1]),
                                  isLight ? lightId : mirrorId, Vec3(0.0f));
                }
    s.camera.eye = Vec3(0.31f, -0.23f, -0.17f);
    s.camera.forward = Vec3(0.2f, 1.0f, 0.35f);
    s.camera.up = Vec3(0.0f, 0.0f, 1.0f);
    s.camera.vfovDegrees = 60.0f;
    s.camera.width = s.camera.height = size;
    s.cameraSet = true;
    return s;
}

// Radiance along a ray in that box: reflect off the walls (in double) until the ray meets
// the ceiling inside the light cell: Le km^reflections. As the renderer, at most
// kMaxPathSegments segments (the camera's segment is the first).
inline double mirrorBoxRadiance(const Ray& ray, double km, double a, double Le) {
    DVec3 o(ray.org), d(ray.dir);
    d /= glm::length(d);
    double weight = 1.0;
    for (long segments = 1; segments <= kMaxPathSegments; ++segments) {
        double t[3], tHit = 1e300;
        for (int k = 0; k < 3; ++k) {
            t[k] = d[k] != 0.0 ? ((d[k] > 0.0 ? 1.0 : -1.0) - o[k]) / d[k] : 1e300;
            tHit = std::min(tHit, t[k]);
        }
        o += tHit * d;
        bool wall[3];
        for (int k = 0; k < 3; ++k) {
            wall[k] = t[k] <= tHit * (1.0 + 1e-12);  // an edge or a corner: several walls
            if (wall[k]) o[k] = d[k] > 0.0 ? 1.0 : -1.0;
        }
        if (wall[2] && d.z > 0.0 && std::fabs(o.x) <= a && std::fabs(o.y) <= a) return Le * weight;
        for (int k = 0; k < 3; ++k)
            if (wall[k]) d[k] = -d[k];
        weight *= km;
    }
    return 0.0;
}

// ---- Scaled, translated and re-lit Cornell boxes ---------------------------------------

inline Scene builtinScene(const char* name, int size) {
    Scene s;
    makeBuiltinScene(name, s);
    s.camera.width = s.camera.height = size;
    return s;
}

// Every position p becomes float(p * scale + offset) (in double, rounded once); radii and
// lengths scale; the camera moves with the scene.
inline Scene transformed(const Scene& in, double scale, const DVec3& offset) {
    Scene s = in;
    auto map = [&](const Vec3& p) { return Vec3(DVec3(p) * scale + offset); };
    for (Vec3& p : s.positions) p = map(p);
    for (Sphere& sp : s.spheres) {
        sp.center = map(sp.center);
        sp.radius = float(double(sp.radius) * scale);
    }
    for (PointLight& l : s.pointLights) l.position = map(l.position);
    s.camera.eye = map(s.camera.eye);
    s.camera.focusDistance = float(double(s.camera.focusDistance) * scale);
    return s;
}

// The emitter triangles of a small-Cornell scene (the light box's bottom) made white, and a
// square emitter of area `area` with the same total power centred 1e-3 below it.
inline Scene relitCornell(const char* sceneName, int size, float area) {
    Scene s = builtinScene(sceneName, size);
    uint32_t white = 0, light = 0;
    for (uint32_t m = 0; m < s.materials.size(); ++m) {
        if (s.materials[m].name == "white") white = m;
        if (s.materials[m].emits()) light = m;
    }
    const Material original = s.materials[light];
    for (Triangle& t : s.triangles)
        if (t.material == light) t.material = white;
    Material tiny = original;
    tiny.name = "small light";
    tiny.ke = original.ke * (0.25f / area);  // the original emitter's area is 0.25
    const uint32_t tinyId = s.addMaterial(tiny);
    const float h = 0.5f * std::sqrt(area), z = 1.26002f - 1e-3f;
    addQuadFacing(s, Vec3(-h, -h, z), Vec3(h, -h, z), Vec3(h, h, z), Vec3(-h, h, z), tinyId, Vec3(0.0f, 0.0f, 0.0f));
    return s;
}

// ---- Glass: the camera inside a glass sphere ----------------------------------------------

// Radius 1 at the origin, ior 1.6, outside a constant background Lb. A ray inside a sphere
// meets it at the same angle at every bounce, so a camera ray whose distance from the centre
// (impact parameter) exceeds 1/1.6 is totally reflected forever (trapped: radiance 0, and the
// renderer stops it at the length cap); any other escapes with weight exactly (1.6)^2: in a
// uniform surround the radiance inside glass is n^2 Lb.
inline Scene glassSphereInside(const Spectrum& background, int size) {
    Scene s;
    s.name = "inside glass";
    Material glass;
    glass.name = "glass";
    glass.km = Spectrum(1.0f);
    glass.ior = 1.6f;
    s.addMaterial(glass);
    s.spheres.push_back({Vec3(0.0f), 1.0f, 0});
    s.background = background;
    s.camera.eye = Vec3(0.8f, 0.0f, 0.0f);
    s.camera.forward = Vec3(-1.0f, 1.0f, 0.1f);
    s.camera.up = Vec3(0.0f, 0.0f, 1.0f);
    s.camera.vfovDegrees = 90.0f;
    s.camera.width = s.camera.height = size;
    s.cameraSet = true;
    return s;
}

inline bool trappedInGlass(const Ray& ray) {
    const DVec3 o(ray.org), d = glm::normalize(DVec3(ray.dir));
    return glm::length(glm::cross(o, d)) > 1.0 / 1.6;
}

// ---- A large plane seen at grazing angles ------------------------------------------------

// A diffuse square (albedo 0.5) of half-size 1e4 at height zPlane under a constant sky
// Lb = 1, camera 0.01 above it looking at the horizon. Every point of the plane sees the
// sky over its whole upper hemisphere: L = 0.5 below the horizon, 1 above.
// With coplanarCopy the plane is there twice, cut along the other diagonal too: coplanar
// overlapping faces of one (non-emitting) material.
inline Scene grazingPlane(float zPlane, float vfov, int size, bool coplanarCopy = false) {
    Scene s;
    s.name = "grazing plane";
    Material m;
    m.name = "ground";
    m.kd = Spectrum(0.5f);
    s.addMaterial(m);
    const float H = 1e4f;
    addQuadFacing(s, Vec3(-H, -H, zPlane), Vec3(H, -H, zPlane), Vec3(H, H, zPlane), Vec3(-H, H, zPlane), 0,
                  Vec3(0.0f, 0.0f, zPlane + 1.0f));
    if (coplanarCopy)
        addQuadFacing(s, Vec3(H, -H, zPlane), Vec3(H, H, zPlane), Vec3(-H, H, zPlane), Vec3(-H, -H, zPlane), 0,
                      Vec3(0.0f, 0.0f, zPlane + 1.0f));
    s.background = Spectrum(1.0f);
    s.camera.eye = Vec3(0.3f, -0.7f, zPlane + 0.01f);
    s.camera.forward = Vec3(0.0f, 1.0f, 0.0f);
    s.camera.up = Vec3(0.0f, 0.0f, 1.0f);
    s.camera.vfovDegrees = vfov;
    s.camera.width = s.camera.height = size;
    s.cameraSet = true;
    return s;
}

// ---- The cases -------------------------------------------------------------------------
// Each renders at size x size pixels with spp samples (the bench and the tests pick the
// budget) and returns its line of the table.

inline std::string fmt(const char* format, double a, double b = 0.0) {
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, format, a, b);
    return buffer;
}

// Diffuse furnace, default settings (pt-mis, roulette on the reflectance).
inline Row furnaceCase(bool sphere, float rho, int size, int spp) {
    const Scene scene = sphere ? furnaceSphere(rho, 0.0f, 1.0f, 1.0f, size) : furnaceBox(rho, 1.0f, size);
    RenderSpec spec;
    spec.spp = spp;
    const Image image = renderImage(scene, spec);
    const double expected = 1.0 / (1.0 - double(rho));
    return makeRow(fmt(sphere ? "furnace sphere, rho %g" : "furnace box, rho %g", rho), "analytic Le/(1-rho)", image,
                   constantImage(size, size, Spectrum(float(expected))), CompareSpec{});
}

// The length cap alone: roulette off (min depth = the cap), BSDF sampling only, so every
// path is the same deterministic sum Le (1 + rho + ... + rho^(cap-1)) and every one hits
// the cap. The cap's bias is rho^cap of the answer (analytic); the measured error is the
// float accumulation over 65536 segments.
inline Row furnaceCapCase(float rho, int size, int spp) {
    const Scene scene = furnaceSphere(rho, 0.0f, 1.0f, 1.0f, size);
    RenderSpec spec;
    spec.integrator = "pt-bsdf";
    spec.settings.minDepth = kMaxPathSegments;
    spec.spp = spp;
    const Image image = renderImage(scene, spec);
    CompareSpec compare;
    compare.slack = 1e-4;  // float accumulation of 65536 terms
    Row row = makeRow(fmt("furnace sphere, rho %g, no roulette: cap only", rho), "analytic Le/(1-rho)", image,
                      constantImage(size, size, Spectrum(float(1.0 / (1.0 - double(rho))))), compare,
                      long(size) * size * spp);
    row.note = "cap bias rho^cap = " + fmt("%.2g", std::pow(double(rho), double(kMaxPathSegments)));
    return row;
}

// Roulette only after minDepth segments: the variance of the long tail drops by rho^(2 minDepth),
// so the whole image (cap, roulette tail, MIS, float accumulation) is checked to < 0.1%.
inline Row furnaceMinDepthCase(float rho, int minDepth, int size, int spp) {
    const Scene scene = furnaceSphere(rho, 0.0f, 1.0f, 1.0f, size);
    RenderSpec spec;
    spec.settings.minDepth = minDepth;
    spec.spp = spp;
    const Image image = renderImage(scene, spec);
    return makeRow(fmt("furnace sphere, rho %g, roulette after %g segments", rho, minDepth), "analytic Le/(1-rho)",
                   image, constantImage(size, size, Spectrum(float(1.0 / (1.0 - double(rho))))), CompareSpec{});
}

// Glossy furnace: kd + Phong ks, exponent n. The Phong lobe loses energy away from normal
// incidence, so the answer is below Le/(1-rho): the reference chain gives it; the bound is
// checked too.
inline Row glossyFurnaceCase(float kd, float ks, float n, int size, int spp, long chains) {
    const Scene scene = furnaceSphere(kd, ks, n, 1.0f, size);
    RenderSpec spec;
    spec.spp = spp;
    const Image image = renderImage(scene, spec);
    const Estimate ref = phongFurnaceReference(kd, ks, n, 1.0, chains, 77);
    CompareSpec compare;
    compare.expectedError = ref.standardError;
    Row row = makeRow("furnace sphere, kd " + fmt("%g", kd) + " + Phong ks " + fmt("%g", ks) + " n " + fmt("%g", n),
                      "reference chain (double)", image, constantImage(size, size, Spectrum(float(ref.mean))), compare);
    const double bound = 1.0 / (1.0 - double(kd + ks));
    row.extraPass = row.cmp.measured <= bound + 5.0 * row.cmp.standardError;
    row.note = "bound Le/(1-rho) = " + fmt("%.6g", bound);
    return row;
}

// One Phong bounce at normal incidence (max depth 2, ks = 1): L = Le (1 + albedo), and the
// albedo of the (n+2)/(2 pi) lobe at normal incidence is exactly ks (Lafortune & Willems 1994).
inline Row phongAlbedoCase(float n, int size, int spp) {
    const Scene scene = furnaceSphere(0.0f, 1.0f, n, 1.0f, size);
    RenderSpec spec;
    spec.settings.maxDepth = 2;
    spec.spp = spp;
    const Image image = renderImage(scene, spec);
    // One region: light sampling finds a lobe this narrow with probability ~1e-4 per sample,
    // and contributes ~1 when it does (MIS takes that share from the BSDF samples), so a
    // small region's spread would miss the rare events its mean depends on.
    CompareSpec compare;
    compare.grid = 1;
    Row row = makeRow("Phong n " + fmt("%g", n) + ", ks 1: one bounce at normal incidence", "analytic Le(1+ks)",
                      image, constantImage(size, size, Spectrum(2.0f)), compare);
    row.extraPass = row.cmp.measured <= 2.0 + 5.0 * row.cmp.standardError;  // albedo <= ks
    return row;
}

// Closed box of km mirrors, a light of 1.6% of the ceiling. With roulette the estimate per
// camera ray is Le or 0; without (min depth = the cap) it is Le km^K exactly, as the
// reference tracer's.
inline Row mirrorBoxCase(bool roulette, int size, int spp) {
    const float km = 0.99f, a = 0.125f, Le = 1.0f;
    const Scene scene = mirrorBox(km, a, Le, size);
    RenderSpec spec;
    spec.spp = spp;
    if (!roulette) spec.settings.minDepth = kMaxPathSegments;
    const Image image = renderImage(scene, spec);
    long unlit = 0;
    const std::vector<double> expected = perSampleReference(scene, spp, spec.seed, [&](const Ray& ray) {
        const double L = mirrorBoxRadiance(ray, km, a, Le);
        unlit += L == 0.0;
        return DVec3(L);
    });
    CompareSpec compare;
    compare.slack = roulette ? 0.0 : 1e-3;  // trajectories of hundreds of bounces, float vs double
    Row row = makeRow(roulette ? "mirror box km 0.99, small light" : "mirror box km 0.99, small light, no roulette",
                      "reference tracer (double)", image, expected, compare, roulette ? 0 : -1);
    // Without roulette a ray that has not found the light in 65536 segments is capped; its
    // radiance there is below 0.99^65535 ~ 1e-286, so which rays those are (float and double
    // trajectories part after thousands of bounces) does not matter to the image.
    if (!roulette) row.note = "capped: " + fmt("%g by the renderer, %g by the reference", double(row.capped), double(unlit));
    return row;
}

// The same scene at another scale (or place), against its twin rendered with the same seed.
inline Row twinCase(const std::string& name, const std::string& reference, const Scene& scene, const Image& twin,
                    int spp, double slack, const CompareSpec& base = CompareSpec{}) {
    RenderSpec spec;
    spec.spp = spp;
    const Image image = renderImage(scene, spec);
    CompareSpec compare = base;
    compare.grid = base.grid > 2 ? base.grid : 4;
    compare.slack = slack;
    return makeRow(name, reference, image, twin.rgb, compare);
}

inline Row scaledCornellCase(const char* sceneName, double scale, const Image& twin, int size, int spp) {
    return twinCase(std::string(sceneName) + " x " + fmt("%g", scale), "unscaled twin",
                    transformed(builtinScene(sceneName, size), scale, DVec3(0.0)), twin, spp, 1e-5);
}

// Translated by `offset`: float positions there are coarser (ulp 0.0078 at 1e5), so the twin
// is that quantised geometry moved back to the origin (exactly: Sterbenz), the same scene.
inline Row translatedCornellCase(const char* sceneName, double offset, int size, int spp) {
    const DVec3 t(offset, -offset, offset);
    const Scene far = transformed(builtinScene(sceneName, size), 1.0, t);
    const Scene back = transformed(far, 1.0, -t);
    RenderSpec spec;
    spec.spp = spp;
    const Image twin = renderImage(back, spec);
    return twinCase(std::string(sceneName) + " moved " + fmt("%g", offset) + " away", "twin at the origin", far, twin,
                    spp, 1e-5);
}

// Whether image region (gx, gy) of a 4 x 4 grid holds the light box of the small Cornell set.
inline bool lightRegion(int gx, int gy) { return gy == 0 && (gx == 1 || gx == 2); }

// A light of area 2.5e-9 (1e-8 of the set's emitter) and the same power, against the same
// light at area 2.5e-5 (a side of 5e-3: its image differs from a point's by ~(5e-3/1)^2 at
// the nearest lit surface, far below the noise), away from the light itself. On the
// all-diffuse box: with the mirror and glass spheres, caustics reach a light only by BSDF
// sampling, with a probability proportional to its area, so a tiny light's image is
// fireflies at any affordable spp (unbiased, but no test has power there).
inline Row tinyLightCase(int size, int spp) {
    const char* base = "cornell-area-diffuse";
    RenderSpec spec;
    spec.spp = spp;
    const Image twin = renderImage(relitCornell(base, size, 0.25e-4f), spec);
    CompareSpec compare;
    compare.grid = 4;
    compare.skipRegion = lightRegion;
    Row row = twinCase("tiny light (area 1e-8 of the emitter, same power)", "twin light of area 1e-4",
                       relitCornell(base, size, 0.25e-8f), twin, spp, 1e-5, compare);
    // For information: the set's own 0.5 x 0.5 light gives a (physically) different image,
    // its near field differs from a point's by up to ~(0.25 / distance)^2.
    const Image normal = renderImage(builtinScene(base, size), spec);
    const Comparison vsNormal = compareImages(twin, normal.rgb, compare);
    row.note = "the 1e-4 twin vs the 0.5 x 0.5 light (a real difference, near field): " +
               fmt("%+.2g%% overall", 100.0 * vsNormal.relativeError()) + fmt(", worst region %.3g tolerances", vsNormal.worst);
    return row;
}

inline Row glassCase(int size, int spp) {
    const Spectrum Lb(1.0f, 0.5f, 0.25f);
    const Scene scene = glassSphereInside(Lb, size);
    RenderSpec spec;
    spec.spp = spp;
    const Image image = renderImage(scene, spec);
    long trapped = 0;
    const std::vector<double> expected = perSampleReference(scene, spp, spec.seed, [&](const Ray& ray) {
        const bool t = trappedInGlass(ray);
        trapped += t;
        return t ? DVec3(0.0) : DVec3(Lb) * (1.6 * 1.6);
    });
    CompareSpec compare;
    compare.slack = 1e-3;  // rays within rounding of the critical angle may go either way
    Row row = makeRow("camera inside a glass sphere (TIR)", "analytic n^2 Lb or 0 per ray", image, expected, compare, -1);
    row.extraPass = std::labs(long(row.capped) - trapped) <= std::max(1L, trapped / 1000);
    row.note = "trapped (TIR forever) rays: " + fmt("%g", double(trapped)) + " expected at the cap";
    return row;
}

inline Row degenerateCase(FaceMesh mesh, int size, int spp) {
    const float rho = 0.8f;
    const Scene scene = furnaceBox(rho, 1.0f, size, mesh);
    RenderSpec spec;
    spec.spp = spp;
    const Image image = renderImage(scene, spec);
    const char* what = mesh == FaceMesh::Strips     ? "furnace box of 1:1000 sliver strips"
                       : mesh == FaceMesh::Fan      ? "furnace box of needle fans"
                       : mesh == FaceMesh::Coplanar ? "furnace box, coplanar overlapping faces"
                       : mesh == FaceMesh::Degenerate ? "furnace box + duplicate and zero-area triangles"
                                                      : "furnace box";
    Row row = makeRow(what, "analytic Le/(1-rho)", image, constantImage(size, size, Spectrum(1.0f / (1.0f - rho))),
                      CompareSpec{});
    row.note = fmt("%g triangles", double(scene.triangles.size()));
    return row;
}

inline Row grazingPlaneCase(float zPlane, float vfov, int size, int spp, bool coplanarCopy = false) {
    const Scene scene = grazingPlane(zPlane, vfov, size, coplanarCopy);
    RenderSpec spec;
    spec.spp = spp;
    const Image image = renderImage(scene, spec);
    std::vector<double> expected(size_t(size) * size * 3);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
            for (int c = 0; c < 3; ++c) expected[3 * (size_t(y) * size + x) + c] = y < size / 2 ? 1.0 : 0.5;
    CompareSpec compare;
    compare.skipPixel = [size](int, int y) { return y == size / 2 - 1 || y == size / 2; };  // the horizon's rows
    return makeRow(std::string(coplanarCopy ? "two coplanar planes" : "plane") + " z=" + fmt("%g", zPlane) +
                       ", half-size 1e4, seen at " + fmt("%g", vfov) + " deg from 0.01 above",
                   "analytic (rho Lb below the horizon)", image, expected, compare);
}

// A ray with a NaN or infinite component must be rejected at once, not traverse the whole
// tree (every box test with a NaN passes). Measured: the time of such a ray over that of a
// finite random ray, on a soup of 2e5 triangles; allowed: 1.
inline Row nanRayCase(int triangles, int rays) {
    Scene s;
    s.addMaterial(Material{});
    Rng rng(5, 0, 0);
    for (int i = 0; i < triangles; ++i) {
        const Vec3 c(rng.next1D(), rng.next1D(), rng.next1D());
        const uint32_t v = uint32_t(s.positions.size());
        for (int k = 0; k < 3; ++k) s.positions.push_back(c + 0.01f * Vec3(rng.next1D(), rng.next1D(), rng.next1D()));
        s.addTriangle(Triangle{{v, v + 1, v + 2}});
    }
    const std::unique_ptr<Accel> accel = buildAccel(s);
    auto timeRays = [&](bool nan, long& hits) {
        Rng r(6, 0, 0);
        const platform::Timer timer;
        for (int i = 0; i < rays; ++i) {
            Ray ray{Vec3(r.next1D(), r.next1D(), -1.0f), glm::normalize(Vec3(r.next1D() - 0.5f, r.next1D() - 0.5f, 1.0f))};
            if (nan) ray.dir[i % 3] = i % 2 ? std::nanf("") : kInfinity;
            Hit hit;
            hits += accel->intersect(ray, hit);
            hits += accel->occluded(ray);
        }
        return timer.seconds();
    };
    long finiteHits = 0, nanHits = 0;
    const double finite = timeRays(false, finiteHits);
    const platform::Timer timer;
    const double nan = timeRays(true, nanHits);
    Row row;
    row.name = "rays with NaN/Inf direction, 2e5 triangles";
    row.reference = "no hit, cost <= a finite ray's";
    row.cmp.expected = 1.0;
    row.cmp.measured = nan / finite;
    row.cmp.worst = row.cmp.measured;
    row.cmp.worstWhere = "NaN/Inf rays take " + fmt("%.3g times as long as finite rays", row.cmp.measured);
    row.extraPass = nanHits == 0;
    row.seconds = timer.seconds() + finite;
    row.note = fmt("%.3g us per NaN/Inf ray, %.3g us per finite ray", 1e6 * nan / rays, 1e6 * finite / rays) +
               fmt(", NaN/Inf hits %g", double(nanHits));
    return row;
}

// Every built-in scene at a small size: no NaN/Inf and no saturated sample.
inline Row builtinScenesCase(int size, int spp) {
    Row row;
    row.name = fmt("every built-in scene (%g), ", double(builtinScenes().size())) + fmt("%g px, %g spp", size, spp);
    row.reference = "0 dropped, 0 saturated";
    const platform::Timer timer;
    for (const BuiltinSceneInfo& info : builtinScenes()) {
        RenderSpec spec;
        spec.spp = spp;
        const Image image = renderImage(builtinScene(info.name, size), spec);
        row.dropped += image.stats.dropped;
        row.saturated += image.stats.saturated;
        row.capped += image.stats.lengthCapped;
        if (image.stats.dropped || image.stats.saturated) row.note += std::string(info.name) + " ";
    }
    row.cappedExpected = -1;
    row.cmp.worstWhere = "-";
    row.seconds = timer.seconds();
    return row;
}

// The film's range (render/film.h): per pixel, a sum of samples in fixed point with 24
// fractional bits, saturating at 2^39. A radiance scale that leaves the range must be
// reported (saturated samples at the top); at the bottom samples below 2^-25 round to 0.
inline Row radianceScaleCase(float Le, int size, int spp) {
    const float rho = 0.9f;
    const Scene scene = furnaceSphere(rho, 0.0f, 1.0f, Le, size);
    RenderSpec spec;
    spec.spp = spp;
    const Image image = renderImage(scene, spec);
    Row row = makeRow(fmt("furnace sphere, rho 0.9, Le %g (film range)", Le), "analytic Le/(1-rho)", image,
                      constantImage(size, size, Spectrum(Le / (1.0f - rho))), CompareSpec{});
    const double pixelSum = double(Le) / (1.0 - rho) * spp;
    row.saturationExpected = pixelSum > Film::kMaxSample;
    row.note = fmt("pixel sum %.3g, film resolution 2^-24 = 6e-8 per sample, top 2^39 = 5.5e11", pixelSum);
    return row;
}

}  // namespace rt::stability
