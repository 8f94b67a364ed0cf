// Whether a render holds its whole film or streams it, a band of tile rows at a time,
// into its image files (render/streamed_render.h), and why.
#pragma once
#include <string>
#include <vector>

#include "app/options.h"

namespace rt {

struct FilmPlan {
    bool streamed = false;
    std::string why;  // for --explain and the stats: "the whole film would take ..."
};

// outputs: the -o paths; bounceImages: --bounces asked for; mpi: render-mpi, whose
// ranks sum whole films. Throws InputError when --stream on meets an option that
// needs the whole film.
FilmPlan planFilm(const Options& o, const std::vector<std::string>& outputs, bool bounceImages, bool mpi, int width,
                  int height);

}  // namespace rt
