// Emission the camera sees directly, at the pixels on the edge of what emits (a light's
// outline, the horizon of a sky), estimated with sub-pixel rays of its own: render
// --edge-samples K.
//
// At a light's edge a pixel's value is mostly the light's radiance times the part of the
// pixel it covers, and one camera ray per sample finds that part slowly: on the Cornell box
// at 64 samples a pixel, the 50 pixels of the light's outline held half of the image's
// squared error (bench/README.md, "Edge samples"). Where a pixel's four corners see
// different emission, each sample traces K more camera rays, from a stream of their own
// (so the K x N rays of N samples stratify together), and their mean replaces the emission
// the path's own camera ray found; the rest of the path is unchanged. Which pixels are
// edges depends only on the corners' rays (deterministic, no random number), so the
// estimate stays unbiased and the image the same for any thread count, tiling or resume.
// K = 1 is the lecture's estimator: the path's own ray alone.
#pragma once
#include "accel/ray_packet.h"
#include "integrator/integrator.h"
#include "render/camera.h"
#include "render/renderer.h"

namespace rt {

class EdgeSampler {
public:
    EdgeSampler(const CameraRays& camera, const SceneView& view, const RenderSettings& settings,
                const Integrator& integrator);

    // Whether any pixel gets edge samples: K > 1, a method that traces paths from the
    // camera (Integrator::takesEdgeSamples: it can leave the camera ray's emission out,
    // TracedHit::emissionElsewhere), something in the scene that emits (a material, a
    // background) and no texture map (emission maps and cut-outs are the path's to see).
    bool active() const { return active_; }

    // Bit i: pixel (x0 + i % 4, y0 + i / 4) of the block [x0, x1) x [y0, y1) (at most 4x4)
    // is an edge pixel. The corners' rays are traced as packets.
    PacketMask edgePixels(int x0, int y0, int x1, int y1) const;

    // The mean emission the K rays of sample s of pixel (x, y) see first; pixel is the
    // pixel's index in the image (the sampler's key). Counts the rays.
    Spectrum seenEmission(int x, int y, uint64_t pixel, int s, PathCounters& counters) const;

private:
    // What a camera ray that hits `hit` (or nothing) sees emitted toward it.
    Spectrum emissionAlong(const Ray& ray, bool found, const Hit& hit) const;

    const CameraRays& camera_;
    const SceneView& view_;
    const RenderSettings& settings_;
    uint64_t seed_;  // the sub-rays' stream, apart from the paths' own (same seed, pixel, index)
    bool active_;
};

}  // namespace rt
