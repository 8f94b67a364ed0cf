// A render that never holds the whole film: the image is cut into bands, one row of
// tiles each; a band's tiles get all their samples at once, and the finished bands go
// to a sink, top band first, and are dropped. Memory grows with the image's width
// and the bands in flight, not with its height. Each band's film holds the same bits
// as those rows of render()'s film with the same settings: every pixel gets the same
// samples in the same order, so it does not matter that there are no passes.
#pragma once
#include <functional>

#include "render/renderer.h"

namespace rt {

// Gets rows [firstRow, firstRow + band.height()) of the image; false: an output
// failed, stop rendering.
using BandSink = std::function<bool(int firstRow, const Film& band)>;

// Samples [settings.firstSample, settings.spp) of every pixel of a width x height image
// (no time budget, no bounce films). A stop signal ends the rendering within a tile
// (after at most 16 samples of it); the sink still gets the bands of the group under
// way (pixels not rendered hold no samples: black once resolved), not the rest. progress: (rows done, height,
// seconds) after every group of bands.
RenderStats renderStreamed(const SceneView& view, const Integrator& integrator, const RenderSettings& settings,
                           int width, int height, const BandSink& sink, const ProgressFn& progress);

}  // namespace rt
