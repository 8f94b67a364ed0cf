// The commands of the `render` program. Each returns the exit status; bad
// input throws InputError (exit 2).
#pragma once
#include <functional>

#include "render/renderer.h"

namespace rt {

// Where a render's samples are rendered: all in this process by default; render-mpi
// (mpi_main.cpp) shares them among processes, of which one reports and writes.
struct SampleRendering {
    std::function<RenderStats(const SceneView&, const Integrator&, const RenderSettings&, Film&, const ProgressFn&)>
        render = rt::render;
    bool reports = true;  // prints the warnings and the summary, writes the outputs
    bool streams = true;  // may stream the film (render-mpi: no, its ranks sum whole films)
};

int renderCommand(int argc, char** argv, const SampleRendering& rendering = {});  // render [SCENE] [options]
int mergeCommand(int argc, char** argv);  // render merge FILE.film... -o OUT...
int benchCommand(int argc, char** argv);  // render --bench [--bench-scale F] [--threads N] [--results DIR] [--baseline F]

}  // namespace rt
