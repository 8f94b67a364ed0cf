#include "render/edge_samples.h"

#include "core/rng.h"
#include "scene/surface.h"

namespace rt {

namespace {

// Corners whose emission differs by more than this part of the brighter one mark an
// edge: a light's outline against a wall, not the slow change across a sky.
constexpr float kEdgeContrast = 1.0f / 16.0f;

bool differ(const Spectrum& a, const Spectrum& b) {
    return maxComponent(glm::abs(a - b)) > kEdgeContrast * maxOf(maxComponent(a), maxComponent(b));
}

bool emitsTowardCameras(const Scene& scene) {
    if (!isBlack(scene.background) || !scene.environment.empty()) return true;
    for (const Material& m : scene.materials)
        if (m.emits()) return true;
    return false;
}

// emissionAlong reads neither emission maps nor cut-outs, so a scene with any texture
// map keeps the path's own camera ray (in every kernel alike: the same image).
bool hasTextureMaps(const Scene& scene) {
    for (const Material& m : scene.materials)
        if (m.textures.any()) return true;
    return false;
}

}  // namespace

EdgeSampler::EdgeSampler(const CameraRays& camera, const SceneView& view, const RenderSettings& settings,
                         const Integrator& integrator)
    : camera_(camera), view_(view), settings_(settings),
      // "edge" in ASCII: the sub-rays' key, apart from every path's (seed, pixel, index).
      seed_(hashKey(settings.seed, 0x65646765u, 0)),
      active_(settings.edgeSamples > 1 && integrator.takesEdgeSamples() && emitsTowardCameras(view.scene) &&
              !hasTextureMaps(view.scene)) {}

Spectrum EdgeSampler::emissionAlong(const Ray& ray, bool found, const Hit& hit) const {
    const Scene& scene = view_.scene;
    if (!found) return scene.escapedRadiance(ray.dir);
    const Material& m = scene.materials[materialAt(scene, hit)];
    if (!m.emits()) return Spectrum(0.0f);
    return emittedRadiance(m, surfaceAt(scene, ray, hit).ng, -ray.dir);
}

PacketMask EdgeSampler::edgePixels(int x0, int y0, int x1, int y1) const {
    // The corners (x0..x1) x (y0..y1), at most 5 x 5, row by row, through the lens centre.
    constexpr int kSide = 5;
    const int columns = x1 - x0 + 1, corners = columns * (y1 - y0 + 1);
    Spectrum seen[kSide * kSide];
    for (int first = 0; first < corners; first += kPacketSize) {
        RayPacket rays;
        PacketMask active = 0;
        for (int lane = 0; lane < kPacketSize && first + lane < corners; ++lane) {
            const int c = first + lane;
            rays.set(lane, camera_.generate(float(x0 + c % columns), float(y0 + c / columns), Vec2(0.5f)));
            active |= 1u << lane;
        }
        HitPacket hits;
        const PacketMask found = view_.accel.intersectPacket(rays, active, hits);
        for (int lane = 0; lane < kPacketSize && first + lane < corners; ++lane)
            seen[first + lane] = emissionAlong(rays.ray(lane), found >> lane & 1u, hits.hit(lane));
    }
    PacketMask edges = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const int c = (y - y0) * columns + (x - x0);
            const Spectrum& a = seen[c];
            if (differ(a, seen[c + 1]) || differ(a, seen[c + columns]) || differ(a, seen[c + columns + 1]))
                edges |= 1u << ((y - y0) * 4 + (x - x0));
        }
    }
    return edges;
}

Spectrum EdgeSampler::seenEmission(int x, int y, uint64_t pixel, int s, PathCounters& counters) const {
    const int k = settings_.edgeSamples;
    Spectrum sum(0.0f);
    for (int i = 0; i < k; ++i) {
        // Sample s's rays are indices [s k, s k + k) of the pixel's own sequence: the
        // first N samples' rays are its first N k points, stratified together.
        Sampler sampler(settings_.sampler, seed_, pixel, uint64_t(s) * uint64_t(k) + uint64_t(i));
        const Vec2 jitter = sampler.next2D();
        const Vec2 lens = camera_.hasLens() ? sampler.next2D() : Vec2(0.0f);
        const Ray ray = camera_.generate(float(x) + jitter.x, float(y) + jitter.y, lens);
        Hit hit;
        ++counters.rays;
        const bool found = view_.accel.intersect(ray, hit);
        sum += emissionAlong(ray, found, hit);
    }
    return sum / float(k);
}

}  // namespace rt
