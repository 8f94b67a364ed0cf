// Writing a finished (or interrupted) film to the requested outputs: images by
// extension, or `.film` files that keep the exact fixed-point state.
#pragma once
#include <string>
#include <vector>

#include "render/film_file.h"

namespace rt {

// Throws InputError when a path has an unknown extension or cannot be written;
// called before rendering so a long render never ends in an unwritable folder.
void checkOutputs(const std::vector<std::string>& paths);

// "" or the first failure's message.
std::string writeOutputs(const std::vector<std::string>& paths, const Film& film, const FilmInfo& info,
                         float exposure);

bool isFilmPath(const std::string& path);

}  // namespace rt
